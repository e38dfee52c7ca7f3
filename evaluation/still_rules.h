// The pose-alignment rules of pose-guided video pipelines, which retarget a driving clip onto
// the body in one reference image, re-implemented from their published code on our 15 joints
// (../shared/notes/pose-pipelines.md §5; eyes, ears, hands and feet are not among our joints):
//   MusePose (TMElyralab/MusePose, pose_align.py, align_img): per-part ratios |R| / |F| of the
//     reference still R against one calibration frame F of the source (its --align_frame, 0 by
//     default): neck (nose-neck), shoulders (the shoulder-to-shoulder width), upper arms and
//     forearms (left and right ratios averaged), body length (neck to the hips' midpoint),
//     thighs, shins. Every frame: the nose and shoulders scaled about the neck, each arm and leg
//     rebuilt from its new parent with its original direction and the ratio, the hips (and our
//     mid-hip) scaled about the neck by the body-length ratio; the neck is never moved.
//   UniAnimate (ali-vilab/UniAnimate, run_align_pose.py): a global anisotropic scale
//     x = (R.LShoulder.x - R.RShoulder.x) / (F.LShoulder.x - F.RShoulder.x) (signed) and
//     y = the shoulder-midpoint-to-hip-midpoint height ratio, applied to every point of every
//     frame, then per-segment stretches r = |R segment| / |F' segment| (F' = F after the global
//     scale) of the neck-nose, neck-shoulder, arm, forearm, thigh and shin segments, each moving
//     its subtree by (child - parent)(r - 1) of the current frame; hips only get the global scale.
// Ratios that are not finite (a zero-length segment in F) become 1 (MusePose's NaN rule; the
// published UniAnimate code has no guard and would return NaN).
// Shapes: source [T, 15, 2], still [15, 2], one unit (metres or pixels, both axes alike); the
// result [T, 15, 2] in that unit, its neck path the source's (the pipelines' global offset only
// moves the whole clip, which a hip-aligned error ignores).
#ifndef TRANSMOMO_EVALUATION_STILL_RULES_H_
#define TRANSMOMO_EVALUATION_STILL_RULES_H_

#include <torch/torch.h>

namespace transmomo {

torch::Tensor MusePoseAlign(const torch::Tensor& source, const torch::Tensor& still,
                            int64_t calibration_frame = 0);
torch::Tensor UniAnimateAlign(const torch::Tensor& source, const torch::Tensor& still,
                              int64_t calibration_frame = 0);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_STILL_RULES_H_
