// The TransMoMo network in LibTorch: motion, structure (body) and view encoders, the decoder,
// and the temporal patch discriminator, layer for layer as the authors' implementation
// (../shared/notes/model-reference.md §2).
//
// Shapes (B = batch, T = frames, a multiple of 8 and at least 24):
//   network input       [B, 30, T]   15 "joints" x (x, y) in the normalized learning space,
//                                    channel = 2 * joint + coord, joint 14 = root velocity
//   motion code         [B, 128, T/8]
//   body code           [B, 256]     (per-step sequence [B, 256, T'] for the triplet loss)
//   view code           [B, 8]       (per-step sequence [B, 8, T'])
//   decoder output      [B, 45, T]   15 x (horizontal, depth, vertical), channel = 3 * joint + axis
#ifndef TRANSMOMO_MODEL_NETWORK_H_
#define TRANSMOMO_MODEL_NETWORK_H_

#include <torch/torch.h>

#include <array>

#include "model/code_sizes.h"  // kInputChannels, kMotionCodeChannels, ...

namespace transmomo {

// Motion encoder E_m: 3 x [ReflectionPad(3), Conv1d(k8, s2), LeakyReLU(0.2)], channels
// 30-64-128-128.
class MotionEncoderImpl : public torch::nn::Module {
 public:
  MotionEncoderImpl();
  torch::Tensor forward(const torch::Tensor& x);  // [B,30,T] -> [B,128,T/8]

 private:
  torch::nn::Conv1d conv0_{nullptr}, conv1_{nullptr}, conv2_{nullptr};
};
TORCH_MODULE(MotionEncoder);

// A static (pooled) encoder, used for the body code (average pooling, channels 28-64-128-256)
// and the view code (max pooling, channels 28-64-32-8):
// 3 x [ReflectionPad(2), Conv1d(k7, s1), LeakyReLU(0.2), Pool(2, 2)], then pooling over time.
class StaticEncoderImpl : public torch::nn::Module {
 public:
  enum class Pooling { kAverage, kMax };
  StaticEncoderImpl(std::array<int64_t, 4> channels, Pooling pooling);

  // x: [B,30,T] or [B,28,T] (only the first 28 channels are read).
  // Returns the per-step code [B, C, T'] (T' = 6 at T = 64).
  torch::Tensor ForwardSequence(const torch::Tensor& x);
  // Pools a per-step code over time: [B, C, T'] -> [B, C].
  torch::Tensor Pool(const torch::Tensor& sequence) const;
  torch::Tensor forward(const torch::Tensor& x) { return Pool(ForwardSequence(x)); }

 private:
  Pooling pooling_;
  torch::nn::Conv1d conv0_{nullptr}, conv1_{nullptr}, conv2_{nullptr};
};
TORCH_MODULE(StaticEncoder);

// Decoder: concat(motion, body, view broadcast over time) [B,392,L], then
// 3 x [Upsample(x2 nearest), ReflectionPad(3), Conv1d(k7)], channels 392-256-128-45,
// Dropout(0.2) + LeakyReLU after the first two convs; the last conv is linear.
class DecoderImpl : public torch::nn::Module {
 public:
  DecoderImpl();
  // motion [B,128,L], body [B,256], view [B,8] -> [B,45,8L]. L >= 3.
  // Computed with two exact reformulations that cut the arithmetic to about 0.37x:
  // (1) the body and view channels are constant over time, and stay constant through nearest
  //     upsampling and reflection padding, so their part of the first convolution is a
  //     per-channel bias computed once; (2) a kernel-7 convolution after 2x nearest upsampling
  //     is, away from the 3 samples at each end, two kernel-4 convolutions (one per output
  //     phase) on the un-upsampled input; the 3 outputs at each end are one matrix product on
  //     the 3 input samples they read.
  torch::Tensor forward(const torch::Tensor& motion, const torch::Tensor& body,
                        const torch::Tensor& view);
  // The same function computed literally as the reference does (for tests and benchmarks).
  torch::Tensor ForwardReference(const torch::Tensor& motion, const torch::Tensor& body,
                                 const torch::Tensor& view);

  // Derives the reformulated kernels once from the current weights, for inference: later
  // forward() calls in eval mode use them instead of re-deriving them per call. Call again
  // after the weights change; training mode never uses them.
  void PrepareInference();
  // Dropout probability used in training mode (the reference's 0.2; FastDropout's masks).
  void SetDropout(double p) { dropout_->options.p(p); }

 private:
  // Kernels of one upsample-conv layer, derived from its [O, C, 7] kernel: the even and odd
  // output phases [O, C, 4] each with the layer's bias [O], and the first and last 3 outputs as
  // matrices [3O, 3C] on the first and last 3 input samples, with the bias repeated [3O].
  struct UpsampleConvKernels {
    torch::Tensor even, odd, head, tail, bias, end_bias;
  };
  static UpsampleConvKernels Kernels(const torch::Tensor& weight, const torch::Tensor& bias);
  static torch::Tensor UpsampleConv(const torch::Tensor& x, const UpsampleConvKernels& k);
  // dropout_'s probability, applied by FastDropout (fast_dropout.h) in training mode.
  torch::Tensor Dropout(const torch::Tensor& x) const;

  torch::nn::Conv1d conv0_{nullptr}, conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Dropout dropout_{nullptr};
  bool prepared_ = false;
  UpsampleConvKernels k0_, k1_, k2_;
  torch::Tensor code_matrix_;  // [264, 256]: summed conv0 kernel of the body/view channels
};
TORCH_MODULE(Decoder);

// The polyphase kernels of an upsample(x2)-reflect(3)-conv(7) layer's [O, C, 7] kernel, away
// from the 3 outputs at each end: {even, odd}, [O, C, 4] each; output 2i reads x[i-2 .. i+1]
// with the even kernel, output 2i+1 reads x[i-1 .. i+2] with the odd one. Differentiable.
std::array<torch::Tensor, 2> UpsampleConvPhaseKernels(const torch::Tensor& weight);

// Temporal patch discriminator (LSGAN): 3 x [ReflectionPad(3), Conv1d(k8, s2), LeakyReLU(0.2)],
// channels 30-64-96-128, then Linear(128 -> 1) per time step. [B,30,T] -> logits [B, T/8].
class DiscriminatorImpl : public torch::nn::Module {
 public:
  DiscriminatorImpl();
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv1d conv0_{nullptr}, conv1_{nullptr}, conv2_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(Discriminator);

// The auto-encoder: the three encoders and the decoder (1,513,365 parameters).
class AutoEncoderImpl : public torch::nn::Module {
 public:
  AutoEncoderImpl();
  MotionEncoder motion_encoder{nullptr};
  StaticEncoder body_encoder{nullptr};
  StaticEncoder view_encoder{nullptr};
  Decoder decoder{nullptr};
};
TORCH_MODULE(AutoEncoder);

// Kaiming-normal (fan-in, a = 0) weights and zero biases for every Conv1d/Linear, as the
// reference's weights_init('kaiming').
void InitKaiming(torch::nn::Module& module);
// N(0, 0.02) weights and zero biases (the reference re-initialises the discriminator so).
void InitGaussian(torch::nn::Module& module, double stddev = 0.02);

int64_t CountParameters(const torch::nn::Module& module);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_NETWORK_H_
