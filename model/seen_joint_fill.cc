// Filling missing points from the joints seen in the same frame; see seen_joint_fill.h.
#include "model/seen_joint_fill.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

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

// A predictor of joint j's point: its own track's fill (d1 == j), j's offset from one joint d1
// (d2 < 0), or j's place in the frame of two joints d1 and d2 (a triad): the complex ratio
// (j - d1) / (d2 - d1), which stays nearly the same where a limb swings or the body turns.
struct Predictor {
  int j, d1, d2;
  bool own() const { return d1 == j; }
  bool triad() const { return d2 >= 0; }
};

// A triad is read only where its base d2 - d1 is at least this fraction of its mean square
// length (over the frames both were seen): a base seen end on turns the ratio into noise.
constexpr double kShortestBase = 0.1;

// A predictor's value over the clip: `base_ok` where the joints it reads from were seen (and a
// triad's base is long enough), `both` where j was seen too; `value` [frames, 2] (for a triad
// the ratio, else the offset or the point); `base` [frames, 2] (a triad's d2 - d1); `before`
// and `after` [frames], the nearest frame before and after each where `both` holds (-1 and
// frames where there is none).
struct PredictorTrack {
  std::vector<char> base_ok, both;
  std::vector<double> value, base;
  std::vector<int64_t> before, after;
};

void TrackPredictor(const Clip& clip, const Predictor& p, PredictorTrack* out) {
  const int64_t t = clip.frames();
  out->base_ok.assign(t, 0);
  out->both.assign(t, 0);
  out->value.assign(2 * t, 0);
  out->base.assign(2 * t, 0);
  double mean_square = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < t; ++f) {
    out->base_ok[f] = p.own() || (clip.Seen(f, p.d1) && (!p.triad() || clip.Seen(f, p.d2)));
    if (!p.triad()) {
      for (int c = 0; c < 2; ++c) out->value[2 * f + c] = clip.Offset(f, p.j, p.d1, c);
      continue;
    }
    const double bx = clip.At(f, p.d2, 0) - clip.At(f, p.d1, 0);
    const double by = clip.At(f, p.d2, 1) - clip.At(f, p.d1, 1);
    out->base[2 * f] = bx;
    out->base[2 * f + 1] = by;
    if (out->base_ok[f]) mean_square += bx * bx + by * by, ++n;
  }
  const double shortest = n > 0 ? kShortestBase * mean_square / static_cast<double>(n) : 0;
  for (int64_t f = 0; f < t; ++f) {
    if (p.triad()) {
      const double bx = out->base[2 * f], by = out->base[2 * f + 1];
      const double b2 = bx * bx + by * by;
      out->base_ok[f] = out->base_ok[f] && b2 > 0 && b2 >= shortest;
      if (out->base_ok[f]) {  // (j - d1) / (d2 - d1), complex
        const double ox = clip.Offset(f, p.j, p.d1, 0), oy = clip.Offset(f, p.j, p.d1, 1);
        out->value[2 * f] = (ox * bx + oy * by) / b2;
        out->value[2 * f + 1] = (oy * bx - ox * by) / b2;
      }
    }
    out->both[f] = out->base_ok[f] && clip.Seen(f, p.j);
  }
  out->before.resize(t);
  out->after.resize(t);
  for (int64_t f = 0, last = -1; f < t; ++f) {
    out->before[f] = last;
    if (out->both[f]) last = f;
  }
  for (int64_t f = t - 1, next = t; f >= 0; --f) {
    out->after[f] = next;
    if (out->both[f]) next = f;
  }
}

// How well a predictor's value is carried across a gap, measured on the frames where all of its
// joints were seen (in the value's units: a triad's ratio has none): per lag 2^k (k < levels),
// `held` the mean squared change (both coordinates) over the lag (a value held from one end), and
// `bridged` the mean squared distance of the midpoint of a gap of 2^k frames from the straight line
// between its ends (a value interpolated across it; for a track's own fill, `own`, from the cubic
// through the ends and one lag beyond each, since its smoother bends with the motion); < 0 where no
// such frames exist or not measured.
struct CarryErrors {
  std::array<double, kLags> held, bridged;
};

CarryErrors MeasureCarry(const PredictorTrack& p, bool own, int levels) {
  CarryErrors out;
  out.held.fill(-1);
  out.bridged.fill(-1);
  const int64_t t = static_cast<int64_t>(p.both.size());
  const char* both = p.both.data();
  const double* o = p.value.data();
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

// The joints next to each other on the body (limbs, the torso's sides and diagonals, the nose
// beside the shoulders), among the 13 detected.
constexpr std::array<std::pair<int, int>, 16> kNeighbours = {{
    {kNose, kRShoulder},
    {kNose, kLShoulder},
    {kRShoulder, kLShoulder},
    {kRShoulder, kRElbow},
    {kRElbow, kRWrist},
    {kLShoulder, kLElbow},
    {kLElbow, kLWrist},
    {kRShoulder, kRHip},
    {kLShoulder, kLHip},
    {kRShoulder, kLHip},
    {kLShoulder, kRHip},
    {kRHip, kLHip},
    {kRHip, kRKnee},
    {kRKnee, kRAnkle},
    {kLHip, kLKnee},
    {kLKnee, kLAnkle},
}};

bool Neighbours(int a, int b) {
  for (const auto& [x, y] : kNeighbours) {
    if ((x == a && y == b) || (x == b && y == a)) return true;
  }
  return false;
}

// Every predictor of joint j: its own fill, the offset from each other detected joint, and the
// triads (d1, d2) with d1 next to j and d2 next to j or to d1, each pair once.
std::vector<Predictor> PredictorsOf(int j) {
  std::vector<Predictor> out;
  for (int d = 0; d < kNumJoints; ++d) {
    if (IsDetected(d)) out.push_back({j, d, -1});  // d == j: its own fill
  }
  for (int d1 = 0; d1 < kNumJoints; ++d1) {
    if (!IsDetected(d1) || d1 == j || !Neighbours(j, d1)) continue;
    for (int d2 = 0; d2 < kNumJoints; ++d2) {
      if (!IsDetected(d2) || d2 == j || d2 == d1) continue;
      if (!Neighbours(j, d2) && !Neighbours(d1, d2)) continue;
      if (Neighbours(j, d2) && d2 < d1) continue;  // (d2, d1) is there already
      out.push_back({j, d1, d2});
    }
  }
  return out;
}

// Predictor p's estimate of j at frame f from its value carried to f (`carried`).
void Estimate(const Clip& clip, const Predictor& p, const PredictorTrack& track, int64_t f,
              const double carried[2], double estimate[2]) {
  if (p.own()) {
    for (int c = 0; c < 2; ++c) estimate[c] = clip.At(f, p.j, c);
    return;
  }
  double offset[2] = {carried[0], carried[1]};
  if (p.triad()) {
    const double bx = track.base[2 * f], by = track.base[2 * f + 1];
    offset[0] = carried[0] * bx - carried[1] * by;
    offset[1] = carried[0] * by + carried[1] * bx;
  }
  for (int c = 0; c < 2; ++c) estimate[c] = clip.At(f, p.d1, c) + offset[c];
}

// The predictors' estimates of one joint's points to refill, by family: within a family
// (its own fill, the offsets, the triads) the inverse-variance mean; the families then weighed
// by their best member's inverse variance, since a family's members share most of their
// errors (a dozen offsets carried from joints that move together are not a dozen witnesses).
class Votes {
 public:
  enum Family { kOwn, kOffsets, kTriads, kFamilies };

  void Reset(size_t points) {
    for (auto& f : families_) f.assign(points, Sums{});
  }
  void Add(Family family, size_t point, double weight, const double estimate[2]) {
    Sums& s = families_[family][point];
    s.w += weight;
    s.x += weight * estimate[0];
    s.y += weight * estimate[1];
    s.best = std::max(s.best, weight);
  }
  // The estimate of `point`; false when no predictor reached it.
  bool Result(size_t point, double out[2]) const {
    double w = 0, x = 0, y = 0;
    for (const auto& family : families_) {
      const Sums& s = family[point];
      if (s.w <= 0) continue;
      w += s.best;
      x += s.best * s.x / s.w;
      y += s.best * s.y / s.w;
    }
    if (w <= 0) return false;
    out[0] = x / w;
    out[1] = y / w;
    return true;
  }

 private:
  struct Sums {
    double w = 0, x = 0, y = 0, best = 0;
  };
  std::array<std::vector<Sums>, kFamilies> families_;
};

// MeasureCarry of each predictor, with the levels measured; an offset's carry is the same both
// ways, so the pair (j, d) is kept once.
class CarryCache {
 public:
  const CarryErrors& Of(const Predictor& p, const PredictorTrack& track, int levels) {
    const std::array<int, 3> key =
        p.triad() ? std::array<int, 3>{p.j, p.d1, p.d2}
                  : std::array<int, 3>{std::min(p.j, p.d1), std::max(p.j, p.d1), -1};
    auto& entry = carried_[key];
    if (entry.first < levels) entry = {levels, MeasureCarry(track, p.own(), levels)};
    return entry.second;
  }

 private:
  std::map<std::array<int, 3>, std::pair<int, CarryErrors>> carried_;
};

// Adds predictor p's estimates of j's points `to_refill` (frames) to `votes`, each weighed by
// 1 / (its variance from the carry measured on the clip + `floor`); `scratch` holds its track.
void Vote(const Clip& clip, const Predictor& p, const std::vector<int64_t>& to_refill, double floor,
          CarryCache* cache, PredictorTrack* scratch, Votes* votes) {
  const int64_t frames = clip.frames();
  PredictorTrack& track = *scratch;
  TrackPredictor(clip, p, &track);
  struct Use {
    size_t target;  // the index of the frame in to_refill
    int64_t a, b;   // the nearest frames before and after it where the predictor was read
  };
  std::vector<Use> uses;
  int64_t longest = 1;  // the longest lag read below
  for (size_t t = 0; t < to_refill.size(); ++t) {
    const int64_t f = to_refill[t];
    if (!track.base_ok[f]) continue;
    const int64_t a = track.before[f], b = track.after[f];
    if (a < 0 && b >= frames) continue;
    uses.push_back({t, a, b});
    longest = std::max(longest, a < 0 ? b - f : (b >= frames ? f - a : b - a));
  }
  if (uses.empty()) return;
  const CarryErrors& carry = cache->Of(p, track, LevelsFor(longest));
  const Votes::Family family = p.own() ? Votes::kOwn : p.triad() ? Votes::kTriads : Votes::kOffsets;
  for (const auto& [t, a, b] : uses) {
    const int64_t f = to_refill[t];
    double variance, w_after;
    if (a < 0 || b >= frames) {  // held from the one end there is
      w_after = a < 0 ? 1 : 0;
      variance = ErrorAt(carry.held, static_cast<double>(a < 0 ? b - f : f - a));
    } else {  // interpolated: the midpoint's error, less towards the ends
      w_after = static_cast<double>(f - a) / static_cast<double>(b - a);
      variance = ErrorAt(carry.bridged, static_cast<double>(b - a)) * 4 * w_after * (1 - w_after);
    }
    if (variance < 0) continue;
    if (p.triad()) {  // the ratio's error in the units of the points: times |d2 - d1|^2
      variance *=
          track.base[2 * f] * track.base[2 * f] + track.base[2 * f + 1] * track.base[2 * f + 1];
    }
    double value[2], estimate[2];
    const int64_t from = a >= 0 ? a : b, to = b < frames ? b : from;
    for (int c = 0; c < 2; ++c) {
      value[c] = (1 - w_after) * track.value[2 * from + c] + w_after * track.value[2 * to + c];
    }
    Estimate(clip, p, track, f, value, estimate);
    votes->Add(family, t, 1.0 / (variance + floor), estimate);
  }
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
  CarryCache cache;
  PredictorTrack scratch;
  Votes votes;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::vector<int64_t>& to_refill = targets[j];
    if (to_refill.empty()) continue;
    votes.Reset(to_refill.size());
    for (const Predictor& p : PredictorsOf(j))
      Vote(clip, p, to_refill, floor, &cache, &scratch, &votes);
    for (size_t t = 0; t < to_refill.size(); ++t) {
      double estimate[2];
      if (!votes.Result(t, estimate)) continue;
      const int64_t f = to_refill[t];
      out[(f * kNumJoints + j) * 2] = static_cast<float>(estimate[0]);
      out[(f * kNumJoints + j) * 2 + 1] = static_cast<float>(estimate[1]);
      ++rewritten;
    }
  }
  *xy = std::move(out);
  return rewritten;
}

}  // namespace transmomo
