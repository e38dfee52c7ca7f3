// The robust front end; see track_repair.h.
#include "model/track_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "model/skeleton.h"

namespace transmomo {
namespace {

// The light fit of a track: the smoother that finds outliers (refitted without what it
// rejects) and whose second differences measure the motion; of white noise of variance s^2,
// kLightNoiseShare s^2 of its second differences' variance passes it (the integral over
// frequency of ((2 - 2 cos w) / (1 + lambda (2 - 2 cos w)^2))^2 / pi).
constexpr double kLightLambda = 2.0;
constexpr double kLightNoiseShare = 0.0445;
constexpr int kOutlierPasses = 3;
constexpr double kOutlierDeviations = 4.5;
constexpr double kOutlierFloor = 0.3;  // torso lengths
// Swap search costs, in squared torso lengths: per change of assignment and per exchanged
// frame; accelerations are capped at kSwapAccelerationCap torso lengths.
constexpr double kSwapChangeCost = 0.1;
constexpr double kSwapFrameCost = 0.02;
constexpr double kSwapAccelerationCap = 1.0;
// Adaptive lambda bounds.
constexpr double kMinLambda = 1e-3;
constexpr double kMaxLambda = 1e4;
// The window of the per-frame lambda's local motion estimate, frames (Gaussian sigma).
constexpr double kLocalSpan = 3.0;
// Median of chi-squared with one degree of freedom; 4th differences of white noise of variance
// s^2 have variance 70 s^2, 2nd differences 6 s^2.
constexpr double kChi2Median = 0.4549364;

// The 13 joints a detector gives and PrepareKeypoints keeps (neck and mid-hip are midpoints).
bool IsRepaired(int j) { return j != kNeck && j != kMidHip; }

constexpr std::array<std::array<std::array<int, 2>, 3>, 2> kSidePairs = {{
    {{{kRShoulder, kLShoulder}, {kRElbow, kLElbow}, {kRWrist, kLWrist}}},
    {{{kRHip, kLHip}, {kRKnee, kLKnee}, {kRAnkle, kLAnkle}}},
}};

// The median of `v` (reordered); 0 for none.
double MedianInPlace(std::vector<double>* v) {
  if (v->empty()) return 0;
  auto mid = v->begin() + v->size() / 2;
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

// Median over frames with both shoulders and both hips of |mid-shoulder - mid-hip|.
double TorsoLength(const std::vector<float>& xy, const std::vector<char>& valid, int64_t frames) {
  std::vector<double> lengths;
  for (int64_t f = 0; f < frames; ++f) {
    const char* v = &valid[f * kNumJoints];
    if (!(v[kRShoulder] && v[kLShoulder] && v[kRHip] && v[kLHip])) continue;
    const float* p = &xy[f * kNumJoints * 2];
    const double dx = 0.5 * (p[kRShoulder * 2] + p[kLShoulder * 2] - p[kRHip * 2] - p[kLHip * 2]);
    const double dy =
        0.5 * (p[kRShoulder * 2 + 1] + p[kLShoulder * 2 + 1] - p[kRHip * 2 + 1] - p[kLHip * 2 + 1]);
    lengths.push_back(std::hypot(dx, dy));
  }
  return std::max(MedianInPlace(&lengths), 1e-6);
}

// Chooses, for one side pair group (arms or legs), which frames have left and right exchanged,
// exchanges them back and returns how many.
int64_t UndoSwaps(const std::array<std::array<int, 2>, 3>& pairs, double torso, uint8_t bit,
                  std::vector<float>* xy, std::vector<char>* valid, std::vector<float>* weight,
                  std::vector<uint8_t>* exchanged, int64_t frames) {
  if (frames < 3) return 0;
  const double cap = kSwapAccelerationCap * torso;
  const double change = kSwapChangeCost * torso * torso;
  const double per_frame = kSwapFrameCost * torso * torso;
  auto point = [&](int64_t f, int joint) { return &(*xy)[(f * kNumJoints + joint) * 2]; };
  auto seen = [&](int64_t f, int joint) { return (*valid)[f * kNumJoints + joint] != 0; };
  // Acceleration cost of frames f-1, f, f+1 with assignments a, b, c (1 = exchanged).
  auto cost = [&](int64_t f, int a, int b, int c) {
    double sum = 0;
    const int s[3] = {a, b, c};
    for (const auto& pair : pairs) {
      for (int side = 0; side < 2; ++side) {
        int joint[3];
        bool ok = true;
        for (int k = 0; k < 3; ++k) {
          joint[k] = pair[side ^ s[k]];
          ok = ok && seen(f - 1 + k, joint[k]);
        }
        if (!ok) continue;
        const float* p0 = point(f - 1, joint[0]);
        const float* p1 = point(f, joint[1]);
        const float* p2 = point(f + 1, joint[2]);
        const double ax = p2[0] - 2.0 * p1[0] + p0[0], ay = p2[1] - 2.0 * p1[1] + p0[1];
        sum += std::min(ax * ax + ay * ay, cap * cap);
      }
    }
    return sum;
  };
  // Viterbi over states (previous assignment, current assignment) = 2 * prev + cur.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 4>> best(frames);
  std::vector<std::array<int8_t, 4>> from(frames);
  for (int st = 0; st < 4; ++st) {
    const int a = st >> 1, b = st & 1;
    best[1][st] = (a + b) * per_frame + (a != b) * change;
    from[1][st] = -1;
  }
  for (int64_t f = 1; f + 1 < frames; ++f) {
    for (int next = 0; next < 4; ++next) best[f + 1][next] = kInf;
    // Exchanging all three frames only swaps which side is which: the same cost.
    double costs[8];
    for (int abc = 0; abc < 4; ++abc) {
      costs[abc] = costs[7 - abc] = cost(f, 0, abc >> 1, abc & 1);
    }
    for (int st = 0; st < 4; ++st) {
      if (!std::isfinite(best[f][st])) continue;
      const int a = st >> 1, b = st & 1;
      for (int c = 0; c < 2; ++c) {
        const int next = b * 2 + c;
        const double total =
            best[f][st] + costs[a * 4 + b * 2 + c] + c * per_frame + (b != c) * change;
        if (total < best[f + 1][next]) {
          best[f + 1][next] = total;
          from[f + 1][next] = static_cast<int8_t>(st);
        }
      }
    }
  }
  int st = 0;
  for (int k = 1; k < 4; ++k)
    if (best[frames - 1][k] < best[frames - 1][st]) st = k;
  std::vector<int> assignment(frames, 0);
  for (int64_t f = frames - 1; f >= 1; --f) {
    assignment[f] = st & 1;
    if (f == 1) {
      assignment[0] = st >> 1;
      break;
    }
    st = from[f][st];
  }
  int64_t undone = 0;
  for (int64_t f = 0; f < frames; ++f) {
    if (!assignment[f]) continue;
    ++undone;
    (*exchanged)[f] |= bit;
    for (const auto& pair : pairs) {
      const int64_t r = f * kNumJoints + pair[0], l = f * kNumJoints + pair[1];
      std::swap((*xy)[r * 2], (*xy)[l * 2]);
      std::swap((*xy)[r * 2 + 1], (*xy)[l * 2 + 1]);
      std::swap((*valid)[r], (*valid)[l]);
      if (!weight->empty()) std::swap((*weight)[r], (*weight)[l]);
    }
  }
  return undone;
}

// The buffers of one track's repair, reused from joint to joint: the track y (x and y), its
// weights w (0 = not kept), a fit z, scratch, and one factored smoother.
struct Workspace {
  explicit Workspace(int64_t n)
      : w(n),
        distance(n),
        motion(n),
        local(n),
        y{std::vector<double>(n), std::vector<double>(n)},
        z{std::vector<double>(n), std::vector<double>(n)} {
    const int64_t radius = static_cast<int64_t>(std::ceil(2 * kLocalSpan));
    double sum = 0;
    for (int64_t k = -radius; k <= radius; ++k) {
      kernel.push_back(std::exp(-0.5 * static_cast<double>(k * k) / (kLocalSpan * kLocalSpan)));
      sum += kernel.back();
    }
    for (double& g : kernel) g /= sum;
  }
  int64_t size() const { return static_cast<int64_t>(w.size()); }
  // z = the smoother of y for both coordinates, one factorization; lambda per frame
  // (`per_frame`) or one for all.
  void Smooth(const double* per_frame, double lambda) {
    smoother.Factor(w.data(), size(), per_frame, lambda);
    smoother.Smooth(y[0].data(), y[1].data(), z[0].data(), z[1].data());
  }

  std::vector<double> w, distance, motion, local, scratch, kernel;
  std::vector<double> y[2], z[2];
  WhittakerSmoother smoother;
};

// A track's noise variance: robust, from the fourth differences over runs of kept points (of
// white noise of variance s^2 they have variance 70 s^2; a smooth motion's are near 0). Both
// coordinates pooled; 0 where there are fewer than 8 such runs.
double NoiseVariance(Workspace* ws) {
  const int64_t n = ws->size();
  ws->scratch.clear();
  const std::vector<double>& w = ws->w;
  int64_t run = 0;  // kept points ending at t
  for (int64_t t = 0; t < n; ++t) {
    run = w[t] > 0 ? run + 1 : 0;
    if (run < 5) continue;
    for (int d = 0; d < 2; ++d) {
      const double* y = ws->y[d].data() + t - 4;
      const double v = y[0] - 4 * y[1] + 6 * y[2] - 4 * y[3] + y[4];
      ws->scratch.push_back(v * v);
    }
  }
  if (ws->scratch.size() < 8) return 0;
  return MedianInPlace(&ws->scratch) / (70 * kChi2Median);
}

// Drops (weight 0) the kept points of the track far from the light fit of it (ws->z, the
// smoother with kLightLambda, refitted without what it drops); returns how many. A pass whose
// verdict would leave fewer than three points is undone. Leaves ws->z the light fit of the
// kept points.
int64_t DropOutliers(double floor, Workspace* ws) {
  const int64_t n = ws->size();
  std::vector<double>& w = ws->w;
  int64_t total = 0;
  for (int pass = 0; pass < kOutlierPasses; ++pass) {
    ws->Smooth(nullptr, kLightLambda);
    ws->scratch.clear();
    for (int64_t f = 0; f < n; ++f) {
      ws->distance[f] = 0;
      if (w[f] <= 0) continue;
      const double dx = ws->y[0][f] - ws->z[0][f], dy = ws->y[1][f] - ws->z[1][f];
      ws->distance[f] = std::sqrt(dx * dx + dy * dy);
      ws->scratch.push_back(ws->distance[f]);
    }
    const int64_t kept = static_cast<int64_t>(ws->scratch.size());
    // The median of a 2D Gaussian residual's length is 1.1774 standard deviations.
    const double limit = std::max(kOutlierDeviations * MedianInPlace(&ws->scratch) / 1.1774, floor);
    int64_t dropped = 0;
    for (int64_t f = 0; f < n; ++f) dropped += w[f] > 0 && ws->distance[f] > limit;
    if (dropped == 0 || kept - dropped < 3) break;
    for (int64_t f = 0; f < n; ++f) {
      if (w[f] > 0 && ws->distance[f] > limit) w[f] = 0;
    }
    total += dropped;
    if (pass + 1 == kOutlierPasses) ws->Smooth(nullptr, kLightLambda);  // of what is kept
  }
  return total;
}

// The adaptive smoothing of the track into ws->z, from its light fit in ws->z: the smoother
// with a lambda per frame, the track's noise variance over the variance of its motion's second
// differences there (the light fit's, their local mean square over a Gaussian window of
// kLocalSpan frames, less the noise's share that passes the light fit): the Wiener ratio,
// calm where the joint is still, open where it moves fast.
void SmoothAdaptively(double gain, Workspace* ws) {
  const int64_t n = ws->size();
  const double noise = NoiseVariance(ws);
  if (!(noise > 0) || n < 3) {  // nothing measurable to remove: keep the points
    ws->Smooth(nullptr, kMinLambda);
    return;
  }
  std::vector<double>& motion = ws->motion;
  for (int64_t t = 1; t + 1 < n; ++t) {
    double m = 0;
    for (int d = 0; d < 2; ++d) {
      const double a = ws->z[d][t - 1] - 2 * ws->z[d][t] + ws->z[d][t + 1];
      m += 0.5 * a * a;
    }
    motion[t] = m;
  }
  motion[0] = motion[1];
  motion[n - 1] = motion[n - 2];
  const int64_t radius = static_cast<int64_t>(ws->kernel.size() / 2);
  const double* g = ws->kernel.data() + radius;  // normalized, g[-radius .. radius]
  for (int64_t t = 0; t < n; ++t) {
    double mean_square = 0;
    if (t >= radius && t + radius < n) {
      const double* m = motion.data() + t;
      for (int64_t k = -radius; k <= radius; ++k) mean_square += g[k] * m[k];
    } else {  // the window's end frames held at the track's ends
      for (int64_t k = -radius; k <= radius; ++k) {
        mean_square += g[k] * motion[std::clamp<int64_t>(t + k, 0, n - 1)];
      }
    }
    const double signal = std::max(mean_square - kLightNoiseShare * noise, 0.05 * mean_square);
    ws->local[t] = std::clamp(gain * noise / std::max(signal, 1e-300), kMinLambda, kMaxLambda);
  }
  ws->Smooth(ws->local.data(), 0);
}

}  // namespace

TrackRepairReport RepairTracks(std::vector<float>* xy, const std::vector<char>& valid_in,
                               const std::vector<float>& weight_in, int64_t frames,
                               const TrackRepairOptions& options) {
  TrackRepairReport report;
  std::vector<char> valid = valid_in;
  std::vector<float> weight = weight_in;
  const double torso = TorsoLength(*xy, valid, frames);
  report.exchanged.assign(frames, 0);
  if (options.undo_swaps) {
    report.swaps_undone += UndoSwaps(kSidePairs[0], torso, kArmsExchanged, xy, &valid, &weight,
                                     &report.exchanged, frames) +
                           UndoSwaps(kSidePairs[1], torso, kLegsExchanged, xy, &valid, &weight,
                                     &report.exchanged, frames);
  }
  Workspace ws(frames);
  report.kept = valid;
  for (int j = 0; j < kNumJoints; ++j) {
    if (!IsRepaired(j)) continue;
    int64_t kept = 0;
    for (int64_t f = 0; f < frames; ++f) {
      const int64_t i = f * kNumJoints + j;
      for (int d = 0; d < 2; ++d) ws.y[d][f] = (*xy)[i * 2 + d];
      ws.w[f] = 0;
      if (!valid[i]) continue;
      const double c = weight.empty() ? 1.0 : std::clamp<double>(weight[i], 0.05, 1.0);
      ws.w[f] = c * c;
      ++kept;
    }
    report.filled_points += frames - kept;
    if (kept == 0) continue;  // the caller refuses such a clip
    const bool fits = kept >= 3 && frames >= 5;
    if (fits && options.drop_outliers) {
      report.outliers_dropped += DropOutliers(kOutlierFloor * torso, &ws);
    }
    if (fits && options.lambda < 0) {
      if (!options.drop_outliers) ws.Smooth(nullptr, kLightLambda);
      SmoothAdaptively(options.adaptive_gain, &ws);
    } else {
      // A fixed lambda; too little to fit: the points kept, the gaps interpolated.
      ws.Smooth(nullptr, fits ? std::max(options.lambda, kMinLambda) : kMinLambda);
    }
    for (int64_t f = 0; f < frames; ++f) report.kept[f * kNumJoints + j] = ws.w[f] > 0;
    // Before a joint's first and after its last kept point: held.
    int64_t first = 0, last = frames - 1;
    while (ws.w[first] <= 0) ++first;
    while (ws.w[last] <= 0) --last;
    for (int64_t f = 0; f < frames; ++f) {
      const int64_t held = std::clamp(f, first, last);
      for (int d = 0; d < 2; ++d) {
        (*xy)[(f * kNumJoints + j) * 2 + d] = static_cast<float>(ws.z[d][held]);
      }
    }
  }
  return report;
}

}  // namespace transmomo
