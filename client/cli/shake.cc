// The shake measure; see shake.h.
#include "client/cli/shake.h"

#include <algorithm>
#include <cmath>

namespace transmomo::client {
namespace {

constexpr int kJoints = 15;
// Our joint order (model/skeleton.h), without the client linking the model.
enum : int {
  kNose = 0,
  kNeck = 1,
  kRShoulder = 2,
  kLShoulder = 5,
  kMidHip = 8,
  kRHip = 9,
  kRKnee = 10,
  kRAnkle = 11,
  kLHip = 12,
  kLKnee = 13,
  kLAnkle = 14
};

bool Seen(const float* p) { return p[2] >= 0.05f && !(p[0] == 0 && p[1] == 0); }

double Distance(const double a[2], const double b[2]) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

}  // namespace

Shake ShakeOf(const std::vector<float>& joints, int64_t frames) {
  Shake out;
  auto at = [&](int64_t f, int j) { return &joints[(f * kJoints + j) * 3]; };
  double sum = 0;
  for (int64_t f = 1; f + 1 < frames; ++f) {
    for (int j = 0; j < kJoints; ++j) {
      if (j == kNeck || j == kMidHip) continue;
      const float *a = at(f - 1, j), *b = at(f, j), *c = at(f + 1, j);
      if (!Seen(a) || !Seen(b) || !Seen(c)) continue;
      sum += std::hypot(c[0] - 2.0 * b[0] + a[0], c[1] - 2.0 * b[1] + a[1]);
      ++out.samples;
    }
  }
  if (out.samples > 0) out.acceleration = sum / static_cast<double>(out.samples);
  std::vector<double> heights;
  for (int64_t f = 0; f < frames; ++f) {
    bool ok = true;
    for (int j : {kNose, kRShoulder, kLShoulder, kRHip, kLHip, kRKnee, kLKnee, kRAnkle, kLAnkle})
      ok = ok && Seen(at(f, j));
    if (!ok) continue;
    auto mid = [&](int a, int b, double m[2]) {
      m[0] = 0.5 * (at(f, a)[0] + at(f, b)[0]);
      m[1] = 0.5 * (at(f, a)[1] + at(f, b)[1]);
    };
    auto point = [&](int j, double p[2]) { p[0] = at(f, j)[0], p[1] = at(f, j)[1]; };
    double neck[2], hip[2], nose[2], rh[2], lh[2], rk[2], lk[2], ra[2], la[2];
    mid(kRShoulder, kLShoulder, neck);
    mid(kRHip, kLHip, hip);
    point(kNose, nose), point(kRHip, rh), point(kLHip, lh), point(kRKnee, rk), point(kLKnee, lk);
    point(kRAnkle, ra), point(kLAnkle, la);
    heights.push_back(Distance(nose, neck) + Distance(neck, hip) +
                      0.5 * (Distance(rh, rk) + Distance(lh, lk)) +
                      0.5 * (Distance(rk, ra) + Distance(lk, la)));
  }
  if (!heights.empty()) {
    std::sort(heights.begin(), heights.end());
    out.body_height = heights[static_cast<size_t>(0.9 * static_cast<double>(heights.size() - 1))];
  }
  return out;
}

}  // namespace transmomo::client
