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
  std::vector<float> edge_in, edge_out;
  std::vector<float> decoder0, decoder1;  // the decoder's first two layer outputs
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

void TrimScratch() {
  Scratch& s = ThreadScratch();
  for (auto* v : {&s.columns, &s.a, &s.b, &s.edge_in, &s.edge_out, &s.decoder0, &s.decoder1}) {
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
  layer.full = MakeConv(weight, bias, 1);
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
  for (int64_t t = 0; t < rows; ++t) {
    float* r = out + t * o;
    if (extra_bias != nullptr) {
      for (int64_t i = 0; i < o; ++i) r[i] += bias[i] + extra_bias[i];
    } else {
      for (int64_t i = 0; i < o; ++i) r[i] += bias[i];
    }
    if (leaky) {
      for (int64_t i = 0; i < o; ++i) r[i] = r[i] > 0 ? r[i] : kSlope * r[i];
    }
  }
}

void TimeMajorNetwork::RunUpsampleConv(const UpsampleConv& layer, const float* x, int64_t l,
                                       float* out, bool leaky, const float* extra_bias) {
  const int64_t c = layer.full.in, o = layer.full.out;
  Scratch& s = ThreadScratch();
  // The interior: x padded with 2 zero rows each side (their values only reach the end
  // outputs, which are replaced below). Window r of the padded rows (x rows r-2 .. r+1) is what
  // even output 2r reads and what odd output 2(r-1)+1 reads, so one im2col of l+1 windows serves
  // both phases, and each phase's product writes every other output row (ldc = 2O). The
  // windows are copied from x directly; rows outside x are zeros.
  const int64_t width = 4 * c;
  float* columns = Ensure(&s.columns, (l + 1) * width);
  for (int64_t r = 0; r <= l; ++r) {
    float* window = columns + r * width;
    const int64_t first = std::max<int64_t>(r - 2, 0), last = std::min<int64_t>(r + 1, l - 1);
    const int64_t lead = first - (r - 2);  // zero rows before x starts
    std::memset(window, 0, lead * c * sizeof(float));
    std::memcpy(window + lead * c, x + first * c, (last - first + 1) * c * sizeof(float));
    std::memset(window + (lead + last - first + 1) * c, 0, (r + 1 - last) * c * sizeof(float));
  }
  for (int phase = 0; phase < 2; ++phase) {
    const Conv& conv = phase == 0 ? layer.even : layer.odd;
    const dnnl_status_t status =
        dnnl_sgemm('N', 'N', l, o, width, 1.0f, columns + phase * width, width, conv.weight.data(),
                   o, 0.0f, out + phase * o, 2 * o);
    TORCH_CHECK(status == dnnl_success, "dnnl_sgemm failed with status ", static_cast<int>(status));
  }
  AddBiasAndActivate(layer.even.bias.data(), extra_bias, 2 * l, o, leaky, out);
  // The 3 outputs at each end see the reflection padding of the upsampled signal: the 9 input
  // rows they read are [x1 x1 x0 x0 x0 x1 x1 x2 x2] and [a a b b c c c b b] (a, b, c = the last 3).
  const int64_t head[9] = {1, 1, 0, 0, 0, 1, 1, 2, 2};
  const int64_t tail[9] = {l - 3, l - 3, l - 2, l - 2, l - 1, l - 1, l - 1, l - 2, l - 2};
  float* edge = Ensure(&s.edge_in, 9 * c);
  float* edge_out = Ensure(&s.edge_out, 3 * o);
  for (const auto* rows : {head, tail}) {
    for (int j = 0; j < 9; ++j) std::memcpy(edge + j * c, x + rows[j] * c, c * sizeof(float));
    RunConv(layer.full, edge, 9, edge_out, leaky, extra_bias);
    float* dst = out + (rows == head ? 0 : 2 * l - 3) * o;
    std::memcpy(dst, edge_out, 3 * o * sizeof(float));
  }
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
  const int64_t o0 = decoder_[0].full.out;
  std::vector<float> code_bias(o0, 0.f);
  for (int64_t j = 0; j < kBodyCodeChannels + kViewCodeChannels; ++j) {
    const float v = j < kBodyCodeChannels ? body[j] : view[j - kBodyCodeChannels];
    const float* row = code_matrix_.data() + j * o0;
    for (int64_t i = 0; i < o0; ++i) code_bias[i] += v * row[i];
  }
  // Layer outputs: [2l, 256] and [4l, 128], in buffers that the layers themselves do not use.
  Scratch& s = ThreadScratch();
  float* y0 = Ensure(&s.decoder0, 2 * l * o0);
  float* y1 = Ensure(&s.decoder1, 4 * l * decoder_[1].full.out);
  RunUpsampleConv(decoder_[0], motion, l, y0, /*leaky=*/true, code_bias.data());
  RunUpsampleConv(decoder_[1], y0, 2 * l, y1, /*leaky=*/true);
  RunUpsampleConv(decoder_[2], y1, 4 * l, decoded, /*leaky=*/false);
  TrimScratch();
}

}  // namespace transmomo
