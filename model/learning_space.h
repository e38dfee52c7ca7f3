// The "learning space": how a 2D keypoint sequence becomes what the network sees, and back.
//
// Forward (ToLearningSpace), for joints [B, T, 15, 2] (x right, y down; pixels or any unit):
//   1. scale: divide by the person's robust body height (RobustBodyHeight, same unit as input),
//      so the network sees bodies of height 1 whatever the camera distance (the reference divides
//      by the frame height instead, which fails on small or distant people);
//   2. localize: subtract the mid-hip from every joint, drop the mid-hip, append the root velocity
//      v_t = hip_t - hip_{t-1} (v_0 = 0) as a 15th "joint" (order 0..7, 9..14, velocity);
//   3. standardize per joint and coordinate with the model's statistics (NormStats);
//   4. flatten to channels [B, 30, T], channel = 2 * joint + coord.
// The inverse (FromLearningSpace2d / 3d) de-standardizes, integrates the velocity from the first
// hip position `start` and multiplies by the scale, exactly undoing the forward pass.
//
// The 3D decoder output [B, 45, T] is 15 x (horizontal, depth, vertical); it is de-standardized
// with the statistics expanded as (x, x, y) (depth reuses the horizontal statistics), as the
// reference does.
#ifndef TRANSMOMO_MODEL_LEARNING_SPACE_H_
#define TRANSMOMO_MODEL_LEARNING_SPACE_H_

#include <torch/torch.h>

namespace transmomo {

// Per-joint, per-coordinate statistics of the localized learning space, [15, 2] each
// (row 14 = root velocity). Part of the model: saved in the weights file.
struct NormStats {
  torch::Tensor mean;  // [15, 2]
  torch::Tensor std;   // [15, 2], strictly positive

  static NormStats Identity();
  // 3D versions expanded as (x, x, y): [15, 3].
  torch::Tensor Mean3d() const;
  torch::Tensor Std3d() const;
};

// Placement (placement.h) of a batch, as tensors: what FromLearningSpace needs to go back.
struct PlacementTensors {
  torch::Tensor scale;  // [B]     body height, in input units (pixels)
  torch::Tensor start;  // [B, 2]  mid-hip position of the first frame, in input units
};

// Robust body height of each sequence, [B, T, 15, 2] -> [B]: the sum of the 90th-percentile
// (over frames) lengths of the nose-neck, spine (mid-hip to neck), thigh and shin limbs (left and
// right averaged). These limbs are near vertical in most poses, so the value barely changes with
// the camera's yaw. Neck and mid-hip must already be midpoints (RecomputeMidpoints).
torch::Tensor RobustBodyHeight(const torch::Tensor& joints);

// Hip-relative joints with the velocity as joint 14: [B, T, 15, D] -> [B, T, 15, D], in the
// input's units. The inverse is Globalize.
torch::Tensor Localize(const torch::Tensor& joints);
// Inverse of Localize: integrates the velocity from `start` [B, D] (first-frame hip).
torch::Tensor Globalize(const torch::Tensor& local, const torch::Tensor& start);

// Standardize + flatten: localized [B, T, 15, 2] (in body heights) -> [B, 30, T].
torch::Tensor Standardize(const torch::Tensor& local, const NormStats& stats);
// Inverse of Standardize: [B, 30, T] -> localized [B, T, 15, 2].
torch::Tensor Destandardize2d(const torch::Tensor& x, const NormStats& stats);
// [B, 45, T] -> localized [B, T, 15, 3] (horizontal, depth, vertical).
torch::Tensor Destandardize3d(const torch::Tensor& x, const NormStats& stats);

// Full forward pass: joints [B, T, 15, 2] in input units (midpoints recomputed) -> [B, 30, T].
// `placement` (optional) receives the scale and first-frame hip.
torch::Tensor ToLearningSpace(const torch::Tensor& joints, const NormStats& stats,
                              PlacementTensors* placement = nullptr);
// Same with a given scale [B] (e.g. the target's), instead of the sequence's own.
torch::Tensor ToLearningSpaceWithScale(const torch::Tensor& joints, const torch::Tensor& scale,
                                       const NormStats& stats,
                                       PlacementTensors* placement = nullptr);

// Inverse passes back to input units: [B, 30, T] -> [B, T, 15, 2]; [B, 45, T] -> [B, T, 15, 3]
// (horizontal, depth, vertical; `start` [B, 2] is (horizontal, vertical), depth starts at 0).
torch::Tensor FromLearningSpace2d(const torch::Tensor& x, const NormStats& stats,
                                  const PlacementTensors& placement);
torch::Tensor FromLearningSpace3d(const torch::Tensor& x, const NormStats& stats,
                                  const PlacementTensors& placement);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_LEARNING_SPACE_H_
