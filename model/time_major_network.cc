// Time-major inference pass of the auto-encoder on float buffers; see time_major_network.h.
#include "model/time_major_network.h"

#include <dnnl.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>

#include "model/code_sizes.h"

namespace transmomo {
namespace {

constexpr float kSlope = 0.2f;

// Per-thread scratch space, grown on demand and reused across calls (no allocation once warm
// for clips up to about 1,000 frames; see kKeptScratchFloats).
struct Scratch {
  std::vector<float> columns;        // im2col matrix of the current convolution
  std::vector<float> a, b, c, d, e;  // layer outputs
  std::vector<float> code_bias;      // the decoder's per-sequence first-layer bias
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

void TrimScratch() {
  Scratch& s = ThreadScratch();
  for (auto* v : {&s.columns, &s.a, &s.b, &s.c, &s.d, &s.e, &s.code_bias}) TrimScratchBuffer(v);
}

float* Ensure(std::vector<float>* v, int64_t n) {
  if (static_cast<int64_t>(v->size()) < n) v->resize(n);
  return v->data();
}

// Row i of a sequence of n rows reflection-padded (the edge row not repeated), i in [-n+1, 2n-1).
int64_t Reflect(int64_t i, int64_t n) { return i < 0 ? -i : (i >= n ? 2 * (n - 1) - i : i); }
// The same padded by symmetry (the edge row repeated: -1 -> 0, -2 -> 1, n -> n-1), i in [-n, 2n).
int64_t Symmetric(int64_t i, int64_t n) { return i < 0 ? -1 - i : (i >= n ? 2 * n - 1 - i : i); }

void Sgemm(int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b,
           int64_t ldb, float beta, float* c, int64_t ldc) {
  // oneDNN's sgemm (row-major): its JIT kernels for this CPU are about 2.5x faster on these
  // shapes than OpenBLAS's (measured: BM_Retarget/64 1.02 -> 0.37 ms, /1024 8.7 -> 4.8 ms).
  const dnnl_status_t status = dnnl_sgemm('N', 'N', m, n, k, 1.0f, a, lda, b, ldb, beta, c, ldc);
  TORCH_CHECK(status == dnnl_success, "dnnl_sgemm failed with status ", static_cast<int>(status));
}

// Pairs of rows -> one row (their mean or maximum): in [n, c] at row stride `stride` ->
// out [n / 2, c] (dense).
void PoolPairs(const float* in, int64_t n, int64_t c, int64_t stride, bool average, float* out) {
  for (int64_t t = 0; t < n / 2; ++t) {
    const float* r0 = in + 2 * t * stride;
    const float* r1 = r0 + stride;
    float* o = out + t * c;
    if (average) {
      for (int64_t i = 0; i < c; ++i) o[i] = 0.5f * (r0[i] + r1[i]);
    } else {
      for (int64_t i = 0; i < c; ++i) o[i] = std::max(r0[i], r1[i]);
    }
  }
}

std::map<std::string, torch::Tensor> Parameters(AutoEncoder& net) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& p : net->named_parameters()) {
    out[p.key()] = p.value().detach().to(torch::kFloat32).contiguous();
  }
  return out;
}

}  // namespace

TimeMajorNetwork::Conv TimeMajorNetwork::MakeConv(const torch::Tensor& weight,
                                                  const torch::Tensor& bias, int64_t stride) {
  auto w = weight.detach().to(torch::kFloat32).contiguous();  // [O, C, K]
  Conv conv;
  conv.out = w.size(0), conv.in = w.size(1), conv.kernel = w.size(2), conv.stride = stride;
  conv.weight.resize(conv.kernel * conv.in * conv.out);
  auto a = w.accessor<float, 3>();
  for (int64_t o = 0; o < conv.out; ++o) {
    for (int64_t c = 0; c < conv.in; ++c) {
      for (int64_t k = 0; k < conv.kernel; ++k) {
        conv.weight[(k * conv.in + c) * conv.out + o] = a[o][c][k];
      }
    }
  }
  auto b = bias.detach().to(torch::kFloat32).contiguous();
  conv.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + conv.out);
  return conv;
}

TimeMajorNetwork::UpsampleConv TimeMajorNetwork::MakeUpsampleConv(const torch::Tensor& weight,
                                                                  const torch::Tensor& bias) {
  torch::NoGradGuard no_grad;
  auto [even, odd] = UpsampleConvPhaseKernels(weight);
  UpsampleConv layer;
  layer.even = MakeConv(even, bias, 1);
  layer.odd = MakeConv(odd, bias, 1);
  return layer;
}

TimeMajorNetwork::TimeMajorNetwork(AutoEncoder& net) {
  torch::NoGradGuard no_grad;
  auto p = Parameters(net);
  auto conv = [&](const std::string& name, int64_t stride) {
    return MakeConv(p.at(name + ".weight"), p.at(name + ".bias"), stride);
  };
  for (int i = 0; i < 3; ++i) {
    const std::string n = "conv" + std::to_string(i);
    motion_[i] = conv("motion_encoder." + n, 2);
    body_[i] = conv("body_encoder." + n, 1);
    view_[i] = conv("view_encoder." + n, 1);
  }
  structure0_ = MakeConv(
      torch::cat({p.at("body_encoder.conv0.weight"), p.at("view_encoder.conv0.weight")}, 0),
      torch::cat({p.at("body_encoder.conv0.bias"), p.at("view_encoder.conv0.bias")}, 0), 1);
  const auto& w0 = p.at("decoder.conv0.weight");  // [256, 392, 7]
  const int64_t m = kMotionCodeChannels;
  decoder_[0] = MakeUpsampleConv(w0.narrow(1, 0, m).contiguous(), p.at("decoder.conv0.bias"));
  decoder_[1] = MakeUpsampleConv(p.at("decoder.conv1.weight"), p.at("decoder.conv1.bias"));
  decoder_[2] = MakeUpsampleConv(p.at("decoder.conv2.weight"), p.at("decoder.conv2.bias"));
  auto codes = w0.narrow(1, m, w0.size(1) - m).sum(2).t().contiguous();  // [264, 256]
  code_matrix_.assign(codes.data_ptr<float>(), codes.data_ptr<float>() + codes.numel());
}

void TimeMajorNetwork::RunConv(const Conv& conv, int64_t pad, const std::vector<Segment>& in,
                               int64_t stride, bool leaky, float* out,
                               std::vector<Segment>* out_segments) {
  const int64_t c = conv.in, k = conv.kernel, width = k * c;
  int64_t total = 0;
  for (const Segment& seg : in) total += (seg.rows + 2 * pad - k) / conv.stride + 1;
  float* columns = Ensure(&ThreadScratch().columns, total * width);
  out_segments->clear();
  float* row = columns;
  int64_t done = 0;
  for (const Segment& seg : in) {
    const int64_t rows = (seg.rows + 2 * pad - k) / conv.stride + 1;
    for (int64_t t = 0; t < rows; ++t, row += width) {
      const int64_t first = t * conv.stride - pad;
      if (stride == c && first >= 0 && first + k <= seg.rows) {
        std::memcpy(row, seg.data + first * c, width * sizeof(float));  // no padding: one copy
        continue;
      }
      for (int64_t j = 0; j < k; ++j) {
        std::memcpy(row + j * c, seg.data + Reflect(first + j, seg.rows) * stride,
                    c * sizeof(float));
      }
    }
    out_segments->push_back({out + done * conv.out, rows});
    done += rows;
  }
  Sgemm(total, conv.out, width, columns, width, conv.weight.data(), conv.out, 0.0f, out, conv.out);
  AddBiasAndActivate(conv.bias.data(), nullptr, total, conv.out, leaky, out);
}

void TimeMajorNetwork::AddBiasAndActivate(const float* bias, const float* extra_bias, int64_t rows,
                                          int64_t o, bool leaky, float* out) {
  thread_local std::vector<float> summed;
  if (extra_bias != nullptr) {
    summed.resize(o);
    for (int64_t i = 0; i < o; ++i) summed[i] = bias[i] + extra_bias[i];
    bias = summed.data();
  }
  for (int64_t t = 0; t < rows; ++t) {
    float* r = out + t * o;
    if (leaky) {
      // LeakyReLU as max(v, 0.2 v): branch-free, so the compiler vectorizes it (a compare and
      // branch per element cost more than the bias itself on random signs).
      for (int64_t i = 0; i < o; ++i) {
        const float v = r[i] + bias[i];
        r[i] = std::max(v, kSlope * v);
      }
    } else {
      for (int64_t i = 0; i < o; ++i) r[i] += bias[i];
    }
  }
}

int64_t TimeMajorNetwork::UpsampleRows(const std::vector<Segment>& in) {
  int64_t rows = 0;
  for (const Segment& seg : in) rows += 2 * seg.rows + 2 * kUpsampleMargin;
  return rows;
}

void TimeMajorNetwork::RunUpsampleConv(const UpsampleConv& layer, const std::vector<Segment>& in,
                                       bool leaky, const std::vector<const float*>& extra_biases,
                                       float* out, std::vector<Segment>* out_segments) {
  const int64_t c = layer.even.in, o = layer.even.out;
  // Per sequence, x padded by symmetry, 2 rows each side: x1 x0 | x0 .. x(l-1) | x(l-1) x(l-2).
  // Window r of the padded rows (x rows r-2 .. r+1) is what even output 2r reads and what odd
  // output 2(r-1)+1 reads, so one im2col of l+1 windows serves both phases, and each phase's
  // product writes every other output row (ldc = 2O).
  //
  // That is exact but for 4 outputs. The upsampled signal u (u[2i] = u[2i+1] = x[i]),
  // reflection-padded by 3, has u[-2] = x1 and u[2l+1] = x(l-2), where the padding above gives
  // x0 and x(l-1); so output 0 lacks W1 d, output 1 W0 d (d = x1 - x0, taps 1 and 0 on u[-2]),
  // output 2l-2 W6 e and output 2l-1 W5 e (e = x(l-2) - x(l-1), taps 6 and 5 on u[2l+1]). With
  // the phase kernels E = [W0, W1+W2, W3+W4, W5+W6] and O = [W0+W1, W2+W3, W4+W5, W6], and the
  // rows h = [d, 0, 0, 0], t = [0, 0, 0, e]: W0 d = E h, W1 d = O h - E h, W6 e = O t,
  // W5 e = E t - O t. So h and t ride along in the two products as extra rows, where the
  // weights are streamed anyway (oneDNN takes about 8 us for a [1, 128] x [128, 512] product).
  //
  // A sequence's rows of the im2col matrix: [h, t, window 0 .. window l, h, t] (l + 5 rows).
  // The even product reads from its h: rows h, t, windows 0 .. l-1 go to output rows -4, -2,
  // 0, 2, .., 2l-2, and the next 3 rows (window l, h, t) to the spare rows 2l, 2l+2, 2l+4. The
  // odd product reads from its window 1: windows 1 .. l, h, t go to output rows 1, 3, .., 2l-1,
  // 2l+1, 2l+3, and the next sequence's h, t, window 0 to its spare rows -5, -3, -1. With
  // kUpsampleMargin = 5 spare rows each side, that is l + 5 matrix rows for 2l + 10 output
  // rows: both products run over all the sequences at once.
  static_assert(kUpsampleMargin == 5, "the im2col layout above needs 5 spare rows each side");
  const int64_t width = 4 * c;
  int64_t matrix_rows = 0;
  for (const Segment& seg : in) matrix_rows += seg.rows + 5;
  float* columns = Ensure(&ThreadScratch().columns, matrix_rows * width);
  float* block = columns;
  for (const Segment& seg : in) {
    const float* x = seg.data;
    const int64_t l = seg.rows;
    float* h = block;
    float* t = block + width;
    std::memset(h, 0, 2 * width * sizeof(float));
    for (int64_t i = 0; i < c; ++i) {
      h[i] = x[c + i] - x[i];
      t[3 * c + i] = x[(l - 2) * c + i] - x[(l - 1) * c + i];
    }
    float* windows = block + 2 * width;
    for (int64_t r = 0; r <= l; ++r) {
      for (int64_t j = 0; j < 4; ++j) {
        std::memcpy(windows + r * width + j * c, x + Symmetric(r - 2 + j, l) * c,
                    c * sizeof(float));
      }
    }
    std::memcpy(windows + (l + 1) * width, block, 2 * width * sizeof(float));
    block += (l + 5) * width;
  }
  float* first = out + kUpsampleMargin * o;  // the first sequence's output row 0
  Sgemm(matrix_rows - 3, o, width, columns, width, layer.even.weight.data(), o, 0.0f, first - 4 * o,
        2 * o);
  Sgemm(matrix_rows - 3, o, width, columns + 3 * width, width, layer.odd.weight.data(), o, 0.0f,
        first + o, 2 * o);
  out_segments->clear();
  float* y = first;
  for (size_t s = 0; s < in.size(); ++s) {
    const int64_t l = in[s].rows;
    const float* e_h = y - 4 * o;
    const float* e_t = y - 2 * o;
    const float* o_h = y + (2 * l + 1) * o;
    const float* o_t = y + (2 * l + 3) * o;
    float* r0 = y;
    float* r1 = y + o;
    float* before_last = y + (2 * l - 2) * o;
    float* last = y + (2 * l - 1) * o;
    for (int64_t i = 0; i < o; ++i) {
      r0[i] += o_h[i] - e_h[i];
      r1[i] += e_h[i];
      before_last[i] += o_t[i];
      last[i] += e_t[i] - o_t[i];
    }
    AddBiasAndActivate(layer.even.bias.data(), extra_biases.empty() ? nullptr : extra_biases[s],
                       2 * l, o, leaky, y);
    out_segments->push_back({y, 2 * l});
    y += (2 * l + 2 * kUpsampleMargin) * o;
  }
}

void TimeMajorNetwork::StaticEncodeRest(const Conv (&convs)[3], bool average,
                                        const std::vector<Segment>& pooled,
                                        const std::vector<float*>& codes) const {
  Scratch& s = ThreadScratch();
  std::vector<Segment> in = pooled, conv_out;
  for (int i = 1; i < 3; ++i) {
    const Conv& conv = convs[i];
    int64_t rows = 0;
    for (const Segment& seg : in) rows += seg.rows;
    float* y = Ensure(&s.d, rows * conv.out);
    RunConv(conv, /*pad=*/2, in, convs[i - 1].out, /*leaky=*/true, y, &conv_out);
    // Layer 1's pooled rows go to s.c (layer 2 reads them), layer 2's to s.e.
    float* next = Ensure(i == 1 ? &s.c : &s.e, rows * conv.out);
    std::vector<Segment> pooled_next;
    for (const Segment& seg : conv_out) {
      PoolPairs(seg.data, seg.rows, conv.out, conv.out, average, next);
      pooled_next.push_back({next, seg.rows / 2});
      next += (seg.rows / 2) * conv.out;
    }
    if (i == 1) {
      in = pooled_next;
      continue;
    }
    // Pooling over time (mean or max).
    for (size_t j = 0; j < pooled_next.size(); ++j) {
      const float* p = pooled_next[j].data;
      const int64_t n = pooled_next[j].rows;
      for (int64_t ch = 0; ch < conv.out; ++ch) {
        float acc = average ? 0.f : p[ch];
        for (int64_t t = 0; t < n; ++t) {
          const float v = p[t * conv.out + ch];
          acc = average ? acc + v : std::max(acc, v);
        }
        codes[j][ch] = average ? acc / static_cast<float>(n) : acc;
      }
    }
  }
}

void TimeMajorNetwork::Encode(const EncodeJob* jobs, int64_t count) const {
  Scratch& s = ThreadScratch();
  bool motion = false, body = false, view = false;
  int64_t frames = 0;
  for (int64_t i = 0; i < count; ++i) {
    motion |= jobs[i].motion != nullptr;
    body |= jobs[i].body != nullptr;
    view |= jobs[i].view != nullptr;
    frames += jobs[i].tp;
  }
  std::vector<Segment> inputs, out;
  for (int64_t i = 0; i < count; ++i) inputs.push_back({jobs[i].x, jobs[i].tp});
  if (motion) {
    // 3 x [reflect(3), conv(8, stride 2), leaky]: [tp, 30] -> [tp/2, 64] -> [tp/4, 128] -> [tp/8,
    // 128].
    float* y0 = Ensure(&s.a, (frames / 2 + count) * motion_[0].out);
    RunConv(motion_[0], 3, inputs, kInputChannels, true, y0, &out);
    std::vector<Segment> in = out;
    float* y1 = Ensure(&s.b, (frames / 4 + count) * motion_[1].out);
    RunConv(motion_[1], 3, in, motion_[0].out, true, y1, &out);
    in = out;
    float* y2 = Ensure(&s.a, (frames / kTemporalDownsampling + count) * motion_[2].out);
    RunConv(motion_[2], 3, in, motion_[1].out, true, y2, &out);
    for (int64_t i = 0; i < count; ++i) {
      if (jobs[i].motion == nullptr) continue;
      std::memcpy(jobs[i].motion, out[i].data, out[i].rows * kMotionCodeChannels * sizeof(float));
    }
  }
  if (!body && !view) return TrimScratch();
  // 3 x [reflect(2), conv(7), leaky, pool(2)], then pooling over time, on the first 28 input
  // channels; the first layer of both encoders as one product (they read the same windows).
  std::vector<float> discard(count * kBodyCodeChannels);
  const bool both = body && view;
  const Conv& first = both ? structure0_ : (body ? body_[0] : view_[0]);
  float* y = Ensure(&s.a, frames * first.out);
  RunConv(first, 2, inputs, kInputChannels, true, y, &out);
  auto pool_first = [&](int64_t column, int64_t channels, bool average, std::vector<float>* buf) {
    float* p = Ensure(buf, frames / 2 * channels);
    std::vector<Segment> pooled;
    for (const Segment& seg : out) {
      PoolPairs(seg.data + column, seg.rows, channels, first.out, average, p);
      pooled.push_back({p, seg.rows / 2});
      p += (seg.rows / 2) * channels;
    }
    return pooled;
  };
  auto codes = [&](float* EncodeJob::*member, int64_t size) {
    std::vector<float*> c;
    for (int64_t i = 0; i < count; ++i) {
      float* dst = jobs[i].*member;
      c.push_back(dst != nullptr ? dst : discard.data() + i * size);
    }
    return c;
  };
  if (body) {
    auto pooled = pool_first(0, body_[0].out, true, &s.b);
    StaticEncodeRest(body_, true, pooled, codes(&EncodeJob::body, kBodyCodeChannels));
  }
  if (view) {
    auto pooled = pool_first(both ? body_[0].out : 0, view_[0].out, false, &s.b);
    StaticEncodeRest(view_, false, pooled, codes(&EncodeJob::view, kViewCodeChannels));
  }
  TrimScratch();
}

void TimeMajorNetwork::Decode(const DecodeJob* jobs, int64_t count) const {
  Scratch& s = ThreadScratch();
  // The body and view channels of conv0, summed over its taps: one bias per output channel and
  // sequence, all sequences in one pass over the matrix.
  const int64_t o0 = decoder_[0].even.out;
  float* bias = Ensure(&s.code_bias, count * o0);
  std::fill(bias, bias + count * o0, 0.f);
  for (int64_t j = 0; j < kBodyCodeChannels + kViewCodeChannels; ++j) {
    const float* row = code_matrix_.data() + j * o0;
    for (int64_t b = 0; b < count; ++b) {
      const float v = j < kBodyCodeChannels ? jobs[b].body[j] : jobs[b].view[j - kBodyCodeChannels];
      float* acc = bias + b * o0;
      for (int64_t i = 0; i < o0; ++i) acc[i] += v * row[i];
    }
  }
  std::vector<Segment> in, out;
  std::vector<const float*> biases, none;
  for (int64_t b = 0; b < count; ++b) {
    in.push_back({jobs[b].motion, jobs[b].l});
    biases.push_back(bias + b * o0);
  }
  // [l, 128] -> [2l, 256] -> [4l, 128] -> [8l, 45], each layer in buffers it does not read.
  std::vector<float>* buffers[3] = {&s.a, &s.b, &s.c};
  for (int layer = 0; layer < 3; ++layer) {
    float* y = Ensure(buffers[layer], UpsampleRows(in) * decoder_[layer].even.out);
    RunUpsampleConv(decoder_[layer], in, /*leaky=*/layer < 2, layer == 0 ? biases : none, y, &out);
    in = out;
  }
  for (int64_t b = 0; b < count; ++b) {
    std::memcpy(jobs[b].decoded, out[b].data, out[b].rows * kOutputChannels * sizeof(float));
  }
  TrimScratch();
}

void TimeMajorNetwork::EncodeMotion(const float* x, int64_t tp, float* motion) const {
  EncodeJob job;
  job.x = x, job.tp = tp, job.motion = motion;
  Encode(&job, 1);
}

void TimeMajorNetwork::EncodeStructure(const float* x, int64_t tp, float* body, float* view) const {
  EncodeJob job;
  job.x = x, job.tp = tp, job.body = body, job.view = view;
  Encode(&job, 1);
}

void TimeMajorNetwork::Decode(const float* motion, int64_t l, const float* body, const float* view,
                              float* decoded) const {
  DecodeJob job;
  job.motion = motion, job.l = l, job.body = body, job.view = view, job.decoded = decoded;
  Decode(&job, 1);
}

}  // namespace transmomo
