// The robust front end between a pose detector and the network: repairs what a per-frame
// detector does to a clip (detector-noise faults: shake, dropouts, outliers, left/right
// swaps) on our 15 joints, in plain loops (no LibTorch). In order:
//   1. swaps: for the arms and for the legs, every frame's left/right assignment is chosen by
//      dynamic programming over the whole clip so that the joints' accelerations are smallest,
//      with a cost per change of assignment and per exchanged frame (the detector is right
//      most of the time); crossings stay crossings, since a bounce accelerates more;
//   2. outliers: a point far from the light fit (lambda 2) of its joint's track (more than 4.5
//      robust deviations of that joint and more than 30 % of the torso length: a point that
//      jumps and comes back) is dropped;
//   3. gaps and smoothing: each joint's track (x and y) is the weighted Whittaker smoother of
//      its kept points (whittaker.h: least squares to the points, weighted by confidence
//      squared, plus lambda times the squared second differences), which also interpolates the
//      gaps; points before a joint's first or after its last kept point hold its value. Lambda
//      is set per frame to the Wiener ratio of the track's noise variance (from its fourth
//      differences) to the variance of its motion's second differences there (their local mean
//      square in the light fit of step 2, less the noise that passes that fit): a clean track
//      stays (nearly) as it is, a shaky one is calmed as much as its noise calls for, more
//      where the joint is still than where it moves fast.
// Neck and mid-hip are not repaired (PrepareKeypoints recomputes them as midpoints).
#ifndef TRANSMOMO_MODEL_TRACK_REPAIR_H_
#define TRANSMOMO_MODEL_TRACK_REPAIR_H_

#include <cstdint>
#include <vector>

#include "model/whittaker.h"

namespace transmomo {

struct TrackRepairOptions {
  bool undo_swaps = true;
  bool drop_outliers = true;
  // The smoother: < 0 adaptive (lambda from each track's noise, the default), 0 gaps filled
  // and points kept as they are, > 0 this lambda for every track.
  double lambda = -1;
  // Multiplies the adaptive lambdas (the Wiener ratios); chosen on the ground-truth benchmark
  // with detector noise (transmomo-eval --input_noise detector --cleanup_gain).
  double adaptive_gain = 0.5;
};

struct TrackRepairReport {
  int64_t filled_points = 0;     // missing (frame, joint) points filled in
  int64_t outliers_dropped = 0;  // detected points dropped as outliers (and filled in)
  int64_t swaps_undone = 0;      // (frame, arms or legs) left/right exchanges undone
  // Per frame, which exchanges were undone: bit kArmsExchanged, bit kLegsExchanged.
  std::vector<uint8_t> exchanged;
  // [frames, 15]: nonzero where a detected point was kept (after the swaps undone, outliers
  // dropped), i.e. not filled in; neck and mid-hip as given.
  std::vector<char> kept;
};
inline constexpr uint8_t kArmsExchanged = 1;  // shoulders, elbows and wrists
inline constexpr uint8_t kLegsExchanged = 2;  // hips, knees and ankles

// xy: [frames, 15, 2] pixels, rewritten in place: complete for the 13 joints other than neck
// and mid-hip. valid: [frames, 15], nonzero where the detector saw the point. weight: [frames,
// 15] the points' confidences in (0, 1] (empty: all 1). Every one of the 13 joints must be
// valid in at least one frame (PrepareKeypointRows checks it first).
TrackRepairReport RepairTracks(std::vector<float>* xy, const std::vector<char>& valid,
                               const std::vector<float>& weight, int64_t frames,
                               const TrackRepairOptions& options = {});

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_TRACK_REPAIR_H_
