// Cleaning a detector's 2D keypoints before the network. Missing joints (absent, or confidence
// under a threshold) are filled in one of two ways: by linear interpolation over time (held
// constant before the first and after the last observation; Cleanup::kFillOnly), or by the
// robust front end of track_repair.h (left/right swaps undone, outliers dropped, gaps filled
// and each track smoothed as much as its noise calls for; Cleanup::kRobust). An optional
// Gaussian temporal smoothing (sigma 2 frames, as the paper's S1.1) follows, and neck and
// mid-hip are recomputed as midpoints. Every frame is kept.
#ifndef TRANSMOMO_MODEL_KEYPOINT_PREPARATION_H_
#define TRANSMOMO_MODEL_KEYPOINT_PREPARATION_H_

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "model/track_repair.h"

namespace transmomo {

// A 2D sequence of our 15 joints as a detector gives it.
struct Keypoints2d {
  int64_t frames = 0;
  std::vector<float> xy;          // [frames, 15, 2] pixels, x right, y down
  std::vector<float> confidence;  // [frames, 15] in [0, 1]; empty means every point is valid
};

struct PrepareOptions {
  float min_confidence = 0.05f;     // points under it are missing; (0, 0) points are missing too
  double smoothing_sigma = 0.0;     // frames; 0 = off, 2 = the paper's setting
  double min_valid_fraction = 0.0;  // reject when fewer frames than this have the whole torso
  // Input units (pixels): reject a body whose robust height (BodyHeight of the prepared joints:
  // nose-neck + spine + thigh + shin, 90th percentile over frames) is under this, i.e. whose
  // keypoints (nearly) all lie at one point, as a failed detection gives. Normalizing such a
  // body divides by almost zero. The server sets it from the frame size.
  double min_body_height = 1e-4;
  enum class Cleanup { kFillOnly, kRobust };
  Cleanup cleanup = Cleanup::kFillOnly;
  TrackRepairOptions repair;  // with kRobust
  // Reject a sequence in which fewer than this fraction of the 13 detected joints' (frame,
  // joint) points were seen: the rest would be invented motion (0 = off).
  double min_detected_fraction = 0.0;
  // After each track's own fill, a missing point in a frame where other joints were seen is
  // estimated again from them (seen_joint_fill.h).
  bool fill_from_seen_joints = false;
};

// What the service prepares a detector's clip with unless told otherwise: the robust front end
// (Cleanup::kRobust, adaptive smoothing), missing points refilled from the joints seen in their
// frames, and at least half of the points detected.
// min_body_height is the caller's (the server's comes from the frame size).
PrepareOptions ServingPrepareOptions();

struct PreparedKeypoints {
  torch::Tensor joints;       // [frames, 15, 2] pixels, complete, midpoints recomputed
  int64_t filled_points = 0;  // how many (frame, joint) points were filled in
  int64_t outliers_dropped = 0;
  int64_t swaps_undone = 0;
};

// The same as plain floats (no tensor operations: the server prepares every request with it).
struct PreparedKeypointRows {
  std::vector<float> xy;         // [frames, 15, 2] pixels, complete, midpoints recomputed
  int64_t filled_points = 0;     // how many (frame, joint) points were filled in
  int64_t outliers_dropped = 0;  // kRobust: detected points dropped as outliers (and refilled)
  int64_t swaps_undone = 0;      // kRobust: (frame, arms or legs) left/right exchanges undone
  // kRobust: per frame, the exchanges undone (track_repair.h's kArmsExchanged, kLegsExchanged),
  // for parts beside the 15 joints (hands, feet) to follow; empty otherwise.
  std::vector<uint8_t> exchanged;
};

// Fails (InvalidArgument, with the reason) on an empty sequence, a size mismatch, non-finite
// values, a joint never observed in any frame, too few frames with the whole torso
// (both shoulders and both hips), too few points seen (min_detected_fraction), or a body under
// min_body_height.
absl::StatusOr<PreparedKeypoints> PrepareKeypoints(const Keypoints2d& input,
                                                   const PrepareOptions& options = {});
// The same in plain loops; PrepareKeypoints is this plus one tensor copy. Takes `input` by
// value: a caller that moves it in lends its coordinates to the result without a copy.
absl::StatusOr<PreparedKeypointRows> PrepareKeypointRows(Keypoints2d input,
                                                         const PrepareOptions& options = {});

// Gaussian smoothing along time of [T, ...] with reflected edges (scipy's gaussian_filter1d
// with truncate 4): a (2 * ceil(4 sigma) + 1)-tap kernel.
torch::Tensor GaussianSmoothTime(const torch::Tensor& x, double sigma);
// The same on `frames` rows of `width` floats each, in place.
void GaussianSmoothRows(std::vector<float>* rows, int64_t frames, int64_t width, double sigma);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_KEYPOINT_PREPARATION_H_
