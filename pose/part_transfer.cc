// Body parts carried onto a retargeted body; see part_transfer.h.
#include "pose/part_transfer.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace transmomo::pose {
namespace {

using formats::BodyParts;
using formats::IsMissing;
using formats::kFootPoints;
using formats::kHandPoints;
using formats::kHeadPoints;
using formats::kOurJoints;

// Our joints (formats/keypoint_layouts.h).
constexpr int kNose = 0, kNeck = 1, kRElbow = 3, kRWrist = 4, kLElbow = 6, kLWrist = 7;
constexpr int kRKnee = 10, kRAnkle = 11, kLKnee = 13, kLAnkle = 14;
constexpr float kMinSegment = 1e-3f;  // pixels: shorter segments give no direction

struct Point {
  float x = 0, y = 0;
};

Point Joint(const float* joints, int64_t t, int j) {
  const float* p = joints + (t * kOurJoints + j) * 2;
  return {p[0], p[1]};
}

float Distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

// The lengths of segment (from, to) over all frames.
std::vector<float> SegmentLengths(const float* joints, int64_t frames, int from, int to) {
  std::vector<float> out;
  out.reserve(static_cast<size_t>(frames));
  for (int64_t t = 0; t < frames; ++t) {
    out.push_back(Distance(Joint(joints, t, from), Joint(joints, t, to)));
  }
  return out;
}

// RobustLength of both sides' segments (pairs of joints) together.
float PairedLength(const float* joints, int64_t frames, int from_a, int to_a, int from_b,
                   int to_b) {
  std::vector<float> lengths = SegmentLengths(joints, frames, from_a, to_a);
  const std::vector<float> b = SegmentLengths(joints, frames, from_b, to_b);
  lengths.insert(lengths.end(), b.begin(), b.end());
  return RobustLength(std::move(lengths));
}

// The angle in radians that turns segment (from, to) of `source` frame t onto the same segment
// of `retargeted`; 0 when either is too short to have a direction.
float TurnAngle(const float* source, const float* retargeted, int64_t t, int from, int to) {
  const Point s0 = Joint(source, t, from), s1 = Joint(source, t, to);
  const Point r0 = Joint(retargeted, t, from), r1 = Joint(retargeted, t, to);
  if (Distance(s0, s1) < kMinSegment || Distance(r0, r1) < kMinSegment) return 0;
  return std::atan2(r1.y - r0.y, r1.x - r0.x) - std::atan2(s1.y - s0.y, s1.x - s0.x);
}

float Ratio(float numerator, float denominator) {
  return denominator > kMinSegment && numerator > 0 ? numerator / denominator : 1.0f;
}

// Points [first, first + count) of frame t of `in` ([frames, stride, 3]) moved rigidly: each
// present point p goes to anchor_out + scale * R(angle) * (p - anchor_in).
void Carry(const std::vector<float>& in, int stride, int64_t t, int first, int count,
           Point anchor_in, Point anchor_out, float angle, float scale, std::vector<float>* out) {
  const float c = std::cos(angle) * scale, s = std::sin(angle) * scale;
  for (int i = first; i < first + count; ++i) {
    const float* p = in.data() + (t * stride + i) * 3;
    float* q = out->data() + (t * stride + i) * 3;
    if (IsMissing(p[0], p[1], p[2])) {
      q[0] = q[1] = q[2] = 0;
      continue;
    }
    const float dx = p[0] - anchor_in.x, dy = p[1] - anchor_in.y;
    q[0] = anchor_out.x + c * dx - s * dy;
    q[1] = anchor_out.y + s * dx + c * dy;
    q[2] = p[2];
  }
}

// The hand's anchor in the source: its own wrist point when present, else the body's wrist.
Point HandAnchor(const std::vector<float>& hand, int64_t t, Point body_wrist) {
  const float* w = hand.data() + t * kHandPoints * 3;
  return IsMissing(w[0], w[1], w[2]) ? body_wrist : Point{w[0], w[1]};
}

std::vector<float> WristToFingerBases(const std::vector<float>& hand, int64_t frames) {
  static constexpr int kBases[] = {5, 9, 13, 17};
  std::vector<float> out;
  for (int64_t t = 0; t < frames && !hand.empty(); ++t) {
    const float* h = hand.data() + t * kHandPoints * 3;
    if (IsMissing(h[0], h[1], h[2])) continue;
    float sum = 0;
    int n = 0;
    for (int b : kBases) {
      const float* p = h + b * 3;
      if (IsMissing(p[0], p[1], p[2])) continue;
      sum += Distance({h[0], h[1]}, {p[0], p[1]});
      ++n;
    }
    if (n > 0) out.push_back(sum / static_cast<float>(n));
  }
  return out;
}

}  // namespace

float RobustLength(std::vector<float> lengths) {
  if (lengths.empty()) return 0;
  const size_t k = (lengths.size() - 1) * 3 / 4;
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(k),
                   lengths.end());
  return lengths[k];
}

float HandSize(const BodyParts& parts) {
  std::vector<float> lengths = WristToFingerBases(parts.hand_left, parts.frames);
  const std::vector<float> right = WristToFingerBases(parts.hand_right, parts.frames);
  lengths.insert(lengths.end(), right.begin(), right.end());
  return RobustLength(std::move(lengths));
}

BodyParts TransferParts(const BodyParts& source, const float* source_joints,
                        const float* retargeted, int64_t frames, const TargetParts& target) {
  BodyParts out;
  out.frames = frames;
  out.face_points = source.face_points;
  for (auto [in, to] : {std::pair{&source.head, &out.head},
                        {&source.feet, &out.feet},
                        {&source.hand_left, &out.hand_left},
                        {&source.hand_right, &out.hand_right},
                        {&source.face, &out.face}}) {
    if (!in->empty()) to->assign(in->size(), 0.0f);
  }
  const float head_scale = Ratio(RobustLength(SegmentLengths(retargeted, frames, kNeck, kNose)),
                                 RobustLength(SegmentLengths(source_joints, frames, kNeck, kNose)));
  const float shin_scale =
      Ratio(PairedLength(retargeted, frames, kRKnee, kRAnkle, kLKnee, kLAnkle),
            PairedLength(source_joints, frames, kRKnee, kRAnkle, kLKnee, kLAnkle));
  const float source_hand = HandSize(source);
  const float hand_scale =
      target.hand_size > 0 && source_hand > 0
          ? target.hand_size / source_hand
          : Ratio(PairedLength(retargeted, frames, kRElbow, kRWrist, kLElbow, kLWrist),
                  PairedLength(source_joints, frames, kRElbow, kRWrist, kLElbow, kLWrist));
  for (int64_t t = 0; t < frames; ++t) {
    const Point nose_in = Joint(source_joints, t, kNose), nose_out = Joint(retargeted, t, kNose);
    const float head_turn = TurnAngle(source_joints, retargeted, t, kNeck, kNose);
    if (!source.head.empty()) {
      Carry(source.head, kHeadPoints, t, 0, kHeadPoints, nose_in, nose_out, head_turn, head_scale,
            &out.head);
    }
    if (!source.face.empty()) {
      Carry(source.face, source.face_points, t, 0, source.face_points, nose_in, nose_out, head_turn,
            head_scale, &out.face);
    }
    if (!source.feet.empty()) {  // 0-2 the left foot, 3-5 the right
      Carry(source.feet, kFootPoints, t, 0, 3, Joint(source_joints, t, kLAnkle),
            Joint(retargeted, t, kLAnkle), TurnAngle(source_joints, retargeted, t, kLKnee, kLAnkle),
            shin_scale, &out.feet);
      Carry(source.feet, kFootPoints, t, 3, 3, Joint(source_joints, t, kRAnkle),
            Joint(retargeted, t, kRAnkle), TurnAngle(source_joints, retargeted, t, kRKnee, kRAnkle),
            shin_scale, &out.feet);
    }
    for (auto [hand, hand_out, elbow, wrist] :
         {std::tuple{&source.hand_left, &out.hand_left, kLElbow, kLWrist},
          std::tuple{&source.hand_right, &out.hand_right, kRElbow, kRWrist}}) {
      if (hand->empty()) continue;
      Carry(*hand, kHandPoints, t, 0, kHandPoints,
            HandAnchor(*hand, t, Joint(source_joints, t, wrist)), Joint(retargeted, t, wrist),
            TurnAngle(source_joints, retargeted, t, elbow, wrist), hand_scale, hand_out);
    }
  }
  return out;
}

}  // namespace transmomo::pose
