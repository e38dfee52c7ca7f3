// Hip-aligned, height-normalized errors; see metrics.h.
#include "evaluation/metrics.h"

#include "model/skeleton.h"

namespace transmomo {

ErrorSums HipAlignedErrors(const torch::Tensor& prediction, const torch::Tensor& truth,
                           double height) {
  TORCH_CHECK(prediction.sizes() == truth.sizes(), "prediction and truth differ in shape");
  auto p = prediction - prediction.narrow(1, kMidHip, 1);
  auto t = truth - truth.narrow(1, kMidHip, 1);
  auto e = (p - t).to(torch::kFloat64) / height;
  ErrorSums s;
  s.squared = e.pow(2).sum().item<double>();
  s.absolute = e.abs().sum().item<double>();
  s.count = static_cast<double>(e.numel());
  return s;
}

}  // namespace transmomo
