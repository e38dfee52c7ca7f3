// MusePose's pose alignment (TMElyralab/MusePose, pose_align.py, align_img), the per-limb rule
// that pose-guided video pipelines use to put a dance on the body of one reference image,
// re-implemented on our 15 joints and the parts beside them (../shared/notes/pose-pipelines.md
// §5.1). Ratios |R| / |F| of the reference still R against one calibration frame F of the
// source: neck (nose-neck), face (ear to ear), shoulders (shoulder width), upper arms and
// forearms (left and right averaged), hands (the mean of the 10 wrist-to-finger-base ratios of
// both hands, averaged with the two arm ratios; the arm ratios alone without usable hands),
// body length (neck to the hips' midpoint), thighs, shins; a ratio that is not finite is 1.
// Every frame: the nose and shoulders scaled about the neck; the eyes and ears kept at their
// offsets from the new nose, scaled by the face ratio; each arm and leg rebuilt from its new
// parent with its own direction and the ratio; each hand kept at its offset from the new
// wrist, scaled by the hand ratio; the hips (and our mid-hip) scaled about the neck by the
// body length. The neck never moves and the face's 68 points are not aligned (MusePose moves
// them only by its global offset). MusePose's DWPose input has no feet: here toes and heels
// keep their offsets from the new ankle, scaled by the shin ratio.
// Units: one unit for both axes (MusePose works in image heights: pixels / frame height, which
// the caller applies), source joints [T, 15, 2], still joints [15, 2]; parts as
// formats::BodyParts ([frames, points, 3]; the still's of one frame). Missing points stay so.
// Plain C++: no LibTorch, OpenCV or protobuf.
#ifndef TRANSMOMO_POSE_MUSEPOSE_RULE_H_
#define TRANSMOMO_POSE_MUSEPOSE_RULE_H_

#include <cstdint>
#include <vector>

#include "formats/body_parts.h"

namespace transmomo::pose {

struct AlignedPose {
  std::vector<float> joints;  // [frames, 15, 2]
  formats::BodyParts parts;   // the source's parts, aligned
};

// `source_parts` and `still_parts` may have no parts at all (then only the joints are
// aligned, and the hand ratio is the arms'). calibration_frame is clamped to the clip.
AlignedPose MusePoseAlign(const float* source, int64_t frames,
                          const formats::BodyParts& source_parts, const float* still,
                          const formats::BodyParts& still_parts, int64_t calibration_frame = 0);

}  // namespace transmomo::pose

#endif  // TRANSMOMO_POSE_MUSEPOSE_RULE_H_
