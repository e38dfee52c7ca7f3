// Layer definitions of the TransMoMo network; see network.h.
#include "model/network.h"

#include "model/fast_dropout.h"

namespace transmomo {
namespace {

namespace F = torch::nn::functional;

constexpr double kSlope = 0.2;

torch::nn::Conv1d MakeConv(int64_t in, int64_t out, int64_t kernel, int64_t stride) {
  return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, kernel).stride(stride).bias(true));
}

torch::Tensor ReflectPad(const torch::Tensor& x, int64_t pad) {
  return F::pad(x, F::PadFuncOptions({pad, pad}).mode(torch::kReflect));
}

torch::Tensor LeakyRelu(const torch::Tensor& x) {
  return F::leaky_relu(x, F::LeakyReLUFuncOptions().negative_slope(kSlope));
}

// Nearest-neighbour upsampling by 2 along time: [B,C,L] -> [B,C,2L].
torch::Tensor Upsample2(const torch::Tensor& x) {
  return x.unsqueeze(3)
      .expand({x.size(0), x.size(1), x.size(2), 2})
      .reshape({x.size(0), x.size(1), 2 * x.size(2)});
}

}  // namespace

MotionEncoderImpl::MotionEncoderImpl() {
  conv0_ = register_module("conv0", MakeConv(kInputChannels, 64, 8, 2));
  conv1_ = register_module("conv1", MakeConv(64, 128, 8, 2));
  conv2_ = register_module("conv2", MakeConv(128, kMotionCodeChannels, 8, 2));
}

torch::Tensor MotionEncoderImpl::forward(const torch::Tensor& x) {
  auto y = LeakyRelu(conv0_->forward(ReflectPad(x, 3)));
  y = LeakyRelu(conv1_->forward(ReflectPad(y, 3)));
  return LeakyRelu(conv2_->forward(ReflectPad(y, 3)));
}

StaticEncoderImpl::StaticEncoderImpl(std::array<int64_t, 4> channels, Pooling pooling)
    : pooling_(pooling) {
  conv0_ = register_module("conv0", MakeConv(channels[0], channels[1], 7, 1));
  conv1_ = register_module("conv1", MakeConv(channels[1], channels[2], 7, 1));
  conv2_ = register_module("conv2", MakeConv(channels[2], channels[3], 7, 1));
}

torch::Tensor StaticEncoderImpl::ForwardSequence(const torch::Tensor& x) {
  auto y = x.size(1) == kStructureChannels
               ? x
               : x.split_with_sizes({kStructureChannels, x.size(1) - kStructureChannels}, 1)[0];
  auto pool = [this](const torch::Tensor& t) {
    // Average pooling as the mean of each pair of steps (a trailing odd step is dropped, as
    // avg_pool1d does): LibTorch's avg_pool kernels on [B, C, 1, L] cost several times more.
    const int64_t n = t.size(2) / 2;
    return pooling_ == Pooling::kAverage
               ? t.narrow(2, 0, 2 * n).reshape({t.size(0), t.size(1), n, 2}).mean(3)
               : F::max_pool1d(t, F::MaxPool1dFuncOptions(2).stride(2));
  };
  y = pool(LeakyRelu(conv0_->forward(ReflectPad(y, 2))));
  y = pool(LeakyRelu(conv1_->forward(ReflectPad(y, 2))));
  return pool(LeakyRelu(conv2_->forward(ReflectPad(y, 2))));
}

torch::Tensor StaticEncoderImpl::Pool(const torch::Tensor& sequence) const {
  return pooling_ == Pooling::kAverage ? sequence.mean(2) : std::get<0>(sequence.max(2));
}

DecoderImpl::DecoderImpl() {
  const int64_t in = kMotionCodeChannels + kBodyCodeChannels + kViewCodeChannels;
  conv0_ = register_module("conv0", MakeConv(in, 256, 7, 1));
  conv1_ = register_module("conv1", MakeConv(256, 128, 7, 1));
  conv2_ = register_module("conv2", MakeConv(128, kOutputChannels, 7, 1));
  dropout_ = register_module("dropout", torch::nn::Dropout(0.2));
}

namespace {

// Which input sample of x (relative to the first of the 3 samples an end output reads) tap k of
// output n sees in conv7(reflect_pad3(upsample2(x))), for x of length l: the padded index is
// n + k - 3, reflected into [0, 2l), then halved by the nearest-neighbour upsampling.
int64_t EndSample(int64_t n, int64_t k, int64_t l) {
  int64_t j = n + k - 3;
  if (j < 0) j = -j;
  if (j >= 2 * l) j = 2 * (2 * l - 1) - j;
  return j / 2;
}

// Constant 0/1 matrices that turn a [O, C, 7] kernel into the reformulated ones by one matrix
// product over the taps: [7, 8] for the even and odd phase kernels (4 taps each), and [7, 9]
// for the head and the tail, column 3t + s = output t's weight on end sample s.
struct TapSelections {
  torch::Tensor phases, head, tail;
};

const TapSelections& Selections() {
  static const TapSelections selections = [] {
    TapSelections t;
    t.phases = torch::zeros({7, 8});
    for (int64_t k = 0; k < 7; ++k) {
      t.phases[k][(k + 1) / 2] = 1.0;  // even output 2i: taps on x[i-2 .. i+1]
      t.phases[k][4 + k / 2] = 1.0;    // odd output 2i+1: taps on x[i-1 .. i+2]
    }
    constexpr int64_t kLength = 8;  // any length >= 3 gives the same relative pattern
    t.head = torch::zeros({7, 9});
    t.tail = torch::zeros({7, 9});
    for (int64_t out = 0; out < 3; ++out) {
      for (int64_t k = 0; k < 7; ++k) {
        t.head[k][3 * out + EndSample(out, k, kLength)] += 1.0;
        const int64_t n = 2 * kLength - 3 + out;
        t.tail[k][3 * out + EndSample(n, k, kLength) - (kLength - 3)] += 1.0;
      }
    }
    return t;
  }();
  return selections;
}

// [O, C, 7] x [7, 9] -> the 3 end outputs as one matrix [3O, 3C]: rows (t, o) with t major,
// columns (c, s) with c major, so that end samples [B, C * 3] times its transpose give
// [B, 3 (t), O].
torch::Tensor EndMatrix(const torch::Tensor& weight, const torch::Tensor& selection) {
  const int64_t o = weight.size(0), c = weight.size(1);
  return torch::matmul(weight, selection)
      .view({o, c, 3, 3})
      .permute({2, 0, 1, 3})
      .reshape({3 * o, 3 * c});
}

}  // namespace

std::array<torch::Tensor, 2> UpsampleConvPhaseKernels(const torch::Tensor& weight) {
  auto phases = torch::matmul(weight, Selections().phases).split(4, 2);
  return {phases[0], phases[1]};
}

DecoderImpl::UpsampleConvKernels DecoderImpl::Kernels(const torch::Tensor& weight,
                                                      const torch::Tensor& bias) {
  const auto& sel = Selections();
  auto [even, odd] = UpsampleConvPhaseKernels(weight);
  UpsampleConvKernels k;
  k.even = even;
  k.odd = odd;
  k.head = EndMatrix(weight, sel.head);
  k.tail = EndMatrix(weight, sel.tail);
  k.bias = bias;
  k.end_bias = bias.repeat({3});
  return k;
}

// conv1d(reflect_pad3(upsample2(x)), full, bias) computed polyphase: x [B, C, L], L >= 3 ->
// [B, O, 2L]. Output 2i uses x[i-2 .. i+1] with the even kernel, output 2i+1 uses x[i-1 .. i+2]
// with the odd kernel (two 4-tap convolutions on zero-padded x). The first and last 3 outputs
// see the reflection padding of the upsampled signal, which no padding of x reproduces; each
// group of 3 is a linear function of 3 samples of x, computed as one matrix product (run as a
// convolution, those 3 outputs cost about as much as the whole interior). Splits, not narrows, cut
// the tensors: their backward passes are one concatenation instead of a zero-filled full-size
// gradient per slice.
torch::Tensor DecoderImpl::UpsampleConv(const torch::Tensor& x, const UpsampleConvKernels& k) {
  const int64_t b = x.size(0), c = x.size(1), l = x.size(2), o = k.even.size(0);
  auto conv = [&](int64_t left, int64_t right, const torch::Tensor& kernel) {
    return F::conv1d(F::pad(x, F::PadFuncOptions({left, right})), kernel,
                     F::Conv1dFuncOptions().bias(k.bias));  // [B, O, L]
  };
  // Values at the ends are wrong here (zero padding) and are replaced below.
  auto interleaved = torch::stack({conv(2, 1, k.even), conv(1, 2, k.odd)}, 3).view({b, o, 2 * l});
  auto end = [&](const torch::Tensor& samples, const torch::Tensor& matrix) {  // [B, C, 3]
    return torch::addmm(k.end_bias, samples.reshape({b, 3 * c}), matrix.t())
        .view({b, 3, o})
        .transpose(1, 2);  // [B, O, 3]
  };
  auto head = end(x.split_with_sizes({3, l - 3}, 2)[0], k.head);
  auto tail = end(x.split_with_sizes({l - 3, 3}, 2)[1], k.tail);
  auto middle = interleaved.split_with_sizes({3, 2 * l - 6, 3}, 2)[1];
  return torch::cat({head, middle, tail}, 2);
}

void DecoderImpl::PrepareInference() {
  torch::NoGradGuard no_grad;
  const int64_t m = kMotionCodeChannels;
  const auto& w0 = conv0_->weight;
  k0_ = Kernels(w0.narrow(1, 0, m).contiguous(), conv0_->bias);
  k1_ = Kernels(conv1_->weight, conv1_->bias);
  k2_ = Kernels(conv2_->weight, conv2_->bias);
  for (auto* k : {&k0_, &k1_, &k2_}) {
    for (auto* t : {&k->even, &k->odd, &k->head, &k->tail, &k->bias, &k->end_bias}) {
      *t = t->contiguous().clone();
    }
  }
  code_matrix_ = w0.narrow(1, m, w0.size(1) - m).sum(2).t().contiguous().clone();
  prepared_ = true;
}

torch::Tensor DecoderImpl::Dropout(const torch::Tensor& x) const {
  return dropout_->is_training() ? FastDropout(x, dropout_->options.p()) : x;
}

torch::Tensor DecoderImpl::forward(const torch::Tensor& motion, const torch::Tensor& body,
                                   const torch::Tensor& view) {
  const bool cached = prepared_ && !is_training();
  // Below 16 code steps (128 frames) at inference, the literal form's 3 convolutions cost less
  // than the reformulation's 12 smaller ones (measured at batch 1, one thread).
  if (cached && motion.size(0) == 1 && motion.size(2) < 16)
    return ForwardReference(motion, body, view);
  const int64_t m = motion.size(1);
  const auto& w0 = conv0_->weight;  // [256, 392, 7]
  // Constant channels: the kernel summed over time, applied to the codes -> [B, 256].
  auto constant = torch::cat({body, view}, 1);
  auto code_bias =
      torch::matmul(constant, cached ? code_matrix_ : w0.narrow(1, m, w0.size(1) - m).sum(2).t());
  auto x = UpsampleConv(motion, cached ? k0_ : Kernels(w0.narrow(1, 0, m), conv0_->bias)) +
           code_bias.unsqueeze(2);
  x = LeakyRelu(Dropout(x));
  x = UpsampleConv(x, cached ? k1_ : Kernels(conv1_->weight, conv1_->bias));
  x = LeakyRelu(Dropout(x));
  return UpsampleConv(x, cached ? k2_ : Kernels(conv2_->weight, conv2_->bias));
}

torch::Tensor DecoderImpl::ForwardReference(const torch::Tensor& motion, const torch::Tensor& body,
                                            const torch::Tensor& view) {
  const int64_t b = motion.size(0), l = motion.size(2);
  auto x = torch::cat({motion, body.unsqueeze(2).expand({b, body.size(1), l}),
                       view.unsqueeze(2).expand({b, view.size(1), l})},
                      1);
  x = LeakyRelu(Dropout(conv0_->forward(ReflectPad(Upsample2(x), 3))));
  x = LeakyRelu(Dropout(conv1_->forward(ReflectPad(Upsample2(x), 3))));
  return conv2_->forward(ReflectPad(Upsample2(x), 3));
}

DiscriminatorImpl::DiscriminatorImpl() {
  conv0_ = register_module("conv0", MakeConv(kInputChannels, 64, 8, 2));
  conv1_ = register_module("conv1", MakeConv(64, 96, 8, 2));
  conv2_ = register_module("conv2", MakeConv(96, 128, 8, 2));
  head_ = register_module("head", torch::nn::Linear(128, 1));
}

torch::Tensor DiscriminatorImpl::forward(const torch::Tensor& x) {
  auto y = LeakyRelu(conv0_->forward(ReflectPad(x, 3)));
  y = LeakyRelu(conv1_->forward(ReflectPad(y, 3)));
  y = LeakyRelu(conv2_->forward(ReflectPad(y, 3)));     // [B,128,T/8]
  // Contiguous first: LibTorch 1.13's matmul does not fold a transposed 3-D input that requires
  // grad into one matrix product and falls back to a batched product per row instead.
  return head_->forward(y.transpose(1, 2).contiguous()).squeeze(2);  // [B,T/8]
}

AutoEncoderImpl::AutoEncoderImpl() {
  motion_encoder = register_module("motion_encoder", MotionEncoder());
  body_encoder = register_module(
      "body_encoder",
      StaticEncoder(std::array<int64_t, 4>{kStructureChannels, 64, 128, kBodyCodeChannels},
                    StaticEncoderImpl::Pooling::kAverage));
  view_encoder = register_module(
      "view_encoder",
      StaticEncoder(std::array<int64_t, 4>{kStructureChannels, 64, 32, kViewCodeChannels},
                    StaticEncoderImpl::Pooling::kMax));
  decoder = register_module("decoder", Decoder());
}

namespace {

// Zero biases; `init` for every other parameter (the Conv1d/Linear weights).
template <typename Init>
void InitWeights(torch::nn::Module& module, Init init) {
  torch::NoGradGuard no_grad;
  for (auto& item : module.named_parameters(/*recurse=*/true)) {
    const std::string& name = item.key();
    const bool bias = name.size() >= 4 && name.compare(name.size() - 4, 4, "bias") == 0;
    if (bias) {
      item.value().zero_();
    } else {
      init(item.value());
    }
  }
}

}  // namespace

void InitKaiming(torch::nn::Module& module) {
  InitWeights(module, [](torch::Tensor& w) {
    torch::nn::init::kaiming_normal_(w, /*a=*/0.0, torch::kFanIn, torch::kLeakyReLU);
  });
}

void InitGaussian(torch::nn::Module& module, double stddev) {
  InitWeights(module, [stddev](torch::Tensor& w) { w.normal_(0.0, stddev); });
}

int64_t CountParameters(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters(/*recurse=*/true)) n += p.numel();
  return n;
}

}  // namespace transmomo
