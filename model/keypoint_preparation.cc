// Missing-joint filling and smoothing; see keypoint_preparation.h.
#include "model/keypoint_preparation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "model/learning_space_buffers.h"
#include "model/seen_joint_fill.h"
#include "model/skeleton.h"

namespace transmomo {

void GaussianSmoothRows(std::vector<float>* rows, int64_t frames, int64_t width, double sigma) {
  if (sigma <= 0 || frames < 2) return;
  const int64_t radius = static_cast<int64_t>(std::ceil(4.0 * sigma));
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0;
  for (int64_t i = -radius; i <= radius; ++i) {
    kernel[i + radius] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
    sum += kernel[i + radius];
  }
  for (auto& k : kernel) k = static_cast<float>(k / sum);
  // scipy 'reflect' (half-sample symmetric): ... x1 x0 | x0 x1 ... ; repeated for short inputs.
  auto reflect = [frames](int64_t n) {
    const int64_t period = 2 * frames;
    n = ((n % period) + period) % period;
    return n < frames ? n : period - 1 - n;
  };
  const std::vector<float>& in = *rows;
  std::vector<float> out(in.size(), 0.0f);
  for (int64_t i = -radius; i <= radius; ++i) {  // tap by tap, as the tensor version summed
    const float k = kernel[i + radius];
    for (int64_t f = 0; f < frames; ++f) {
      const float* src = in.data() + reflect(f + i) * width;
      float* dst = out.data() + f * width;
      for (int64_t c = 0; c < width; ++c) dst[c] += k * src[c];
    }
  }
  *rows = std::move(out);
}

torch::Tensor GaussianSmoothTime(const torch::Tensor& x, double sigma) {
  if (sigma <= 0 || x.size(0) < 2) return x;
  const int64_t t = x.size(0);
  auto flat = x.reshape({t, -1}).to(torch::kFloat32).contiguous();
  std::vector<float> rows(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
  GaussianSmoothRows(&rows, t, flat.size(1), sigma);
  return torch::from_blob(rows.data(), flat.sizes(), torch::kFloat32).clone().view(x.sizes());
}

namespace {

// InvalidArgument when fewer than `fraction` of the 13 detected joints' points are seen,
// naming the joints missed most.
absl::Status CheckDetectedFraction(const std::vector<char>& valid, int64_t frames,
                                   double fraction) {
  int64_t seen = 0;
  std::vector<std::pair<int64_t, int>> missed;  // (frames missed, joint)
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kNeck || j == kMidHip) continue;
    int64_t n = 0;
    for (int64_t f = 0; f < frames; ++f) n += valid[f * kNumJoints + j] != 0;
    seen += n;
    if (n < frames) missed.emplace_back(frames - n, j);
  }
  const double got = static_cast<double>(seen) / static_cast<double>(frames * (kNumJoints - 2));
  if (got >= fraction) return absl::OkStatus();
  std::sort(missed.rbegin(), missed.rend());
  std::string worst;
  for (size_t i = 0; i < missed.size() && i < 4; ++i) {
    absl::StrAppend(&worst, i ? ", " : "", std::string(kJointNames[missed[i].second]), " in ",
                    missed[i].first);
  }
  return absl::InvalidArgumentError(absl::StrFormat(
      "only %.0f %% of the keypoints were detected (missing most: %s of %d frames); at least "
      "%.0f %% are needed, the rest would be invented motion",
      100 * got, worst, frames, 100 * fraction));
}

}  // namespace

PrepareOptions ServingPrepareOptions() {
  PrepareOptions options;
  options.cleanup = PrepareOptions::Cleanup::kRobust;
  options.min_detected_fraction = 0.5;
  options.fill_from_seen_joints = true;
  return options;
}

absl::StatusOr<PreparedKeypoints> PrepareKeypoints(const Keypoints2d& input,
                                                   const PrepareOptions& options) {
  auto rows = PrepareKeypointRows(input, options);
  if (!rows.ok()) return rows.status();
  PreparedKeypoints out;
  out.joints =
      torch::from_blob(rows->xy.data(), {input.frames, kNumJoints, 2}, torch::kFloat32).clone();
  out.filled_points = rows->filled_points;
  out.outliers_dropped = rows->outliers_dropped;
  out.swaps_undone = rows->swaps_undone;
  return out;
}

absl::StatusOr<PreparedKeypointRows> PrepareKeypointRows(Keypoints2d input,
                                                         const PrepareOptions& options) {
  const int64_t t = input.frames;
  if (t <= 0) return absl::InvalidArgumentError("the sequence has no frames");
  if (input.xy.size() != static_cast<size_t>(t * kNumJoints * 2)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "expected ", t * kNumJoints * 2, " coordinates (frames x 15 x 2), got ", input.xy.size()));
  }
  if (!input.confidence.empty() && input.confidence.size() != static_cast<size_t>(t * kNumJoints)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "expected ", t * kNumJoints, " confidences (frames x 15), got ", input.confidence.size()));
  }
  std::vector<float> xy = std::move(input.xy);
  std::vector<char> valid(t * kNumJoints);
  for (int64_t f = 0; f < t; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      const float x = xy[(f * kNumJoints + j) * 2], y = xy[(f * kNumJoints + j) * 2 + 1];
      if (!std::isfinite(x) || !std::isfinite(y)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "frame ", f, " joint ", std::string(kJointNames[j]), ": coordinates are not finite"));
      }
      const float c = input.confidence.empty() ? 1.0f : input.confidence[f * kNumJoints + j];
      valid[f * kNumJoints + j] = c >= options.min_confidence && !(x == 0 && y == 0);
    }
  }
  // Neck and mid-hip are recomputed, so only the other 13 joints need observations; a
  // midpoint is missing where one of its two ends is.
  int64_t torso_frames = 0;
  for (int64_t f = 0; f < t; ++f) {
    const char* v = &valid[f * kNumJoints];
    torso_frames += v[kRShoulder] && v[kLShoulder] && v[kRHip] && v[kLHip];
  }
  if (torso_frames == 0 || torso_frames < options.min_valid_fraction * t) {
    return absl::InvalidArgumentError(
        absl::StrCat("only ", torso_frames, " of ", t,
                     " frames show both shoulders and both hips; the body cannot be placed"));
  }
  PreparedKeypointRows out;
  if (options.min_detected_fraction > 0) {
    if (auto s = CheckDetectedFraction(valid, t, options.min_detected_fraction); !s.ok()) return s;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kNeck || j == kMidHip) continue;
    bool any = false;
    for (int64_t f = 0; f < t && !any; ++f) any = valid[f * kNumJoints + j];
    if (!any) {
      return absl::InvalidArgumentError(
          absl::StrCat("joint ", std::string(kJointNames[j]), " is missing in every frame"));
    }
  }
  if (options.cleanup == PrepareOptions::Cleanup::kRobust) {
    TrackRepairReport report = RepairTracks(&xy, valid, input.confidence, t, options.repair);
    out.filled_points = report.filled_points;
    out.outliers_dropped = report.outliers_dropped;
    out.swaps_undone = report.swaps_undone;
    out.exchanged = report.exchanged;
    valid = std::move(report.kept);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (j == kNeck || j == kMidHip || options.cleanup == PrepareOptions::Cleanup::kRobust) continue;
    std::vector<int64_t> seen;
    for (int64_t f = 0; f < t; ++f)
      if (valid[f * kNumJoints + j]) seen.push_back(f);
    size_t k = 0;
    for (int64_t f = 0; f < t; ++f) {
      if (valid[f * kNumJoints + j]) continue;
      ++out.filled_points;
      while (k + 1 < seen.size() && seen[k + 1] < f) ++k;
      int64_t a = seen[k], b = seen[std::min(k + 1, seen.size() - 1)];
      if (a > f) b = a;  // before the first observation
      if (b < f) a = b;  // after the last
      const float w = (b == a) ? 0.0f : static_cast<float>(f - a) / static_cast<float>(b - a);
      for (int d = 0; d < 2; ++d) {
        xy[(f * kNumJoints + j) * 2 + d] =
            (1 - w) * xy[(a * kNumJoints + j) * 2 + d] + w * xy[(b * kNumJoints + j) * 2 + d];
      }
    }
  }
  if (options.fill_from_seen_joints) FillFromSeenJoints(&xy, valid, t);
  for (int64_t f = 0; f < t; ++f) {
    float* p = xy.data() + f * kNumJoints * 2;
    for (int d = 0; d < 2; ++d) {
      p[kNeck * 2 + d] = 0.5f * (p[kRShoulder * 2 + d] + p[kLShoulder * 2 + d]);
      p[kMidHip * 2 + d] = 0.5f * (p[kRHip * 2 + d] + p[kLHip * 2 + d]);
    }
  }
  GaussianSmoothRows(&xy, t, kNumJoints * 2, options.smoothing_sigma);
  // BodyHeight clamps at 1e-6: a body collapsed to one point reads 1e-6, reported as 0.
  if (const float height = BodyHeight(xy.data(), t); !(height >= options.min_body_height)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "the body is %.3g tall in the sequence's units (nose-neck + spine + thigh + shin, 90th "
        "percentile over the frames), under the minimum of %.3g: its keypoints (nearly) all lie "
        "at one point, as a failed detection gives",
        height <= 1e-6f ? 0.0f : height, options.min_body_height));
  }
  out.xy = std::move(xy);
  return out;
}

}  // namespace transmomo
