// Lifting a sequence's own 2D keypoints to 3D with the network's depth, and retargeting on the
// lifted skeleton: the 2D stays exactly the detector's (the network's reconstruction of it is
// off by about 0.0006 body heights squared), the network supplies what 2D lacks, the depth of
// every limb and so its true length and the body's facing.
//
// Shapes and units: joints2d [T, 15, 2] (x right, y down) and the network's reconstruction
// recon3d [T, 15, 3] (x right, depth, y down) of the same sequence, in one unit (pixels, or body
// heights); group lengths [8] in that unit (skeleton.h's limb-group order).
//
// LibTorch tensors at the boundary, plain loops inside (a few microseconds at T = 64), no
// network calls: Retargeter (retargeter.h) decodes the reconstructions and calls these.
#ifndef TRANSMOMO_MODEL_LIFTING_H_
#define TRANSMOMO_MODEL_LIFTING_H_

#include <torch/torch.h>

namespace transmomo {

// A sequence's 3D limb-group lengths [8], three estimates from one pass.
struct GroupLengthEstimates {
  // Median over frames of the reconstruction's 3D limb lengths, left and right averaged
  // (MedianGroupLengths of recon3d, retargeter.h).
  torch::Tensor decoded;
  // Median over frames of sqrt(|2D limb|^2 + depth^2): the exact 2D limb with the depth
  // difference of the reconstruction's limb; left and right averaged.
  torch::Tensor fused;
  // `fused`, raised to at least the 90th percentile over frames of the 2D length (a 3D limb is
  // never shorter than its projection), left and right by maximum of that floor.
  torch::Tensor floored;
};

// The estimates of one sequence; frames beyond the shorter of the two inputs are not used.
GroupLengthEstimates EstimateGroupLengths(const torch::Tensor& joints2d,
                                          const torch::Tensor& recon3d);

// The sequence in 3D [T, 15, 3] (x, depth, y): x and y exactly joints2d; the depth of each limb
// from the root outward, depth(child) = depth(parent) + sign(reconstruction's limb depth) *
// sqrt(max(0, L^2 - |2D limb|^2)) with L the limb's group length, so that every limb is
// `group_lengths` long where its projection allows (longer projections keep depth 0). The
// mid-hip has depth 0.
torch::Tensor LiftRigid(const torch::Tensor& joints2d, const torch::Tensor& recon3d,
                        const torch::Tensor& group_lengths);

// joints3d [T, 15, 3] (x, depth, y) with each joint's depth smoothed over time (the Whittaker
// smoother of track_repair.h with this lambda; x and y kept). A lift's depth comes from a 2D
// length near the limb's full length (where the square root amplifies any shake of the 2D)
// and from the network's per-frame depth sign; people do not move in depth frame by frame.
// With `only_joint` >= 0 only that joint's depth is smoothed.
torch::Tensor SmoothDepth(const torch::Tensor& joints3d, double lambda, int only_joint = -1);

// The mean facing of a 3D sequence [T, 15, 3] (x, depth, y), radians: the angle atan2(depth, x)
// of its time-mean right-pointing axis ((RShoulder - LShoulder) + (RHip - LHip)) / 2. Turning
// the body by yaw a (perturbation.h's RotateYaw) changes it by -a.
double MeanFacing(const torch::Tensor& joints3d);

// The yaw that turns a body of facing `from` to facing `to`, wrapped to (-pi, pi].
double YawBetweenFacings(double from, double to);

// The mid-hip's path [T, 3] (x, depth, y) for RetargetLifted: x and y of joints2d's mid-hip,
// the depth of recon3d's, relative to frame 0 and multiplied by `scale` (a change of units).
torch::Tensor HipPath(const torch::Tensor& joints2d, const torch::Tensor& recon3d, float scale);

// How RetargetLifted changes each limb of the lifted skeleton.
enum class LimbChange {
  kSetLength,  // every limb of group g gets length lengths[g] (its direction kept)
  kScale,      // every limb of group g is multiplied by lengths[g]
};

// The lifted skeleton lifted3d [T, 15, 3] with its limbs changed by `lengths` [8] (LimbChange),
// each frame's body about its mid-hip moved along `hip_path` [T, 3] (x, depth, y; the path's
// offset from the body's first-frame mid-hip), turned about the vertical axis through the first
// frame's mid-hip by `yaw` (RotateYaw's convention) and placed with that mid-hip at `start`
// (x, depth, y). joints3d [T, 15, 3] and its orthographic projection joints2d [T, 15, 2].
void RetargetLifted(const torch::Tensor& lifted3d, const torch::Tensor& lengths, LimbChange change,
                    const torch::Tensor& hip_path, double yaw, const float start[3],
                    torch::Tensor* joints3d, torch::Tensor* joints2d);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_LIFTING_H_
