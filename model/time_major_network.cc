// Time-major inference pass of the auto-encoder on float buffers; see time_major_network.h.
#include "model/time_major_network.h"

#include <dnnl.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>

namespace transmomo {
namespace {

constexpr float kSlope = 0.2f;

// Per-thread scratch space, grown on demand and reused across calls (no allocation once warm
// for clips up to about 1,000 frames; see kKeptScratchFloats).
struct Scratch {
  std::vector<float> columns;  // im2col matrix of the current convolution
  std::vector<float> a, b;     // ping-pong layer buffers (with padding rows)
  std::vector<float> decoder0, decoder1, decoder2;  // the decoder's layer outputs
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

void TrimScratch() {
  Scratch& s = ThreadScratch();
  for (auto* v : {&s.columns, &s.a, &s.b, &s.decoder0, &s.decoder1, &s.decoder2}) {
    TrimScratchBuffer(v);
  }
}

float* Ensure(std::vector<float>* v, int64_t n) {
  if (static_cast<int64_t>(v->size()) < n) v->resize(n);
  return v->data();
}

// Rows [pad, pad + n) of `buf` (rows of `c` floats) hold data; fills the `pad` rows on each side
// by reflection (the edge row itself is not repeated). n > pad.
void ReflectRows(float* buf, int64_t n, int64_t pad, int64_t c) {
  for (int64_t j = 1; j <= pad; ++j) {
    std::memcpy(buf + (pad - j) * c, buf + (pad + j) * c, c * sizeof(float));
    std::memcpy(buf + (pad + n - 1 + j) * c, buf + (pad + n - 1 - j) * c, c * sizeof(float));
  }
}

// Pairs of rows -> one row (their mean or maximum): [n, c] -> [n / 2, c], written at `out`.
void PoolPairs(const float* in, int64_t n, int64_t c, bool average, float* out) {
  for (int64_t t = 0; t < n / 2; ++t) {
    const float* r0 = in + 2 * t * c;
    const float* r1 = r0 + c;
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
  const auto& w0 = p.at("decoder.conv0.weight");  // [256, 392, 7]
  const int64_t m = kMotionCodeChannels;
  decoder_[0] = MakeUpsampleConv(w0.narrow(1, 0, m).contiguous(), p.at("decoder.conv0.bias"));
  decoder_[1] = MakeUpsampleConv(p.at("decoder.conv1.weight"), p.at("decoder.conv1.bias"));
  decoder_[2] = MakeUpsampleConv(p.at("decoder.conv2.weight"), p.at("decoder.conv2.bias"));
  auto codes = w0.narrow(1, m, w0.size(1) - m).sum(2).t().contiguous();  // [264, 256]
  code_matrix_.assign(codes.data_ptr<float>(), codes.data_ptr<float>() + codes.numel());
}

void TimeMajorNetwork::RunConv(const Conv& conv, const float* in, int64_t rows, float* out,
                               bool leaky, const float* extra_bias) {
  const int64_t out_rows = (rows - conv.kernel) / conv.stride + 1;
  const int64_t width = conv.kernel * conv.in;
  float* columns = Ensure(&ThreadScratch().columns, out_rows * width);
  for (int64_t t = 0; t < out_rows; ++t) {
    std::memcpy(columns + t * width, in + t * conv.stride * conv.in, width * sizeof(float));
  }
  // oneDNN's sgemm (row-major): its JIT kernels for this CPU are about 2.5x faster on these
  // shapes than OpenBLAS's (measured: BM_Retarget/64 1.02 -> 0.37 ms, /1024 8.7 -> 4.8 ms).
  const dnnl_status_t status = dnnl_sgemm('N', 'N', out_rows, conv.out, width, 1.0f, columns, width,
                                          conv.weight.data(), conv.out, 0.0f, out, conv.out);
  TORCH_CHECK(status == dnnl_success, "dnnl_sgemm failed with status ", static_cast<int>(status));
  AddBiasAndActivate(conv.bias.data(), extra_bias, out_rows, conv.out, leaky, out);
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

void TimeMajorNetwork::RunUpsampleConv(const UpsampleConv& layer, const float* x, int64_t l,
                                       float* out, bool leaky, const float* extra_bias) {
  const int64_t c = layer.even.in, o = layer.even.out;
  Scratch& s = ThreadScratch();
  // x padded by symmetry, 2 rows each side: x1 x0 | x0 .. x(l-1) | x(l-1) x(l-2). Window r of
  // the padded rows (x rows r-2 .. r+1) is what even output 2r reads and what odd output
  // 2(r-1)+1 reads, so one im2col of l+1 windows serves both phases, and each phase's product
  // writes every other output row (ldc = 2O).
  //
  // That is exact but for 4 outputs. The upsampled signal u (u[2i] = u[2i+1] = x[i]),
  // reflection-padded by 3, has u[-2] = x1 and u[2l+1] = x(l-2), where the padding above gives
  // x0 and x(l-1); so output 0 lacks W1 d, output 1 W0 d (d = x1 - x0, taps 1 and 0 on u[-2]),
  // output 2l-2 W6 e and output 2l-1 W5 e (e = x(l-2) - x(l-1), taps 6 and 5 on u[2l+1]). With
  // the phase kernels E = [W0, W1+W2, W3+W4, W5+W6] and O = [W0+W1, W2+W3, W4+W5, W6], and the
  // rows h = [d, 0, 0, 0], t = [0, 0, 0, e]: W0 d = E h, W1 d = O h - E h, W6 e = O t,
  // W5 e = E t - O t. So h and t ride along in the two products as extra rows (the even one
  // reads [h, t, windows 0 .. l-1], the odd one [windows 1 .. l, h, t]), where the weights are
  // streamed anyway: 4 more rows instead of separate small products (oneDNN takes about 8 us for
  // a [1, 128] x [128, 512] product, slower than these rows).
  auto padded = [&](int64_t i) { return x + (i < 0 ? -1 - i : (i >= l ? 2 * l - 1 - i : i)) * c; };
  const int64_t width = 4 * c;
  float* columns = Ensure(&s.columns, (l + 5) * width);
  float* h = columns;
  float* t = columns + width;
  std::memset(h, 0, 2 * width * sizeof(float));
  for (int64_t i = 0; i < c; ++i) {
    h[i] = x[c + i] - x[i];
    t[3 * c + i] = x[(l - 2) * c + i] - x[(l - 1) * c + i];
  }
  float* windows = columns + 2 * width;
  for (int64_t r = 0; r <= l; ++r) {
    float* window = windows + r * width;
    for (int64_t j = 0; j < 4; ++j) {
      std::memcpy(window + j * c, padded(r - 2 + j), c * sizeof(float));
    }
  }
  std::memcpy(windows + (l + 1) * width, columns, 2 * width * sizeof(float));
  // Even: [h, t, windows 0 .. l-1] -> rows -4, -2, 0, 2, .., 2l-2. Odd: [windows 1 .. l, h, t]
  // -> rows 1, 3, .., 2l-1, 2l+1, 2l+3.
  for (int phase = 0; phase < 2; ++phase) {
    const Conv& conv = phase == 0 ? layer.even : layer.odd;
    const float* a = phase == 0 ? columns : windows + width;
    float* c_rows = phase == 0 ? out - 4 * o : out + o;
    const dnnl_status_t status = dnnl_sgemm('N', 'N', l + 2, o, width, 1.0f, a, width,
                                            conv.weight.data(), o, 0.0f, c_rows, 2 * o);
    TORCH_CHECK(status == dnnl_success, "dnnl_sgemm failed with status ", static_cast<int>(status));
  }
  const float* e_h = out - 4 * o;
  const float* e_t = out - 2 * o;
  const float* o_h = out + (2 * l + 1) * o;
  const float* o_t = out + (2 * l + 3) * o;
  float* first = out;
  float* second = out + o;
  float* before_last = out + (2 * l - 2) * o;
  float* last = out + (2 * l - 1) * o;
  for (int64_t i = 0; i < o; ++i) {
    first[i] += o_h[i] - e_h[i];
    second[i] += e_h[i];
    before_last[i] += o_t[i];
    last[i] += e_t[i] - o_t[i];
  }
  AddBiasAndActivate(layer.even.bias.data(), extra_bias, 2 * l, o, leaky, out);
}

void TimeMajorNetwork::EncodeMotion(const float* x, int64_t tp, float* motion) const {
  Scratch& s = ThreadScratch();
  constexpr int64_t kPad = 3;
  int64_t n = tp, c = kInputChannels;
  float* in = Ensure(&s.a, (n + 2 * kPad) * c);
  std::memcpy(in + kPad * c, x, n * c * sizeof(float));
  for (int i = 0; i < 3; ++i) {
    ReflectRows(in, n, kPad, c);
    const Conv& conv = motion_[i];
    const int64_t out_rows = (n + 2 * kPad - conv.kernel) / conv.stride + 1;
    if (i == 2) {
      RunConv(conv, in, n + 2 * kPad, motion, /*leaky=*/true);
      TrimScratch();
      return;
    }
    std::vector<float>* next_buf = (i == 0) ? &s.b : &s.a;
    float* next = Ensure(next_buf, (out_rows + 2 * kPad) * conv.out);
    RunConv(conv, in, n + 2 * kPad, next + kPad * conv.out, /*leaky=*/true);
    in = next, n = out_rows, c = conv.out;
  }
}

void TimeMajorNetwork::StaticEncode(const Conv (&convs)[3], bool average, const float* x,
                                    int64_t tp, float* code) const {
  Scratch& s = ThreadScratch();
  constexpr int64_t kPad = 2;
  int64_t n = tp, c = kStructureChannels;
  float* in = Ensure(&s.a, (n + 2 * kPad) * c);
  for (int64_t t = 0; t < n; ++t) {
    std::memcpy(in + (kPad + t) * c, x + t * kInputChannels, c * sizeof(float));
  }
  std::vector<float> conv_out;
  for (int i = 0; i < 3; ++i) {
    ReflectRows(in, n, kPad, c);
    const Conv& conv = convs[i];
    const int64_t out_rows = n + 2 * kPad - conv.kernel + 1;
    float* y = Ensure(&s.b, out_rows * conv.out);
    RunConv(conv, in, n + 2 * kPad, y, /*leaky=*/true);
    const int64_t pooled = out_rows / 2;
    if (i == 2) {
      // Pool pairs, then over time (mean or max).
      conv_out.resize(pooled * conv.out);
      PoolPairs(y, out_rows, conv.out, average, conv_out.data());
      for (int64_t j = 0; j < conv.out; ++j) {
        float acc = average ? 0.f : conv_out[j];
        for (int64_t t = 0; t < pooled; ++t) {
          const float v = conv_out[t * conv.out + j];
          acc = average ? acc + v : std::max(acc, v);
        }
        code[j] = average ? acc / static_cast<float>(pooled) : acc;
      }
      TrimScratch();
      return;
    }
    float* next = Ensure(&s.a, (pooled + 2 * kPad) * conv.out);
    PoolPairs(y, out_rows, conv.out, average, next + kPad * conv.out);
    in = next, n = pooled, c = conv.out;
  }
}

void TimeMajorNetwork::EncodeStructure(const float* x, int64_t tp, float* body, float* view) const {
  if (body != nullptr) StaticEncode(body_, /*average=*/true, x, tp, body);
  if (view != nullptr) StaticEncode(view_, /*average=*/false, x, tp, view);
}

void TimeMajorNetwork::Decode(const float* motion, int64_t l, const float* body, const float* view,
                              float* decoded) const {
  // The body and view channels of conv0, summed over its taps: one bias per output channel.
  const int64_t o0 = decoder_[0].even.out;
  std::vector<float> code_bias(o0, 0.f);
  for (int64_t j = 0; j < kBodyCodeChannels + kViewCodeChannels; ++j) {
    const float v = j < kBodyCodeChannels ? body[j] : view[j - kBodyCodeChannels];
    const float* row = code_matrix_.data() + j * o0;
    for (int64_t i = 0; i < o0; ++i) code_bias[i] += v * row[i];
  }
  // Layer outputs: [2l, 256] and [4l, 128], in buffers that the layers themselves do not use.
  Scratch& s = ThreadScratch();
  // Each layer's output has kUpsampleMargin spare rows each side (RunUpsampleConv).
  const int64_t o1 = decoder_[1].even.out, o2 = decoder_[2].even.out;
  float* y0 = Ensure(&s.decoder0, (2 * l + 2 * kUpsampleMargin) * o0) + kUpsampleMargin * o0;
  float* y1 = Ensure(&s.decoder1, (4 * l + 2 * kUpsampleMargin) * o1) + kUpsampleMargin * o1;
  float* y2 = Ensure(&s.decoder2, (8 * l + 2 * kUpsampleMargin) * o2) + kUpsampleMargin * o2;
  RunUpsampleConv(decoder_[0], motion, l, y0, /*leaky=*/true, code_bias.data());
  RunUpsampleConv(decoder_[1], y0, 2 * l, y1, /*leaky=*/true);
  RunUpsampleConv(decoder_[2], y1, 4 * l, y2, /*leaky=*/false);
  std::memcpy(decoded, y2, 8 * l * o2 * sizeof(float));
  TrimScratch();
}

}  // namespace transmomo
