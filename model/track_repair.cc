// The robust front end; see track_repair.h.
#include "model/track_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "model/skeleton.h"

namespace transmomo {
namespace {

// The robust fit that finds outliers: a light smoother, refitted without what it rejects.
constexpr double kOutlierLambda = 2.0;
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
// The window of the per-frame lambda's local motion estimate, frames (Gaussian sigma).
constexpr double kLocalSpan = 3.0;
constexpr double kMaxLambda = 1e4;
// Median of chi-squared with one degree of freedom; 4th differences of white noise of variance
// s^2 have variance 70 s^2, 2nd differences 6 s^2.
constexpr double kChi2Median = 0.4549364;

// The 13 joints a detector gives and PrepareKeypoints keeps (neck and mid-hip are midpoints).
bool IsRepaired(int j) { return j != kNeck && j != kMidHip; }

constexpr std::array<std::array<std::array<int, 2>, 3>, 2> kSidePairs = {{
    {{{kRShoulder, kLShoulder}, {kRElbow, kLElbow}, {kRWrist, kLWrist}}},
    {{{kRHip, kLHip}, {kRKnee, kLKnee}, {kRAnkle, kLAnkle}}},
}};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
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
  return std::max(Median(lengths), 1e-6);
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
    for (int st = 0; st < 4; ++st) {
      if (!std::isfinite(best[f][st])) continue;
      const int a = st >> 1, b = st & 1;
      for (int c = 0; c < 2; ++c) {
        const int next = b * 2 + c;
        const double total = best[f][st] + cost(f, a, b, c) + c * per_frame + (b != c) * change;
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

// The differences of `order` (<= 4) of y over points start .. start + order, or NaN where one
// of them has weight 0.
double Difference(const std::vector<double>& y, const std::vector<double>& w, int64_t start,
                  int order) {
  static constexpr double kCoefficients[5][5] = {
      {1}, {-1, 1}, {1, -2, 1}, {-1, 3, -3, 1}, {1, -4, 6, -4, 1}};
  double sum = 0;
  for (int k = 0; k <= order; ++k) {
    if (!(w[start + k] > 0)) return std::numeric_limits<double>::quiet_NaN();
    sum += kCoefficients[order][k] * y[start + k];
  }
  return sum;
}

// A track's noise variance: robust, from the fourth differences over runs of kept points (of
// white noise of variance s^2 they have variance 70 s^2; a smooth motion's are near 0). Both
// coordinates pooled; 0 where there are fewer than 8 such runs.
double NoiseVariance(const std::vector<double> (&y)[2], const std::vector<double>& w) {
  const int64_t n = static_cast<int64_t>(w.size());
  std::vector<double> fourth;
  for (int d = 0; d < 2; ++d) {
    for (int64_t t = 0; t + 4 < n; ++t) {
      const double v = Difference(y[d], w, t, 4);
      if (!std::isnan(v)) fourth.push_back(v * v);
    }
  }
  if (fourth.size() < 8) return 0;
  return Median(std::move(fourth)) / (70 * kChi2Median);
}

// The Wiener lambda of a whole track: its noise variance over the variance of its motion's
// second differences (their mean square over runs of kept points, less the noise's share).
double TrackLambda(const std::vector<double> (&y)[2], const std::vector<double>& w, double noise,
                   double gain) {
  const int64_t n = static_cast<int64_t>(w.size());
  double sum = 0;
  int64_t count = 0;
  for (int d = 0; d < 2; ++d) {
    for (int64_t t = 0; t + 2 < n; ++t) {
      const double v = Difference(y[d], w, t, 2);
      if (std::isnan(v)) continue;
      sum += v * v;
      ++count;
    }
  }
  if (count == 0) return kMinLambda;
  const double mean_square = sum / static_cast<double>(count);
  const double motion = std::max(mean_square - 6 * noise, 0.05 * mean_square);
  if (!(motion > 0)) return kMinLambda;
  return std::clamp(gain * noise / motion, kMinLambda, kMaxLambda);
}

// Drops (weight 0) the kept points of a track far from a light robust fit of it; returns how
// many. A pass whose verdict would leave fewer than three points is undone.
int64_t DropOutliers(const std::vector<double> (&y)[2], double floor, std::vector<double>* w) {
  const int64_t n = static_cast<int64_t>(w->size());
  int64_t total = 0;
  std::vector<double> z[2];
  for (int pass = 0; pass < kOutlierPasses; ++pass) {
    for (int d = 0; d < 2; ++d) z[d] = WhittakerSmooth(y[d], *w, kOutlierLambda);
    std::vector<double> distance(n, 0.0), residual;
    for (int64_t f = 0; f < n; ++f) {
      if ((*w)[f] <= 0) continue;
      distance[f] = std::hypot(y[0][f] - z[0][f], y[1][f] - z[1][f]);
      residual.push_back(distance[f]);
    }
    // The median of a 2D Gaussian residual's length is 1.1774 standard deviations.
    const double limit = std::max(kOutlierDeviations * Median(residual) / 1.1774, floor);
    int64_t dropped = 0;
    for (int64_t f = 0; f < n; ++f) dropped += (*w)[f] > 0 && distance[f] > limit;
    if (dropped == 0 || static_cast<int64_t>(residual.size()) - dropped < 3) break;
    for (int64_t f = 0; f < n; ++f) {
      if ((*w)[f] > 0 && distance[f] > limit) (*w)[f] = 0;
    }
    total += dropped;
  }
  return total;
}

// The adaptive smoothing of a track: the Whittaker smoother with the track's Wiener lambda,
// then again with a lambda per frame, the noise variance over the local mean square of that
// first fit's second differences (Gaussian window of kLocalSpan frames): calm where the joint
// is still, open where it moves fast.
void SmoothAdaptively(const std::vector<double> (&y)[2], const std::vector<double>& w, double gain,
                      std::vector<double> (&z)[2]) {
  const int64_t n = static_cast<int64_t>(w.size());
  const double noise = NoiseVariance(y, w);
  const double lambda = TrackLambda(y, w, noise, gain);
  for (int d = 0; d < 2; ++d) z[d] = WhittakerSmooth(y[d], w, lambda);
  if (lambda <= kMinLambda || n < 3) return;
  std::vector<double> motion(n, 0.0);
  for (int64_t t = 1; t + 1 < n; ++t) {
    for (int d = 0; d < 2; ++d) {
      const double a = z[d][t - 1] - 2 * z[d][t] + z[d][t + 1];
      motion[t] += 0.5 * a * a;
    }
  }
  motion[0] = motion[1];
  motion[n - 1] = motion[n - 2];
  const int64_t radius = static_cast<int64_t>(std::ceil(2 * kLocalSpan));
  std::vector<double> kernel(2 * radius + 1);
  for (int64_t k = -radius; k <= radius; ++k) {
    kernel[k + radius] = std::exp(-0.5 * static_cast<double>(k * k) / (kLocalSpan * kLocalSpan));
  }
  std::vector<double> local(n);
  for (int64_t t = 0; t < n; ++t) {
    double sum = 0, weight = 0;
    for (int64_t k = -radius; k <= radius; ++k) {
      sum += kernel[k + radius] * motion[std::clamp<int64_t>(t + k, 0, n - 1)];
      weight += kernel[k + radius];
    }
    local[t] = std::clamp(gain * noise / std::max(sum / weight, 1e-300), kMinLambda, kMaxLambda);
  }
  for (int d = 0; d < 2; ++d) z[d] = WhittakerSmooth(y[d], w, local);
}

}  // namespace

std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    double lambda, int order) {
  return WhittakerSmooth(y, w, std::vector<double>(y.size(), lambda), order);
}

std::vector<double> WhittakerSmooth(const std::vector<double>& y, const std::vector<double>& w,
                                    const std::vector<double>& lambda, int order) {
  const int64_t n = static_cast<int64_t>(y.size());
  const int p = order;
  if (n <= p) return y;
  // The difference operator's coefficients: binomial with alternating signs.
  std::vector<double> c(p + 1);
  for (int k = 0; k <= p; ++k) {
    double binomial = 1;
    for (int i = 0; i < k; ++i) binomial = binomial * (p - i) / (i + 1);
    c[k] = ((p - k) % 2 ? -1.0 : 1.0) * binomial;
  }
  // A = W + D' diag(lambda) D, symmetric with p bands: band[k][i] = A(i, i + k).
  std::vector<std::vector<double>> band(p + 1, std::vector<double>(n, 0.0));
  std::vector<double> b(n);
  for (int64_t i = 0; i < n; ++i) {
    band[0][i] = w[i] + 1e-12;
    b[i] = w[i] * y[i];
  }
  for (int64_t r = 0; r + p < n; ++r) {
    // Row r of D covers points r .. r + p; its weight is lambda at its centre.
    const double l = lambda[r + p / 2];
    for (int a = 0; a <= p; ++a)
      for (int k = 0; a + k <= p; ++k) band[k][r + a] += l * c[a] * c[a + k];
  }
  // Banded Cholesky A = L L': low[k][i] = L(i, i - k).
  std::vector<std::vector<double>> low(p + 1, std::vector<double>(n, 0.0));
  for (int64_t i = 0; i < n; ++i) {
    for (int k = std::min<int64_t>(p, i); k >= 1; --k) {
      const int64_t j = i - k;  // L(i, j) = (A(j, i) - sum_m L(i, m) L(j, m)) / L(j, j)
      double sum = band[k][j];
      for (int m = k + 1; m <= p && i - m >= 0; ++m) sum -= low[m][i] * low[m - k][j];
      low[k][i] = sum / low[0][j];
    }
    double d = band[0][i];
    for (int k = 1; k <= p && k <= i; ++k) d -= low[k][i] * low[k][i];
    low[0][i] = std::sqrt(std::max(d, 1e-12));
  }
  std::vector<double> z(n);
  for (int64_t i = 0; i < n; ++i) {  // L u = b
    double sum = b[i];
    for (int k = 1; k <= p && k <= i; ++k) sum -= low[k][i] * z[i - k];
    z[i] = sum / low[0][i];
  }
  for (int64_t i = n - 1; i >= 0; --i) {  // L' z = u
    double sum = z[i];
    for (int k = 1; k <= p && i + k < n; ++k) sum -= low[k][i + k] * z[i + k];
    z[i] = sum / low[0][i];
  }
  return z;
}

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
  for (int j = 0; j < kNumJoints; ++j) {
    if (!IsRepaired(j)) continue;
    std::vector<double> y[2] = {std::vector<double>(frames), std::vector<double>(frames)};
    std::vector<double> w(frames, 0.0);
    int64_t kept = 0;
    for (int64_t f = 0; f < frames; ++f) {
      const int64_t i = f * kNumJoints + j;
      for (int d = 0; d < 2; ++d) y[d][f] = (*xy)[i * 2 + d];
      if (!valid[i]) continue;
      const double c = weight.empty() ? 1.0 : std::clamp<double>(weight[i], 0.05, 1.0);
      w[f] = c * c;
      ++kept;
    }
    report.filled_points += frames - kept;
    if (kept == 0) continue;  // the caller refuses such a clip
    const bool fits = kept >= 3 && frames >= 5;
    if (fits && options.drop_outliers) {
      report.outliers_dropped += DropOutliers(y, kOutlierFloor * torso, &w);
    }
    std::vector<double> z[2];
    if (fits && options.lambda < 0) {
      SmoothAdaptively(y, w, options.adaptive_gain, z);
    } else {
      // A fixed lambda; too little to fit: the points kept, the gaps interpolated.
      const double lambda = fits ? std::max(options.lambda, kMinLambda) : kMinLambda;
      for (int d = 0; d < 2; ++d) z[d] = WhittakerSmooth(y[d], w, lambda);
    }
    // Before a joint's first and after its last kept point: held.
    int64_t first = 0, last = frames - 1;
    while (w[first] <= 0) ++first;
    while (w[last] <= 0) --last;
    for (int64_t f = 0; f < frames; ++f) {
      const int64_t held = std::clamp(f, first, last);
      for (int d = 0; d < 2; ++d) {
        (*xy)[(f * kNumJoints + j) * 2 + d] = static_cast<float>(z[d][held]);
      }
    }
  }
  return report;
}

}  // namespace transmomo
