// The body parts beyond our 15 joints (formats/body_parts.h: eyes, ears, feet, hands, face)
// carried from a source onto a retargeted body. The network moves our 15 joints; every other
// point travels with the joint it hangs from, rigidly in 2D, frame by frame:
//   * each hand at the retargeted wrist (the hand's own wrist point lands on it), turned by the
//     change of its forearm's direction (elbow -> wrist), scaled to the target's hands: the
//     target's own hand size over the source's when the target's detection has hands, else the
//     retargeted forearm's length over the source's;
//   * each foot's toes and heel at the retargeted ankle, turned with the shin (knee -> ankle),
//     scaled by the shins' lengths;
//   * the eyes, ears and face at the retargeted nose, turned with the neck -> nose line and
//     scaled by the head (neck -> nose) lengths: the retargeted body's head is the target's.
// Lengths are robust over the clip (RobustLength: the 75th percentile, because foreshortening
// only shortens a segment in 2D), so a part keeps one size over the clip while it turns with its
// limb in every frame. Points the source lacks stay missing (0, 0, 0), never invented; present
// points keep the source's confidence.
//
// Units: the source's joints and parts in pixels of the source's frame, the retargeted joints
// and the result in pixels of the output frame; joints [frames, 15, 2], parts as BodyParts
// ([frames, points, 3]). Plain C++: no LibTorch, OpenCV or protobuf.
#ifndef TRANSMOMO_POSE_PART_TRANSFER_H_
#define TRANSMOMO_POSE_PART_TRANSFER_H_

#include <cstdint>
#include <vector>

#include "formats/body_parts.h"

namespace transmomo::pose {

// The 75th percentile of `lengths` (pixels), 0 for none.
float RobustLength(std::vector<float> lengths);

// A detection's hand size in its pixels: per frame and hand, the mean distance from the wrist
// (point 0) to the finger bases it has (5, 9, 13, 17), then RobustLength over both hands and
// all frames; 0 when no frame has a wrist and a finger base.
float HandSize(const formats::BodyParts& parts);

// What the transfer knows of the target beyond its retargeted joints.
struct TargetParts {
  float hand_size = 0;  // HandSize of the target's detection, output pixels; 0 = it has none
};

// `source` carried onto `retargeted` (both [frames, 15, 2], `source` the cleaned source joints
// the retarget was made from; see the header comment). The result has the same parts as
// `source` (a part the source has none of stays empty) and `frames` frames.
formats::BodyParts TransferParts(const formats::BodyParts& source, const float* source_joints,
                                 const float* retargeted, int64_t frames,
                                 const TargetParts& target);

}  // namespace transmomo::pose

#endif  // TRANSMOMO_POSE_PART_TRANSFER_H_
