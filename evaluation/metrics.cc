// Hip-aligned, height-normalized errors; see metrics.h.
#include "evaluation/metrics.h"

#include "model/skeleton.h"

namespace transmomo {
namespace {

// The accelerations x[t+1] - 2 x[t] + x[t-1] of [T, 15, 2] (T >= 3): [T - 2, 15, 2], doubles.
torch::Tensor Accelerations(const torch::Tensor& x) {
  auto d = x.to(torch::kFloat64);
  const int64_t n = d.size(0) - 2;
  return d.narrow(0, 2, n) - 2 * d.narrow(0, 1, n) + d.narrow(0, 0, n);
}

}  // namespace

torch::Tensor HipAlignedDeviations(const torch::Tensor& prediction, const torch::Tensor& truth,
                                   double height) {
  TORCH_CHECK(prediction.sizes() == truth.sizes(), "prediction and truth differ in shape");
  auto p = prediction - prediction.narrow(1, kMidHip, 1);
  auto t = truth - truth.narrow(1, kMidHip, 1);
  return (p - t).to(torch::kFloat64) / height;
}

ErrorSums HipAlignedErrors(const torch::Tensor& prediction, const torch::Tensor& truth,
                           double height) {
  auto e = HipAlignedDeviations(prediction, truth, height);
  ErrorSums s;
  s.squared = e.pow(2).sum().item<double>();
  s.absolute = e.abs().sum().item<double>();
  s.count = static_cast<double>(e.numel());
  if (prediction.size(0) >= 3) {
    auto a = (Accelerations(prediction) - Accelerations(truth)).norm(2, -1) / height;
    s.acceleration = a.sum().item<double>();
    s.acceleration_count = static_cast<double>(a.numel());
  }
  s.limb_variation = LimbLengthVariation(prediction);
  s.pairs = 1;
  return s;
}

double MeanAcceleration(const torch::Tensor& joints, double height) {
  if (joints.size(0) < 3) return 0;
  return Accelerations(joints).norm(2, -1).mean().item<double>() / height;
}

double LimbLengthVariation(const torch::Tensor& joints) {
  if (joints.size(0) < 2) return 0;
  auto d = joints.to(torch::kFloat64);
  double sum = 0;
  for (const auto& limb : kLimbs) {
    auto len = (d.select(1, limb.child) - d.select(1, limb.parent)).norm(2, -1);
    sum += (len.std(/*unbiased=*/false) / len.mean().clamp_min(1e-12)).item<double>();
  }
  return sum / kNumLimbs;
}

std::array<double, 8> LengthErrors(const torch::Tensor& estimate, const torch::Tensor& truth) {
  auto ratio = (estimate.to(torch::kDouble) / truth.to(torch::kDouble)).contiguous();
  std::array<double, 8> out{};
  const double* r = ratio.data_ptr<double>();
  for (int g = 0; g < 8; ++g) out[g] = std::abs(r[g] - 1.0);
  return out;
}

std::array<double, 8> ProportionErrors(const torch::Tensor& estimate, const torch::Tensor& truth) {
  const auto e = estimate.to(torch::kDouble), t = truth.to(torch::kDouble);
  const double scale = std::exp((e / t).log().mean().item<double>());
  return LengthErrors(e / scale, t);
}

}  // namespace transmomo
