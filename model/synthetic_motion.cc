// Procedural motion; see synthetic_motion.h.
#include "model/synthetic_motion.h"

#include <cmath>

#include "model/skeleton.h"

namespace transmomo {
namespace {

using V3 = std::array<double, 3>;
using M3 = std::array<V3, 3>;  // rows

M3 RotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
M3 RotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
M3 RotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}
M3 Mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
V3 Apply(const M3& m, const V3& v) {
  return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
          m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
          m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}
V3 Add(const V3& a, const V3& b, double s = 1.0) {
  return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
}

}  // namespace

std::vector<float> SynthesizeMotion(const BodyShape& body, const SyntheticOptions& o) {
  const auto& L = body.lengths;
  std::vector<float> out(static_cast<size_t>(o.frames) * kNumJoints * 3);
  const V3 down{0, -1, 0}, up{0, 1, 0};
  for (int64_t f = 0; f < o.frames; ++f) {
    const double t = f / o.fps;
    const double w = 2 * M_PI * o.tempo * t + o.phase;
    double arm_swing = 0, arm_raise_r = 0.15, arm_raise_l = 0.15, elbow_r = 0.3, elbow_l = 0.3;
    double leg_swing = 0, knee_r = 0.1, knee_l = 0.1, torso_yaw = 0, lean = 0.05, bounce = 0;
    double forward = 0;
    switch (o.style) {
      case SyntheticStyle::kWalk:
        arm_swing = 0.5 * std::sin(w);
        leg_swing = 0.45 * std::sin(w);
        knee_r = 0.1 + 0.6 * std::max(0.0, std::sin(w + 1.2));
        knee_l = 0.1 + 0.6 * std::max(0.0, std::sin(w + 1.2 + M_PI));
        bounce = 0.02 * std::cos(2 * w);
        forward = 1.2 * t;
        break;
      case SyntheticStyle::kWave:
        arm_raise_r = 2.4 + 0.1 * std::sin(w);
        elbow_r = 0.6 + 0.5 * std::sin(2 * w);
        arm_raise_l = 0.2;
        torso_yaw = 0.1 * std::sin(w);
        break;
      case SyntheticStyle::kDance:
        arm_raise_r = 1.2 + 0.9 * std::sin(w);
        arm_raise_l = 1.2 + 0.9 * std::sin(w + M_PI);
        elbow_r = 0.8 + 0.6 * std::sin(2 * w);
        elbow_l = 0.8 + 0.6 * std::cos(2 * w);
        leg_swing = 0.25 * std::sin(w);
        knee_r = 0.3 + 0.3 * std::sin(2 * w);
        knee_l = 0.3 + 0.3 * std::cos(2 * w);
        torso_yaw = 0.5 * std::sin(0.5 * w);
        lean = 0.15 * std::sin(w);
        bounce = 0.04 * std::sin(2 * w);
        break;
    }
    const M3 heading = RotY(o.heading);
    const M3 torso = Mul(heading, Mul(RotY(torso_yaw), RotX(lean)));
    std::array<V3, kNumJoints> p{};
    const double hip_height = L[6] + L[7] - 0.02;
    p[kMidHip] = Apply(heading, V3{0, hip_height + bounce, forward});
    const V3 right = Apply(torso, V3{-1, 0, 0}), left = Apply(torso, V3{1, 0, 0});
    const M3 pelvis = Mul(heading, RotY(0.5 * torso_yaw));
    p[kRHip] = Add(p[kMidHip], Apply(pelvis, V3{-1, 0, 0}), L[5]);
    p[kLHip] = Add(p[kMidHip], Apply(pelvis, V3{1, 0, 0}), L[5]);
    p[kNeck] = Add(p[kMidHip], Apply(torso, up), L[4]);
    p[kNose] = Add(p[kNeck], Apply(Mul(torso, RotX(0.2)), up), L[0]);
    p[kRShoulder] = Add(p[kNeck], right, L[1]);
    p[kLShoulder] = Add(p[kNeck], left, L[1]);
    // Arms: raise sideways about the body's forward axis, swing about its side axis.
    const M3 r_upper = Mul(torso, Mul(RotZ(-arm_raise_r), RotX(-arm_swing)));
    const M3 l_upper = Mul(torso, Mul(RotZ(arm_raise_l), RotX(arm_swing)));
    p[kRElbow] = Add(p[kRShoulder], Apply(r_upper, down), L[2]);
    p[kLElbow] = Add(p[kLShoulder], Apply(l_upper, down), L[2]);
    p[kRWrist] = Add(p[kRElbow], Apply(Mul(r_upper, RotX(-elbow_r)), down), L[3]);
    p[kLWrist] = Add(p[kLElbow], Apply(Mul(l_upper, RotX(-elbow_l)), down), L[3]);
    const M3 r_thigh = Mul(pelvis, RotX(-leg_swing));
    const M3 l_thigh = Mul(pelvis, RotX(leg_swing));
    p[kRKnee] = Add(p[kRHip], Apply(r_thigh, down), L[6]);
    p[kLKnee] = Add(p[kLHip], Apply(l_thigh, down), L[6]);
    p[kRAnkle] = Add(p[kRKnee], Apply(Mul(r_thigh, RotX(knee_r)), down), L[7]);
    p[kLAnkle] = Add(p[kLKnee], Apply(Mul(l_thigh, RotX(knee_l)), down), L[7]);
    RecomputeMidpoints(p.data());
    for (int j = 0; j < kNumJoints; ++j)
      for (int d = 0; d < 3; ++d)
        out[(f * kNumJoints + j) * 3 + d] = static_cast<float>(p[j][d]);
  }
  return out;
}

}  // namespace transmomo
