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

namespace {

// The seeded random draws of one clip's faults, taken in a fixed order by the stages below.
struct NoiseDraws {
  NoiseDraws(uint64_t seed, double frame_scale)
      : rng(seed * 0x9E3779B97F4A7C15ull + 0x5DEECE66Dull), frame_scale(frame_scale) {}
  double Normal() { return normal(rng); }
  double Uniform() { return uniform(rng); }
  bool Chance(double p) { return uniform(rng) < p; }
  // A length of lo..hi frames at 30 fps, in frames at the clip's rate (at least 1).
  int64_t LengthOf(int lo, int hi) {
    const int n = lo + static_cast<int>(uniform(rng) * (hi - lo + 1));
    return std::max<int64_t>(1, std::lround(std::min(n, hi) * frame_scale));
  }

  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  const double frame_scale;  // rates per frame shrink at higher frame rates
};

// The keypoints being damaged, [frames, 15, 2] and [frames, 15].
struct Damaged {
  float* At(int64_t f, int j) { return out->xy.data() + (f * kNumJoints + j) * 2; }
  float& Confidence(int64_t f, int j) { return out->confidence[f * kNumJoints + j]; }
  NoisyKeypoints* out;
  int64_t frames;
};

// Confidence (a slow random walk per joint), drift (slow, per joint and common to all) and
// jitter (larger where the confidence is low).
void AddJitterAndDrift(double s, double height, double fps, NoiseDraws* r, Damaged* d) {
  const double conf_a = std::exp(-1.0 / (fps * kConfidenceSeconds));
  const double drift_a = std::exp(-1.0 / (fps * kDriftSeconds));
  double conf_state[kNumJoints] = {};
  double drift[kNumJoints][2] = {};
  double common[2] = {};
  for (int j = 0; j < kNumJoints; ++j) conf_state[j] = r->Normal();
  for (int j = 0; j < kNumJoints; ++j)
    for (int k = 0; k < 2; ++k) drift[j][k] = r->Normal();
  for (int k = 0; k < 2; ++k) common[k] = r->Normal();
  const double conf_b = std::sqrt(1 - conf_a * conf_a), drift_b = std::sqrt(1 - drift_a * drift_a);
  for (int64_t f = 0; f < d->frames; ++f) {
    for (int k = 0; k < 2; ++k) common[k] = drift_a * common[k] + drift_b * r->Normal();
    for (int j = 0; j < kNumJoints; ++j) {
      const JointClass k = kClassOf[j];
      conf_state[j] = conf_a * conf_state[j] + conf_b * r->Normal();
      const double c = std::clamp(kConfidenceLevel[k] + kConfidenceStd * conf_state[j], 0.2, 0.99);
      d->Confidence(f, j) = static_cast<float>(c);
      const double jitter =
          s * kJitter[k] * (0.4 + 0.6 * (1 - c) / (1 - kConfidenceLevel[k])) * height;
      float* p = d->At(f, j);
      for (int a = 0; a < 2; ++a) {
        drift[j][a] = drift_a * drift[j][a] + drift_b * r->Normal();
        p[a] += static_cast<float>(jitter * r->Normal() +
                                   s * kDriftStd * height * (drift[j][a] + common[a]));
      }
    }
  }
}

// Left/right swaps of the arms, the legs or both for 1-6 frames, more often side-on.
void AddSwaps(double s, const std::vector<double>& side, NoiseDraws* r, Damaged* d) {
  std::vector<char> swapped(d->frames, 0);
  for (int64_t f = 0; f < d->frames; ++f) {
    if (!r->Chance(s * kSwapRate / r->frame_scale * (0.25 + side[f]))) continue;
    const double kind = r->Uniform();
    const bool arms = kind < 0.65, legs = kind >= 0.35;
    const int64_t end = std::min(d->frames, f + r->LengthOf(1, 6));
    for (int64_t g = f; g < end; ++g) {
      for (int part = 0; part < 2; ++part) {
        if (part == 0 ? !arms : !legs) continue;
        for (const auto& pair : part == 0 ? kArmJoints : kLegJoints) {
          std::swap_ranges(d->At(g, pair[0]), d->At(g, pair[0]) + 2, d->At(g, pair[1]));
          std::swap(d->Confidence(g, pair[0]), d->Confidence(g, pair[1]));
          d->Confidence(g, pair[0]) *= 0.85f;
          d->Confidence(g, pair[1]) *= 0.85f;
        }
      }
      swapped[g] = 1;
    }
    f = end - 1;
  }
  for (char w : swapped) d->out->report.swapped_frames += w;
}

// Outliers: a point thrown away for a frame or two, with a low confidence.
void AddOutliers(double s, double height, NoiseDraws* r, Damaged* d) {
  for (int j = 0; j < kNumJoints; ++j) {
    for (int64_t f = 0; f < d->frames; ++f) {
      if (!r->Chance(s * kOutlierRate)) continue;
      const double angle = 2 * 3.14159265358979323846 * r->Uniform();
      const double radius = (0.08 + 0.27 * r->Uniform()) * height;
      const int64_t end = std::min(d->frames, f + (r->Chance(0.5) ? 1 : 2));
      for (int64_t g = f; g < end; ++g) {
        float* p = d->At(g, j);
        p[0] += static_cast<float>(radius * std::cos(angle));
        p[1] += static_cast<float>(radius * std::sin(angle));
        d->Confidence(g, j) = static_cast<float>(0.05 + 0.4 * r->Uniform());
        ++d->out->report.outlier_points;
      }
      f = end - 1;
    }
  }
}

// Dropouts, single and in bursts: (0, 0) with confidence 0.
void AddDropouts(double s, NoiseDraws* r, Damaged* d) {
  const int64_t frames = d->frames;
  std::vector<char> missing(frames * kNumJoints, 0);
  for (int j = 0; j < kNumJoints; ++j) {
    const JointClass k = kClassOf[j];
    for (int64_t f = 0; f < frames; ++f) {
      if (r->Chance(s * kDropout[k])) missing[f * kNumJoints + j] = 1;
      if (r->Chance(s * kBurstRate[k] / r->frame_scale)) {
        const int64_t end = std::min(frames, f + r->LengthOf(3, 12));
        for (int64_t g = f; g < end; ++g) missing[g * kNumJoints + j] = 1;
      }
    }
  }
  NoisyKeypoints& out = *d->out;
  for (int64_t i = 0; i < frames * kNumJoints; ++i) {
    if (!missing[i]) continue;
    out.xy[i * 2] = out.xy[i * 2 + 1] = 0.0f;
    out.confidence[i] = 0.0f;
    ++out.report.missing_points;
  }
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
  NoiseDraws draws(seed, options.fps / 30.0);
  NoisyKeypoints out;
  out.frames = frames;
  out.xy = xy;
  out.confidence.assign(frames * kNumJoints, 1.0f);
  Damaged d{&out, frames};
  AddJitterAndDrift(s, height, options.fps, &draws, &d);
  AddSwaps(s, SideOnness(xy, frames), &draws, &d);
  AddOutliers(s, height, &draws, &d);
  AddDropouts(s, &draws, &d);
  return out;
}

}  // namespace transmomo
