// The benchmark's error measure (model-reference.md §5, with our unit): prediction and truth
// [T, 15, 2] are hip-aligned (the mid-hip subtracted in every frame; the hip then counts with
// zero error), and the errors are divided by the target character's height, so an MAE of 0.01
// is 1 % of body height. Sums are kept so that pairs of different lengths aggregate by frames.
// Beside the position error: the acceleration error (jitter; the mean over frames and joints of
// |a_pred - a_true|, a = x[t+1] - 2 x[t] + x[t-1], on the joints as they are, in body heights
// per frame squared) and the limb-length variation (the coefficient of variation over time of
// each of the 14 limbs' 2D lengths, their mean, one value per pair).
#ifndef TRANSMOMO_EVALUATION_METRICS_H_
#define TRANSMOMO_EVALUATION_METRICS_H_

#include <torch/torch.h>

#include <array>

namespace transmomo {

struct ErrorSums {
  double squared = 0;             // sum of squared normalized errors
  double absolute = 0;            // sum of absolute normalized errors
  double count = 0;               // joints x coordinates x frames
  double acceleration = 0;        // sum of |a_pred - a_true| (body heights per frame squared)
  double acceleration_count = 0;  // joints x (frames - 2)
  double limb_variation = 0;      // sum over pairs of the prediction's mean limb-length CV
  double pairs = 0;
  void Add(const ErrorSums& o) {
    squared += o.squared;
    absolute += o.absolute;
    count += o.count;
    acceleration += o.acceleration;
    acceleration_count += o.acceleration_count;
    limb_variation += o.limb_variation;
    pairs += o.pairs;
  }
  double mse() const { return count > 0 ? squared / count : 0; }
  double mae() const { return count > 0 ? absolute / count : 0; }
  double acceleration_error() const {
    return acceleration_count > 0 ? acceleration / acceleration_count : 0;
  }
  double limb_cv() const { return pairs > 0 ? limb_variation / pairs : 0; }
};

// Each point's error [T, 15, 2] (float64) of a prediction against its truth ([T, 15, 2] each),
// both taken relative to their own mid-hip in every frame, divided by `height`.
torch::Tensor HipAlignedDeviations(const torch::Tensor& prediction, const torch::Tensor& truth,
                                   double height);

// All the measures of one prediction against its truth, [T, 15, 2] each.
ErrorSums HipAlignedErrors(const torch::Tensor& prediction, const torch::Tensor& truth,
                           double height);

// Mean over frames and joints of |a| of joints [T, 15, 2], divided by `height` (0 when T < 3):
// how much a sequence shakes.
double MeanAcceleration(const torch::Tensor& joints, double height);

// The mean over the 14 limbs of the coefficient of variation over time of their 2D lengths.
double LimbLengthVariation(const torch::Tensor& joints);

// The proportions error of a per-limb-group length estimate [8] against the true lengths [8]
// (any units, positive): per group |estimate / (s x truth) - 1|, s the geometric mean of
// estimate / truth over the groups (the common scale, which the placement carries, removed).
std::array<double, 8> ProportionErrors(const torch::Tensor& estimate, const torch::Tensor& truth);

// The same without removing the scale: per group |estimate / truth - 1| (one unit for both).
std::array<double, 8> LengthErrors(const torch::Tensor& estimate, const torch::Tensor& truth);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_METRICS_H_
