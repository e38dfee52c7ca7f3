// Lifting 2D keypoints with the network's depth; see lifting.h.
#include "model/lifting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "model/skeleton.h"
#include "model/whittaker.h"

namespace transmomo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Contiguous float32 copy (or the tensor itself) for raw access.
torch::Tensor Floats(const torch::Tensor& x) { return x.to(torch::kFloat32).contiguous(); }

// The k-th smallest (0-based) of `v`, reordering it.
float KthSmallest(std::vector<float>* v, size_t k) {
  std::nth_element(v->begin(), v->begin() + k, v->end());
  return (*v)[k];
}

// The limb lengths of group g: the group's length for every limb of it.
std::array<float, kNumLimbs> PerLimb(const torch::Tensor& group_lengths) {
  const auto g = Floats(group_lengths);
  const float* p = g.data_ptr<float>();
  std::array<float, kNumLimbs> out;
  for (int l = 0; l < kNumLimbs; ++l) out[l] = p[kLimbs[l].group];
  return out;
}

}  // namespace

GroupLengthEstimates EstimateGroupLengths(const torch::Tensor& joints2d,
                                          const torch::Tensor& recon3d) {
  const auto j2 = Floats(joints2d), r3 = Floats(recon3d);
  const int64_t t = std::min(j2.size(0), r3.size(0));
  const float* p2 = j2.data_ptr<float>();
  const float* p3 = r3.data_ptr<float>();
  // torch::median's lower median and kthvalue's 90th percentile, over frames.
  const size_t median = static_cast<size_t>((t - 1) / 2);
  const size_t p90 = static_cast<size_t>(std::clamp<int64_t>((9 * t + 9) / 10, 1, t) - 1);
  std::array<double, kNumLimbGroups> sum{}, sum3d{}, count{};
  std::array<float, kNumLimbGroups> floor{};
  std::vector<float> fused(t), flat(t), decoded(t);
  for (int l = 0; l < kNumLimbs; ++l) {
    const int a = kLimbs[l].parent, b = kLimbs[l].child, g = kLimbs[l].group;
    for (int64_t f = 0; f < t; ++f) {
      const float* q = p2 + f * kNumJoints * 2;
      const float* r = p3 + f * kNumJoints * 3;
      const float dx = q[2 * b] - q[2 * a], dy = q[2 * b + 1] - q[2 * a + 1];
      const float rx = r[3 * b] - r[3 * a], dz = r[3 * b + 1] - r[3 * a + 1];
      const float ry = r[3 * b + 2] - r[3 * a + 2];
      flat[f] = std::sqrt(dx * dx + dy * dy);
      fused[f] = std::sqrt(flat[f] * flat[f] + dz * dz);
      decoded[f] = std::sqrt(rx * rx + dz * dz + ry * ry);
    }
    sum[g] += KthSmallest(&fused, median);
    sum3d[g] += KthSmallest(&decoded, median);
    count[g] += 1;
    floor[g] = std::max(floor[g], KthSmallest(&flat, p90));
  }
  GroupLengthEstimates out{torch::empty({kNumLimbGroups}), torch::empty({kNumLimbGroups}),
                           torch::empty({kNumLimbGroups})};
  float* decoded_out = out.decoded.data_ptr<float>();
  float* fused_out = out.fused.data_ptr<float>();
  float* floored_out = out.floored.data_ptr<float>();
  for (int g = 0; g < kNumLimbGroups; ++g) {
    decoded_out[g] = static_cast<float>(sum3d[g] / count[g]);
    fused_out[g] = static_cast<float>(sum[g] / count[g]);
    floored_out[g] = std::max(fused_out[g], floor[g]);
  }
  return out;
}

torch::Tensor LiftRigid(const torch::Tensor& joints2d, const torch::Tensor& recon3d,
                        const torch::Tensor& group_lengths) {
  const auto j2 = Floats(joints2d), r3 = Floats(recon3d);
  const int64_t t = j2.size(0);
  const auto length = PerLimb(group_lengths);
  auto out = torch::empty({t, kNumJoints, 3});
  const float* p2 = j2.data_ptr<float>();
  const float* p3 = r3.data_ptr<float>();
  float* o = out.data_ptr<float>();
  for (int64_t f = 0; f < t; ++f) {
    const float* q = p2 + f * kNumJoints * 2;
    const float* r = p3 + f * kNumJoints * 3;
    float* w = o + f * kNumJoints * 3;
    for (int j : kTopologicalOrder) {
      w[3 * j] = q[2 * j];
      w[3 * j + 2] = q[2 * j + 1];
      if (j == kMidHip) {
        w[3 * j + 1] = 0;
        continue;
      }
      const int a = kParents[j], l = LimbEndingAt(j);
      const float dx = q[2 * j] - q[2 * a], dy = q[2 * j + 1] - q[2 * a + 1];
      const float dz = r[3 * j + 1] - r[3 * a + 1];
      const float depth = std::sqrt(std::max(0.f, length[l] * length[l] - (dx * dx + dy * dy)));
      w[3 * j + 1] = w[3 * a + 1] + (dz < 0 ? -depth : depth);
    }
  }
  return out;
}

torch::Tensor SmoothDepth(const torch::Tensor& joints3d, double lambda, int only_joint) {
  auto out = Floats(joints3d).clone();
  const int64_t t = out.size(0);
  if (t < 3 || lambda <= 0) return out;
  float* p = out.data_ptr<float>();
  std::vector<double> depth(t), smooth(t), weight(t, 1.0);
  const WhittakerSmoother smoother(weight.data(), t, nullptr, lambda);  // one for every joint
  for (int j = 0; j < kNumJoints; ++j) {
    if (only_joint >= 0 && j != only_joint) continue;
    for (int64_t f = 0; f < t; ++f) depth[f] = p[(f * kNumJoints + j) * 3 + 1];
    smoother.Smooth(depth.data(), smooth.data());
    for (int64_t f = 0; f < t; ++f) p[(f * kNumJoints + j) * 3 + 1] = static_cast<float>(smooth[f]);
  }
  return out;
}

double MeanFacing(const torch::Tensor& joints3d) {
  const auto p = Floats(joints3d);
  const int64_t t = p.size(0);
  const float* x = p.data_ptr<float>();
  double h = 0, d = 0;
  for (int64_t f = 0; f < t; ++f) {
    const float* w = x + f * kNumJoints * 3;
    h += (w[3 * kRShoulder] - w[3 * kLShoulder]) + (w[3 * kRHip] - w[3 * kLHip]);
    d += (w[3 * kRShoulder + 1] - w[3 * kLShoulder + 1]) + (w[3 * kRHip + 1] - w[3 * kLHip + 1]);
  }
  return std::atan2(d, h);
}

double YawBetweenFacings(double from, double to) {
  double a = from - to;  // RotateYaw by a changes the facing by -a
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

torch::Tensor HipPath(const torch::Tensor& joints2d, const torch::Tensor& recon3d, float scale) {
  const auto j2 = Floats(joints2d), r3 = Floats(recon3d);
  const int64_t t = std::min(j2.size(0), r3.size(0));
  auto out = torch::empty({t, 3});
  const float* p2 = j2.data_ptr<float>() + 2 * kMidHip;
  const float* p3 = r3.data_ptr<float>() + 3 * kMidHip;
  float* o = out.data_ptr<float>();
  for (int64_t f = 0; f < t; ++f) {
    o[3 * f] = (p2[f * kNumJoints * 2] - p2[0]) * scale;
    o[3 * f + 1] = (p3[f * kNumJoints * 3 + 1] - p3[1]) * scale;
    o[3 * f + 2] = (p2[f * kNumJoints * 2 + 1] - p2[1]) * scale;
  }
  return out;
}

void RetargetLifted(const torch::Tensor& lifted3d, const torch::Tensor& lengths, LimbChange change,
                    const torch::Tensor& hip_path, double yaw, const float start[3],
                    torch::Tensor* joints3d, torch::Tensor* joints2d) {
  const auto in = Floats(lifted3d), path = Floats(hip_path);
  const int64_t t = in.size(0);
  const auto wanted = PerLimb(lengths);
  *joints3d = torch::empty({t, kNumJoints, 3});
  *joints2d = torch::empty({t, kNumJoints, 2});
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  const float* p = in.data_ptr<float>();
  const float* h = path.data_ptr<float>();
  float* o3 = joints3d->data_ptr<float>();
  float* o2 = joints2d->data_ptr<float>();
  for (int64_t f = 0; f < t; ++f) {
    const float* q = p + f * kNumJoints * 3;
    float local[kNumJoints][3];  // about this frame's mid-hip, limbs changed
    for (int j : kTopologicalOrder) {
      if (j == kMidHip) {
        local[j][0] = local[j][1] = local[j][2] = 0;
        continue;
      }
      const int a = kParents[j], l = LimbEndingAt(j);
      float v[3];
      for (int d = 0; d < 3; ++d) v[d] = q[3 * j + d] - q[3 * a + d];
      float factor = wanted[l];
      if (change == LimbChange::kSetLength) {
        // SetLimbLengths' factor: wanted / max(length, 1e-6).
        factor /= std::max(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), 1e-6f);
      }
      for (int d = 0; d < 3; ++d) local[j][d] = local[a][d] + factor * v[d];
    }
    for (int j = 0; j < kNumJoints; ++j) {
      const float x = local[j][0] + h[3 * f], z = local[j][1] + h[3 * f + 1];
      const float y = local[j][2] + h[3 * f + 2];
      float* w = o3 + (f * kNumJoints + j) * 3;
      w[0] = c * x + s * z + start[0];
      w[1] = -s * x + c * z + start[1];
      w[2] = y + start[2];
      o2[(f * kNumJoints + j) * 2] = w[0];
      o2[(f * kNumJoints + j) * 2 + 1] = w[2];
    }
  }
}

}  // namespace transmomo
