// Inverted dropout with a cheaper mask than LibTorch's: torch::nn::Dropout draws one Mersenne
// Twister number per element in a serial loop (bernoulli_ on CPU without MKL; its share of a
// training step: docs/performance.md, "Measurements behind design choices"). Here one SplitMix64 word gives four 16-bit uniforms, filled in parallel chunks of 64 K
// elements, each chunk seeded from one draw of LibTorch's default CPU generator, so a run stays
// reproducible from the seed, independent of the thread count, and resumes with the checkpointed
// generator state. Same semantics as torch::nn::Dropout in training mode: each element is kept
// with probability 1 - p and scaled by 1 / (1 - p), else zeroed; p is rounded to a multiple of
// 1 / 65536.
#ifndef TRANSMOMO_MODEL_FAST_DROPOUT_H_
#define TRANSMOMO_MODEL_FAST_DROPOUT_H_

#include <torch/torch.h>

namespace transmomo {

// x (float, any shape) times a fresh keep mask; p in [0, 1). p == 0 returns x itself.
// Differentiable in x (the mask is a constant).
torch::Tensor FastDropout(const torch::Tensor& x, double p);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_FAST_DROPOUT_H_
