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
    return pooling_ == Pooling::kAverage ? F::avg_pool1d(t, F::AvgPool1dFuncOptions(2).stride(2))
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

DecoderImpl::UpsampleConvKernels DecoderImpl::Kernels(const torch::Tensor& weight,
                                                      const torch::Tensor& bias) {
  auto w = [&](int k) { return weight.narrow(2, k, 1); };
  auto zero = torch::zeros_like(w(0));
  auto even = torch::cat({w(0), w(1) + w(2), w(3) + w(4), w(5) + w(6), zero}, 2);  // x[i-2 .. i+1]
  auto odd = torch::cat({zero, w(0) + w(1), w(2) + w(3), w(4) + w(5), w(6)}, 2);   // x[i-1 .. i+2]
  UpsampleConvKernels k;
  k.phases = torch::cat({even, odd}, 0);
  k.phase_bias = torch::cat({bias, bias}, 0);
  k.full = weight;
  k.bias = bias;
  return k;
}

// conv1d(reflect_pad3(upsample2(x)), full, bias) computed polyphase: x [B, C, L], L >= 3 ->
// [B, O, 2L]. Output 2i uses x[i-2 .. i+1] with the even kernel, output 2i+1 uses x[i-1 .. i+2]
// with the odd kernel (one convolution computes both); the first and last 3 outputs see the
// reflection padding of the upsampled signal, which no padding of x reproduces, so they are
// computed directly. Splits, not narrows, cut the tensors: their backward passes are one
// concatenation instead of a zero-filled full-size gradient per slice.
torch::Tensor DecoderImpl::UpsampleConv(const torch::Tensor& x, const UpsampleConvKernels& k) {
  const int64_t b = x.size(0), l = x.size(2), o = k.full.size(0);
  auto padded = F::pad(x, F::PadFuncOptions({2, 2}));  // values at the ends are replaced below
  auto both = F::conv1d(padded, k.phases, F::Conv1dFuncOptions().bias(k.phase_bias));  // [B,2O,L]
  auto interleaved = both.view({b, 2, o, l}).permute({0, 2, 3, 1}).reshape({b, o, 2 * l});
  auto ends = x.split_with_sizes({3, l - 3}, 2);
  auto last = x.split_with_sizes({l - 3, 3}, 2);
  auto head_in = ReflectPad(Upsample2(ends[0]), 3).split_with_sizes({9, 3}, 2)[0];
  auto tail_in = ReflectPad(Upsample2(last[1]), 3).split_with_sizes({3, 9}, 2)[1];
  auto head = F::conv1d(head_in, k.full, F::Conv1dFuncOptions().bias(k.bias));
  auto tail = F::conv1d(tail_in, k.full, F::Conv1dFuncOptions().bias(k.bias));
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
    k->phases = k->phases.contiguous().clone();
    k->phase_bias = k->phase_bias.clone();
    k->full = k->full.contiguous().clone();
    k->bias = k->bias.clone();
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
  return head_->forward(y.transpose(1, 2)).squeeze(2);  // [B,T/8]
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
