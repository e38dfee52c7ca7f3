// Filling missing points from the joints seen in the same frame; see seen_joint_fill.h.
#include "model/seen_joint_fill.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "model/skeleton.h"

namespace transmomo {
namespace {

constexpr int kLags = 10;  // carry errors measured over 1, 2, 4, ..., 512 frames

bool IsDetected(int j) { return j != kNeck && j != kMidHip; }

// The clip as the fill reads it.
class Clip {
 public:
  Clip(const std::vector<float>& xy, const std::vector<char>& seen, int64_t frames)
      : xy_(xy), seen_(seen), frames_(frames) {}

  int64_t frames() const { return frames_; }
  bool Seen(int64_t f, int j) const { return seen_[f * kNumJoints + j] != 0; }
  float At(int64_t f, int j, int c) const { return xy_[(f * kNumJoints + j) * 2 + c]; }
  // Joint j's point relative to joint d's (d == j: j's point itself).
  double Offset(int64_t f, int j, int d, int c) const {
    return d == j ? At(f, j, c) : At(f, j, c) - At(f, d, c);
  }

 private:
  const std::vector<float>& xy_;
  const std::vector<char>& seen_;
  int64_t frames_;
};

// Offset(., j, d) over the clip, and where both joints were seen.
struct PairTrack {
  std::vector<char> both;      // [frames]
  std::vector<double> offset;  // [frames, 2]
};

void TrackPair(const Clip& clip, int j, int d, PairTrack* p) {
  const int64_t t = clip.frames();
  p->both.resize(t);
  p->offset.resize(2 * t);
  for (int64_t f = 0; f < t; ++f) {
    p->both[f] = clip.Seen(f, j) && clip.Seen(f, d);
    for (int c = 0; c < 2; ++c) p->offset[2 * f + c] = clip.Offset(f, j, d, c);
  }
}

// How well a pair's offset is carried across a gap, measured on the frames where both joints
// were seen: per lag 2^k (k < levels), `held` the mean squared change (both coordinates) over
// the lag (a value held from one end), and `bridged` the mean squared distance of the midpoint
// of a gap of 2^k frames from the straight line between its ends (a value interpolated across
// it; for a track's own fill, `own`, from the cubic through the ends and one lag beyond each,
// since its smoother bends with the motion); < 0 where no such frames exist or not measured.
struct CarryErrors {
  std::array<double, kLags> held, bridged;
};

CarryErrors MeasureCarry(const PairTrack& p, bool own, int levels) {
  CarryErrors out;
  out.held.fill(-1);
  out.bridged.fill(-1);
  const int64_t t = static_cast<int64_t>(p.both.size());
  const char* both = p.both.data();
  const double* o = p.offset.data();
  for (int k = 0; k < std::min(levels, kLags); ++k) {
    const int64_t lag = int64_t{1} << k;
    if (lag >= t) break;
    double held = 0, bridged = 0;
    int64_t held_n = 0, bridged_n = 0;
    for (int64_t f = 0; f + lag < t; ++f) {
      if (!both[f] || !both[f + lag]) continue;
      const double* a = o + 2 * f;
      const double* b = o + 2 * (f + lag);
      held += (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
      ++held_n;
      if (k == 0 || !both[f + lag / 2]) continue;
      const double* m = o + 2 * (f + lag / 2);
      if (own) {
        const int64_t before = f - lag, after = f + 2 * lag;
        if (before < 0 || after >= t || !both[before] || !both[after]) continue;
        const double* pa = o + 2 * before;
        const double* pb = o + 2 * after;
        for (int c = 0; c < 2; ++c) {
          const double e = m[c] - (9 * (a[c] + b[c]) - pa[c] - pb[c]) / 16;
          bridged += e * e;
        }
      } else {
        for (int c = 0; c < 2; ++c) {
          const double e = m[c] - 0.5 * (a[c] + b[c]);
          bridged += e * e;
        }
      }
      ++bridged_n;
    }
    out.held[k] = held_n > 0 ? held / static_cast<double>(held_n) : -1;
    out.bridged[k] = bridged_n > 0 ? bridged / static_cast<double>(bridged_n) : -1;
  }
  return out;
}

// A table of MeasureCarry read at `lag` frames: log-log between the measured lags around it,
// proportional to the lag outside them; < 0 when nothing was measured.
double ErrorAt(const std::array<double, kLags>& d, double lag) {
  lag = std::max(lag, 1e-3);
  int last = -1;  // the longest measured lag <= `lag`
  for (int k = 0; k < kLags && static_cast<double>(int64_t{1} << k) <= lag; ++k) {
    if (d[k] >= 0) last = k;
  }
  if (last < 0) {  // under the shortest measured lag
    for (int k = 0; k < kLags; ++k) {
      if (d[k] >= 0) return d[k] * lag / static_cast<double>(int64_t{1} << k);
    }
    return -1;
  }
  const double at = static_cast<double>(int64_t{1} << last);
  for (int k = last + 1; k < kLags; ++k) {
    if (d[k] < 0) continue;
    const double next = static_cast<double>(int64_t{1} << k);
    if (d[last] <= 0 || d[k] <= 0) return d[last] + (d[k] - d[last]) * (lag - at) / (next - at);
    const double w = std::log(lag / at) / std::log(next / at);
    return std::exp((1 - w) * std::log(d[last]) + w * std::log(d[k]));
  }
  return d[last] * lag / at;
}

// The levels of MeasureCarry that ErrorAt reads for lags up to `lag`: those up to the first at
// or above it, and one more.
int LevelsFor(int64_t lag) {
  int k = 0;
  while (k < kLags && (int64_t{1} << k) < lag) ++k;
  return std::min(k + 2, kLags);
}

}  // namespace

int64_t FillFromSeenJoints(std::vector<float>* xy, const std::vector<char>& seen, int64_t frames) {
  const Clip clip(*xy, seen, frames);
  // Per detected joint, the frames to refill: it is missing, another joint was seen.
  std::array<std::vector<int64_t>, kNumJoints> targets;
  bool any = false;
  for (int64_t f = 0; f < frames; ++f) {
    bool any_seen = false;
    for (int j = 0; j < kNumJoints; ++j) any_seen |= IsDetected(j) && clip.Seen(f, j);
    if (!any_seen) continue;
    for (int j = 0; j < kNumJoints; ++j) {
      if (IsDetected(j) && !clip.Seen(f, j)) targets[j].push_back(f), any = true;
    }
  }
  if (!any) return 0;  // a clip with nothing missing (or nothing seen beside it) as it is
  // A floor under every variance: (1e-4 of the clip's spread)^2, in its units.
  const auto [lo, hi] = std::minmax_element(xy->begin(), xy->end());
  const double spread = std::max(1e-4 * (static_cast<double>(*hi) - *lo), 1e-12);
  const double floor = spread * spread;

  std::vector<float> out = *xy;
  int64_t rewritten = 0;
  // MeasureCarry of each pair (its offset's carry is the same both ways), with its levels.
  std::map<std::pair<int, int>, std::pair<int, CarryErrors>> carried;
  PairTrack pair;
  auto carry_of = [&](int j, int d, int levels) -> const CarryErrors& {
    auto& entry = carried[{std::min(j, d), std::max(j, d)}];
    if (entry.first < levels) {
      TrackPair(clip, j, d, &pair);
      entry = {levels, MeasureCarry(pair, d == j, levels)};
    }
    return entry.second;
  };
  auto both = [&](int64_t f, int j, int d) { return clip.Seen(f, j) && clip.Seen(f, d); };
  struct Use {
    size_t target;  // the index of the frame in targets[j]
    int64_t a, b;   // the nearest frames before and after it with both joints seen
  };
  std::vector<Use> uses;
  std::vector<double> sum_w, sum_x, sum_y;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::vector<int64_t>& to_refill = targets[j];
    if (to_refill.empty()) continue;
    sum_w.assign(to_refill.size(), 0);
    sum_x.assign(to_refill.size(), 0);
    sum_y.assign(to_refill.size(), 0);
    for (int d = 0; d < kNumJoints; ++d) {
      if (!IsDetected(d)) continue;
      uses.clear();
      int64_t longest = 1;  // the longest lag read below
      for (size_t t = 0; t < to_refill.size(); ++t) {
        const int64_t f = to_refill[t];
        if (d != j && !clip.Seen(f, d)) continue;
        int64_t a = f - 1, b = f + 1;
        while (a >= 0 && !both(a, j, d)) --a;
        while (b < frames && !both(b, j, d)) ++b;
        if (a < 0 && b >= frames) continue;
        uses.push_back({t, a, b});
        longest = std::max(longest, a < 0 ? b - f : (b >= frames ? f - a : b - a));
      }
      if (uses.empty()) continue;
      const CarryErrors& carry = carry_of(j, d, LevelsFor(longest));
      for (const auto& [t, a, b] : uses) {
        const int64_t f = to_refill[t];
        double variance, w_after;
        if (a < 0 || b >= frames) {  // held from the one end there is
          w_after = a < 0 ? 1 : 0;
          variance = ErrorAt(carry.held, static_cast<double>(a < 0 ? b - f : f - a));
        } else {  // interpolated: the midpoint's error, less towards the ends
          w_after = static_cast<double>(f - a) / static_cast<double>(b - a);
          variance =
              ErrorAt(carry.bridged, static_cast<double>(b - a)) * 4 * w_after * (1 - w_after);
        }
        if (variance < 0) continue;
        const double w = 1.0 / (variance + floor);
        double estimate[2];
        for (int c = 0; c < 2; ++c) {
          if (d == j) {
            estimate[c] = clip.At(f, j, c);  // its own track's fill
          } else {
            const double from = clip.Offset(a >= 0 ? a : b, j, d, c);
            const double to = b < frames ? clip.Offset(b, j, d, c) : from;
            estimate[c] = clip.At(f, d, c) + (1 - w_after) * from + w_after * to;
          }
        }
        sum_w[t] += w;
        sum_x[t] += w * estimate[0];
        sum_y[t] += w * estimate[1];
      }
    }
    for (size_t t = 0; t < to_refill.size(); ++t) {
      if (sum_w[t] <= 0) continue;
      const int64_t f = to_refill[t];
      out[(f * kNumJoints + j) * 2] = static_cast<float>(sum_x[t] / sum_w[t]);
      out[(f * kNumJoints + j) * 2 + 1] = static_cast<float>(sum_y[t] / sum_w[t]);
      ++rewritten;
    }
  }
  *xy = std::move(out);
  return rewritten;
}

}  // namespace transmomo
