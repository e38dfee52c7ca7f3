// The points of a person beyond our 15 joints ("body parts"): the head's eyes and ears, the
// feet's toes and heels, two 21-point hands and a 68- or 70-point face, as whole-body detectors
// give them (OpenPose with --hand --face, DWPose, COCO-WholeBody); where each comes from in
// every body layout; and BODY_25 / COCO-18 bodies put back together from our 15 joints and
// the parts.
//
// Orders (each point (x, y, confidence), pixels, x right, y down):
//   head  [4]:  0 REye, 1 LEye, 2 REar, 3 LEar                      (BODY_25 joints 15-18)
//   feet  [6]:  0 LBigToe, 1 LSmallToe, 2 LHeel, 3 RBigToe, 4 RSmallToe, 5 RHeel
//                                                                   (BODY_25 joints 19-24)
//   hands [21]: OpenPose's hand model: 0 wrist, 1-4 thumb, 5-8 index, 9-12 middle,
//               13-16 ring, 17-20 little finger (base to tip); COCO-WholeBody and DWPose hands
//               are in the same order
//   face  [68]: the iBUG 300-W 68 landmarks (DWPose, COCO-WholeBody); [70] adds OpenPose's
//               two pupils (68 right, 69 left)
// Where the head and feet come from, by body layout (- = the layout has none):
//   body25:      head 15-18,             feet 19-24
//   body25b:     head 2, 1, 4, 3,        feet 19-24
//   coco18:      head 14-17,             feet -
//   coco17:      head 2, 1, 4, 3,        feet -
//   mediapipe33: head 5, 2, 8, 7,        feet 31, -, 29, 32, -, 30 (foot index as big toe)
//   transmomo15: -                       -
// A point the detector did not find is (0, 0, 0) (IsMissing in keypoint_layouts.h).
#ifndef TRANSMOMO_FORMATS_BODY_PARTS_H_
#define TRANSMOMO_FORMATS_BODY_PARTS_H_

#include <array>
#include <cstdint>
#include <vector>

#include "formats/keypoint_layouts.h"

namespace transmomo::formats {

inline constexpr int kHeadPoints = 4;
inline constexpr int kFootPoints = 6;
inline constexpr int kHandPoints = 21;
inline constexpr int kFacePoints = 68;
inline constexpr int kFacePointsWithPupils = 70;
inline constexpr int kBody25Joints = 25;
inline constexpr int kCoco18Joints = 18;

// One person's parts over a clip; each field is [frames, points, 3] or empty (none at all).
struct BodyParts {
  int64_t frames = 0;
  std::vector<float> head;        // [frames, 4, 3]
  std::vector<float> feet;        // [frames, 6, 3]
  std::vector<float> hand_left;   // [frames, 21, 3]
  std::vector<float> hand_right;  // [frames, 21, 3]
  std::vector<float> face;        // [frames, face_points, 3]
  int face_points = 0;            // 0, 68 or 70

  // No part at all (every field empty), or no point of any part found.
  bool empty() const;
};

// The head and feet that `layout`'s data [frames, JointCount(layout), 3] holds (table above),
// each empty when the layout has none, missing points (IsMissing) as (0, 0, 0); no hands or
// face (those come beside the body, not in it).
BodyParts PartsOfBody(KeypointLayout layout, int64_t frames, const float* data);

// BODY_25 [frames, 25, 3]: our 15 joints (`ours` [frames, 15, 3]) then the head and the feet of
// `parts` (missing (0, 0, 0) where it has none).
std::vector<float> AssembleBody25(int64_t frames, const float* ours, const BodyParts& parts);

// BODY_25 [frames, 25, 3] of any layout's data [frames, JointCount(layout), 3]: our 15 joints
// (ToTransmomo15, neck and mid-hip derived where the layout has none) then the head and feet
// that the layout holds (PartsOfBody), (0, 0, 0) where it has none; BODY_25 data comes out as
// it is, missing points as (0, 0, 0).
std::vector<float> ToBody25(KeypointLayout layout, int64_t frames, const float* data);

// COCO-18 joint i is BODY_25 joint kCoco18FromBody25[i]: BODY_25's 0-14 without the mid-hip
// (8), then the eyes and ears (15-18).
inline constexpr std::array<int, kCoco18Joints> kCoco18FromBody25 = {
    0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};

// OpenPose COCO-18 [frames, 18, 3] from BODY_25 [frames, 25, 3] (its joints 0-14 re-ordered
// without the mid-hip, then the eyes and ears); the feet are dropped.
std::vector<float> Body25ToCoco18(int64_t frames, const float* body25);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_BODY_PARTS_H_
