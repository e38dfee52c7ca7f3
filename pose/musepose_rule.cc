// MusePose's per-limb alignment on our joints and parts; see musepose_rule.h.
#include "pose/musepose_rule.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "model/skeleton.h"

namespace transmomo::pose {
namespace {

using formats::BodyParts;
using formats::kHandPoints;
using formats::kHeadPoints;

constexpr int kJ = kNumJoints;
constexpr int kREar = 2, kLEar = 3;  // head points (formats/body_parts.h)

double Dist(const float* p, int a, int b) {
  return std::hypot(p[2 * a] - p[2 * b], p[2 * a + 1] - p[2 * b + 1]);
}

double Ratio(double num, double den) {
  const double r = num / den;
  return std::isfinite(r) ? r : 1.0;
}

double SegmentRatio(const float* r, const float* f, int a, int b) {
  return Ratio(Dist(r, a, b), Dist(f, a, b));
}

// |mid(a1, a2) - b| of a [15, 2] pose.
double MidDist(const float* p, int a1, int a2, int b) {
  return std::hypot(0.5 * (p[2 * a1] + p[2 * a2]) - p[2 * b],
                    0.5 * (p[2 * a1 + 1] + p[2 * a2 + 1]) - p[2 * b + 1]);
}

// q = base + s (child - parent), 2D.
void Rebuild(const float* base, const float* child, const float* parent, double s, float* q) {
  for (int d = 0; d < 2; ++d) q[d] = static_cast<float>(base[d] + s * (child[d] - parent[d]));
}

// Frame t's point i of a [frames, n, 3] part, or nullptr when the part is empty or the point
// missing.
const float* PartPoint(const std::vector<float>& part, int n, int64_t t, int i) {
  if (part.empty()) return nullptr;
  const float* p = &part[(t * n + i) * 3];
  return formats::IsMissing(p[0], p[1], p[2]) ? nullptr : p;
}

// Points [first, first + count) of frame t: each present point kept at its offset from
// `anchor_in`, moved to `anchor_out`, scaled by s about it; missing points (0, 0, 0).
void Follow(const std::vector<float>& in, int n, int64_t t, int first, int count,
            const float* anchor_in, const float* anchor_out, double s, std::vector<float>* out) {
  for (int i = first; i < first + count; ++i) {
    const float* p = PartPoint(in, n, t, i);
    float* q = &(*out)[(t * n + i) * 3];
    if (p == nullptr) continue;
    Rebuild(anchor_out, p, anchor_in, s, q);
    q[2] = p[2];
  }
}

// MusePose's scale_hand: the mean of the wrist -> finger-base ratios (hand points 0 -> 1, 5, 9,
// 13, 17 of both hands) usable in R and F, averaged with the two arm ratios; the arm ratios'
// mean when no ratio is usable.
double HandRatio(const BodyParts& still, const BodyParts& source, int64_t f, double arm_upper,
                 double arm_lower) {
  double sum = 0;
  int n = 0;
  for (auto [r_hand, f_hand] : {std::pair{&still.hand_left, &source.hand_left},
                                std::pair{&still.hand_right, &source.hand_right}}) {
    for (int base : {1, 5, 9, 13, 17}) {
      const float *r0 = PartPoint(*r_hand, kHandPoints, 0, 0),
                  *r1 = PartPoint(*r_hand, kHandPoints, 0, base);
      const float *f0 = PartPoint(*f_hand, kHandPoints, f, 0),
                  *f1 = PartPoint(*f_hand, kHandPoints, f, base);
      if (r0 == nullptr || r1 == nullptr || f0 == nullptr || f1 == nullptr) continue;
      const double fd = std::hypot(f1[0] - f0[0], f1[1] - f0[1]);
      if (fd == 0) continue;
      sum += std::hypot(r1[0] - r0[0], r1[1] - r0[1]) / fd;
      ++n;
    }
  }
  if (n == 0) return 0.5 * (arm_upper + arm_lower);
  return (sum / n + arm_upper + arm_lower) / 3;
}

}  // namespace

AlignedPose MusePoseAlign(const float* source, int64_t frames, const BodyParts& source_parts,
                          const float* still, const BodyParts& still_parts,
                          int64_t calibration_frame) {
  AlignedPose out;
  out.joints.assign(static_cast<size_t>(frames) * kJ * 2, 0.0f);
  out.parts = source_parts;  // the face stays; the rest is overwritten below
  out.parts.frames = frames;
  for (auto* part :
       {&out.parts.head, &out.parts.feet, &out.parts.hand_left, &out.parts.hand_right}) {
    std::fill(part->begin(), part->end(), 0.0f);
  }
  if (frames <= 0) return out;
  const int64_t fi = std::clamp<int64_t>(calibration_frame, 0, frames - 1);
  const float* r = still;
  const float* f = source + fi * kJ * 2;
  const double neck = SegmentRatio(r, f, kNose, kNeck);
  const double shoulder = SegmentRatio(r, f, kRShoulder, kLShoulder);
  const double arm_upper =
      0.5 * (SegmentRatio(r, f, kRShoulder, kRElbow) + SegmentRatio(r, f, kLShoulder, kLElbow));
  const double arm_lower =
      0.5 * (SegmentRatio(r, f, kRElbow, kRWrist) + SegmentRatio(r, f, kLElbow, kLWrist));
  const double body_len = Ratio(MidDist(r, kRHip, kLHip, kNeck), MidDist(f, kRHip, kLHip, kNeck));
  const double leg_upper =
      0.5 * (SegmentRatio(r, f, kRHip, kRKnee) + SegmentRatio(r, f, kLHip, kLKnee));
  const double leg_lower =
      0.5 * (SegmentRatio(r, f, kRKnee, kRAnkle) + SegmentRatio(r, f, kLKnee, kLAnkle));
  const double hand = HandRatio(still_parts, source_parts, fi, arm_upper, arm_lower);
  double face = 1;
  {
    const float *r_re = PartPoint(still_parts.head, kHeadPoints, 0, kREar),
                *r_le = PartPoint(still_parts.head, kHeadPoints, 0, kLEar);
    const float *f_re = PartPoint(source_parts.head, kHeadPoints, fi, kREar),
                *f_le = PartPoint(source_parts.head, kHeadPoints, fi, kLEar);
    if (r_re != nullptr && r_le != nullptr && f_re != nullptr && f_le != nullptr) {
      face = Ratio(std::hypot(r_le[0] - r_re[0], r_le[1] - r_re[1]),
                   std::hypot(f_le[0] - f_re[0], f_le[1] - f_re[1]));
    }
  }
  for (int64_t t = 0; t < frames; ++t) {
    const float* p = source + t * kJ * 2;
    float* q = out.joints.data() + t * kJ * 2;
    auto P = [p](int j) { return p + 2 * j; };
    auto Q = [q](int j) { return q + 2 * j; };
    Q(kNeck)[0] = P(kNeck)[0];
    Q(kNeck)[1] = P(kNeck)[1];
    Rebuild(P(kNeck), P(kNose), P(kNeck), neck, Q(kNose));
    if (!source_parts.head.empty()) {
      Follow(source_parts.head, kHeadPoints, t, 0, kHeadPoints, P(kNose), Q(kNose), face,
             &out.parts.head);
    }
    for (auto [sh, el, wr, hand_in, hand_out] :
         {std::tuple{kRShoulder, kRElbow, kRWrist, &source_parts.hand_right, &out.parts.hand_right},
          std::tuple{kLShoulder, kLElbow, kLWrist, &source_parts.hand_left,
                     &out.parts.hand_left}}) {
      Rebuild(P(kNeck), P(sh), P(kNeck), shoulder, Q(sh));
      Rebuild(Q(sh), P(el), P(sh), arm_upper, Q(el));
      Rebuild(Q(el), P(wr), P(el), arm_lower, Q(wr));
      if (!hand_in->empty()) {
        Follow(*hand_in, kHandPoints, t, 0, kHandPoints, P(wr), Q(wr), hand, hand_out);
      }
    }
    Rebuild(P(kNeck), P(kMidHip), P(kNeck), body_len, Q(kMidHip));
    for (auto [hip, knee, ankle, first] :
         {std::tuple{kRHip, kRKnee, kRAnkle, 3}, std::tuple{kLHip, kLKnee, kLAnkle, 0}}) {
      Rebuild(P(kNeck), P(hip), P(kNeck), body_len, Q(hip));
      Rebuild(Q(hip), P(knee), P(hip), leg_upper, Q(knee));
      Rebuild(Q(knee), P(ankle), P(knee), leg_lower, Q(ankle));
      if (!source_parts.feet.empty()) {  // 0-2 the left foot, 3-5 the right
        Follow(source_parts.feet, formats::kFootPoints, t, first, 3, P(ankle), Q(ankle), leg_lower,
               &out.parts.feet);
      }
    }
  }
  return out;
}

}  // namespace transmomo::pose
