// The benchmark's error measure (model-reference.md §5, with our unit): prediction and truth
// [T, 15, 2] are hip-aligned (the mid-hip subtracted in every frame; the hip then counts with
// zero error), and the errors are divided by the target character's height, so an MAE of 0.01
// is 1 % of body height. Sums are kept so that pairs of different lengths aggregate by frames.
#ifndef TRANSMOMO_EVALUATION_METRICS_H_
#define TRANSMOMO_EVALUATION_METRICS_H_

#include <torch/torch.h>

namespace transmomo {

struct ErrorSums {
  double squared = 0;   // sum of squared normalized errors
  double absolute = 0;  // sum of absolute normalized errors
  double count = 0;     // joints x coordinates x frames
  void Add(const ErrorSums& o) {
    squared += o.squared;
    absolute += o.absolute;
    count += o.count;
  }
  double mse() const { return count > 0 ? squared / count : 0; }
  double mae() const { return count > 0 ? absolute / count : 0; }
};

ErrorSums HipAlignedErrors(const torch::Tensor& prediction, const torch::Tensor& truth,
                           double height);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_METRICS_H_
