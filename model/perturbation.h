// The perturbations TransMoMo trains with, batched and differentiable in LibTorch:
// limb scaling (a global and 8 local factors, paper §3.1) and rotation about the body's
// vertical axis followed by orthographic projection (paper §3.2).
#ifndef TRANSMOMO_MODEL_PERTURBATION_H_
#define TRANSMOMO_MODEL_PERTURBATION_H_

#include <torch/torch.h>

#include "model/learning_space.h"

namespace transmomo {

// Per-limb factors [B, 14] from per-group factors [B, 8] (left and right share a group).
torch::Tensor GroupToLimbFactors(const torch::Tensor& group_factors);

// Draws limb factors [B, 14]: a global factor and 8 local group factors, each U(lo, hi)
// (reference: 0.5, 2), multiplied.
torch::Tensor SampleLimbFactors(int64_t batch, torch::Generator generator, double lo = 0.5,
                                double hi = 2.0);

// Scales every limb of joints [B, T, 15, D] by limb_factors [B, 14]: each limb keeps its
// direction, its length is multiplied, and the change is propagated from the root outward.
// The root (mid-hip) does not move.
torch::Tensor ScaleLimbs(const torch::Tensor& joints, const torch::Tensor& limb_factors);

// Rotates 3D joints [B, T, J, 3] (horizontal, depth, vertical) about the vertical axis by
// `yaw` [B] radians: h' = cos(a) h + sin(a) d, d' = -sin(a) h + cos(a) d. Seen from above
// with depth pointing away from the camera, a positive yaw turns the body clockwise.
torch::Tensor RotateYaw(const torch::Tensor& joints3d, const torch::Tensor& yaw);

// Orthographic projection: [..., 3] (horizontal, depth, vertical) -> [..., 2] (x, y).
torch::Tensor ProjectOrthographic(const torch::Tensor& joints3d);

// The training transformation R_k: decoder output [B, 45, T] in learning space, rotated by each
// of the K yaws [K] and projected, re-standardized as a 2D input: [B * K, 30, T], batch-major
// (the K views of sample b are rows b*K .. b*K+K-1). The body height stays 1 (no re-scaling).
torch::Tensor RotateAndProject(const torch::Tensor& x3d, const torch::Tensor& yaws,
                               const NormStats& stats);

// Drop-depth projection in learning space: [B, 45, T] -> [B, 30, T] (channels 3j and 3j+2),
// equivalent to RotateAndProject with a zero yaw when the statistics are (x, x, y).
torch::Tensor ProjectLearning(const torch::Tensor& x3d);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_PERTURBATION_H_
