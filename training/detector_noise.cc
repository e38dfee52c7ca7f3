// The detector fault model; see detector_noise.h.
#include "training/detector_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

enum JointClass { kCore = 0, kMiddle = 1, kEnd = 2 };

constexpr JointClass kClassOf[kNumJoints] = {kCore,   kCore,   kCore, kMiddle, kEnd,
                                             kCore,   kMiddle, kEnd,  kCore,   kCore,
                                             kMiddle, kEnd,    kCore, kMiddle, kEnd};
// Per class: confidence level, jitter std (body heights), single-dropout rate, burst rate.
constexpr double kConfidenceLevel[] = {0.88, 0.78, 0.68};
constexpr double kJitter[] = {0.005, 0.0065, 0.009};
constexpr double kDropout[] = {0.02, 0.02, 0.04};
constexpr double kBurstRate[] = {0.003, 0.003, 0.006};  // per frame, at 30 fps
constexpr double kDriftStd = 0.003;                     // body heights, per joint and common
constexpr double kDriftSeconds = 1.0;
constexpr double kConfidenceSeconds = 0.5;
constexpr double kConfidenceStd = 0.07;
constexpr double kOutlierRate = 0.006;
constexpr double kSwapRate = 0.012;  // per frame at full side-on, at 30 fps

constexpr int kArmJoints[3][2] = {{kRShoulder, kLShoulder}, {kRElbow, kLElbow}, {kRWrist, kLWrist}};
constexpr int kLegJoints[3][2] = {{kRHip, kLHip}, {kRKnee, kLKnee}, {kRAnkle, kLAnkle}};

double Distance(const float* a, const float* b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

// Per frame in [0, 1]: 0 where the frame shows the body's full width (the clip's 90th
// percentile of (shoulder width + hip width) / 2 over the torso length), 1 where it shows none.
std::vector<double> SideOnness(const std::vector<float>& xy, int64_t frames) {
  std::vector<double> ratio(frames, 0.0);
  for (int64_t f = 0; f < frames; ++f) {
    const float* p = xy.data() + f * kNumJoints * 2;
    const float neck[2] = {0.5f * (p[kRShoulder * 2] + p[kLShoulder * 2]),
                           0.5f * (p[kRShoulder * 2 + 1] + p[kLShoulder * 2 + 1])};
    const float hip[2] = {0.5f * (p[kRHip * 2] + p[kLHip * 2]),
                          0.5f * (p[kRHip * 2 + 1] + p[kLHip * 2 + 1])};
    const double torso = std::max(Distance(neck, hip), 1e-9);
    ratio[f] = 0.5 *
               (Distance(p + kRShoulder * 2, p + kLShoulder * 2) +
                Distance(p + kRHip * 2, p + kLHip * 2)) /
               torso;
  }
  std::vector<double> sorted = ratio;
  std::sort(sorted.begin(), sorted.end());
  const double full = std::max(sorted[static_cast<size_t>(0.9 * (frames - 1))], 1e-9);
  for (auto& r : ratio) r = std::clamp(1.0 - r / full, 0.0, 1.0);
  return ratio;
}

}  // namespace

absl::StatusOr<NoisyKeypoints> AddDetectorNoise(const std::vector<float>& xy, int64_t frames,
                                                double height, uint64_t seed,
                                                const DetectorNoiseOptions& options) {
  if (frames <= 0 || xy.size() != static_cast<size_t>(frames * kNumJoints * 2)) {
    return absl::InvalidArgumentError(absl::StrCat("expected frames x 15 x 2 coordinates for ",
                                                   frames, " frames, got ", xy.size()));
  }
  if (!(height > 0) || !std::isfinite(height)) {
    return absl::InvalidArgumentError(absl::StrCat("the body height must be > 0, got ", height));
  }
  if (!(options.strength >= 0) || !(options.fps > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("strength must be >= 0 and fps > 0, got ",
                                                   options.strength, " and ", options.fps));
  }
  const double s = options.strength;
  const double frame_scale = options.fps / 30.0;  // rates per frame shrink at higher rates
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x5DEECE66Dull);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto chance = [&](double p) { return uniform(rng) < p; };
  auto length_of = [&](int lo, int hi) {
    const int n = lo + static_cast<int>(uniform(rng) * (hi - lo + 1));
    return std::max<int64_t>(1, std::lround(std::min(n, hi) * frame_scale));
  };

  NoisyKeypoints out;
  out.frames = frames;
  out.xy = xy;
  out.confidence.assign(frames * kNumJoints, 1.0f);
  auto at = [&](int64_t f, int j) { return out.xy.data() + (f * kNumJoints + j) * 2; };
  auto conf = [&](int64_t f, int j) -> float& { return out.confidence[f * kNumJoints + j]; };

  // Confidence, drift and jitter.
  const double conf_a = std::exp(-1.0 / (options.fps * kConfidenceSeconds));
  const double drift_a = std::exp(-1.0 / (options.fps * kDriftSeconds));
  double conf_state[kNumJoints] = {};
  double drift[kNumJoints][2] = {};
  double common[2] = {};
  for (int j = 0; j < kNumJoints; ++j) conf_state[j] = normal(rng);
  for (int j = 0; j < kNumJoints; ++j)
    for (int d = 0; d < 2; ++d) drift[j][d] = normal(rng);
  for (int d = 0; d < 2; ++d) common[d] = normal(rng);
  const double conf_b = std::sqrt(1 - conf_a * conf_a), drift_b = std::sqrt(1 - drift_a * drift_a);
  for (int64_t f = 0; f < frames; ++f) {
    for (int d = 0; d < 2; ++d) common[d] = drift_a * common[d] + drift_b * normal(rng);
    for (int j = 0; j < kNumJoints; ++j) {
      const JointClass k = kClassOf[j];
      conf_state[j] = conf_a * conf_state[j] + conf_b * normal(rng);
      const double c = std::clamp(kConfidenceLevel[k] + kConfidenceStd * conf_state[j], 0.2, 0.99);
      conf(f, j) = static_cast<float>(c);
      const double jitter =
          s * kJitter[k] * (0.4 + 0.6 * (1 - c) / (1 - kConfidenceLevel[k])) * height;
      float* p = at(f, j);
      for (int d = 0; d < 2; ++d) {
        drift[j][d] = drift_a * drift[j][d] + drift_b * normal(rng);
        p[d] += static_cast<float>(jitter * normal(rng) +
                                   s * kDriftStd * height * (drift[j][d] + common[d]));
      }
    }
  }

  // Left/right swaps, more often side-on.
  const auto side = SideOnness(xy, frames);
  std::vector<char> swapped(frames, 0);
  for (int64_t f = 0; f < frames; ++f) {
    if (!chance(s * kSwapRate / frame_scale * (0.25 + side[f]))) continue;
    const double kind = uniform(rng);
    const bool arms = kind < 0.65, legs = kind >= 0.35;
    const int64_t end = std::min(frames, f + length_of(1, 6));
    for (int64_t g = f; g < end; ++g) {
      for (int part = 0; part < 2; ++part) {
        if (part == 0 ? !arms : !legs) continue;
        for (const auto& pair : part == 0 ? kArmJoints : kLegJoints) {
          std::swap_ranges(at(g, pair[0]), at(g, pair[0]) + 2, at(g, pair[1]));
          std::swap(conf(g, pair[0]), conf(g, pair[1]));
          conf(g, pair[0]) *= 0.85f;
          conf(g, pair[1]) *= 0.85f;
        }
      }
      swapped[g] = 1;
    }
    f = end - 1;
  }
  for (char w : swapped) out.report.swapped_frames += w;

  // Outliers: thrown away for a frame or two, with a low confidence.
  for (int j = 0; j < kNumJoints; ++j) {
    for (int64_t f = 0; f < frames; ++f) {
      if (!chance(s * kOutlierRate)) continue;
      const double angle = 2 * 3.14159265358979323846 * uniform(rng);
      const double r = (0.08 + 0.27 * uniform(rng)) * height;
      const int64_t end = std::min(frames, f + (chance(0.5) ? 1 : 2));
      for (int64_t g = f; g < end; ++g) {
        float* p = at(g, j);
        p[0] += static_cast<float>(r * std::cos(angle));
        p[1] += static_cast<float>(r * std::sin(angle));
        conf(g, j) = static_cast<float>(0.05 + 0.4 * uniform(rng));
        ++out.report.outlier_points;
      }
      f = end - 1;
    }
  }

  // Dropouts, single and in bursts: (0, 0) with confidence 0.
  std::vector<char> missing(frames * kNumJoints, 0);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointClass k = kClassOf[j];
    for (int64_t f = 0; f < frames; ++f) {
      if (chance(s * kDropout[k])) missing[f * kNumJoints + j] = 1;
      if (chance(s * kBurstRate[k] / frame_scale)) {
        const int64_t end = std::min(frames, f + length_of(3, 12));
        for (int64_t g = f; g < end; ++g) missing[g * kNumJoints + j] = 1;
      }
    }
  }
  for (int64_t i = 0; i < frames * kNumJoints; ++i) {
    if (!missing[i]) continue;
    out.xy[i * 2] = out.xy[i * 2 + 1] = 0.0f;
    out.confidence[i] = 0.0f;
    ++out.report.missing_points;
  }
  return out;
}

}  // namespace transmomo
