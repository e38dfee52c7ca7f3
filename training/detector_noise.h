// A seeded model of what a per-frame 2D pose detector (OpenPose, DWPose) does to a clean clip,
// for the noisy benchmark protocols and for training on detector-like input. Faults, each
// scaled by `strength` (1 = a typical video detector, 0 = the clean clip with confidences):
//   confidence   per point, a slow per-joint process around a level per joint class (torso and
//                head high, elbows and knees lower, wrists and ankles lowest); every fault
//                below lowers it, so confidence says how much to trust a point;
//   jitter       white Gaussian per point and frame, std 0.5 % of the body height on the torso
//                and head, 0.65 % on elbows and knees, 0.9 % on wrists and ankles, larger where
//                the confidence is low (a still joint moves about 1 % of the body height from
//                frame to frame);
//   drift        a slow random offset per joint (time constant 1 s, std 0.3 % of the height)
//                and of the whole body (0.3 %);
//   dropouts     single missing points (2 % of points, 4 % on wrists and ankles) and bursts of
//                3-12 missing frames of one joint; a missing point is (0, 0) with confidence 0,
//                as OpenPose writes it;
//   outliers     a point thrown 8-35 % of the body height away for 1-2 frames, confidence
//                0.05-0.45 (0.6 % of points);
//   swaps        left and right arms, legs or both exchanged for 1-6 frames, more often the
//                more side-on the frame is (its shoulder and hip widths against its torso).
// Plain C++ (no LibTorch).
#ifndef TRANSMOMO_TRAINING_DETECTOR_NOISE_H_
#define TRANSMOMO_TRAINING_DETECTOR_NOISE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo {

struct DetectorNoiseOptions {
  double strength = 1.0;  // every fault's size and rate scaled by it; 0 = clean
  double fps = 30;        // the clip's rate (time constants and burst lengths are in seconds)
};

// What the noise did, for tests and reports.
struct DetectorNoiseReport {
  int64_t missing_points = 0;
  int64_t outlier_points = 0;
  int64_t swapped_frames = 0;  // frames with any swap
};

struct NoisyKeypoints {
  int64_t frames = 0;
  std::vector<float> xy;          // [frames, 15, 2] in the input's unit, (0, 0) where missing
  std::vector<float> confidence;  // [frames, 15] in [0, 1], 0 where missing
  DetectorNoiseReport report;
};

// Adds detector faults to clean joints [frames, 15, 2] (any unit, y down or up) of a body
// `height` tall in that unit (rest ankle to head, > 0). Deterministic in `seed`. Fails
// (InvalidArgument) on a size mismatch, a non-positive height or a negative strength.
absl::StatusOr<NoisyKeypoints> AddDetectorNoise(const std::vector<float>& xy, int64_t frames,
                                                double height, uint64_t seed,
                                                const DetectorNoiseOptions& options = {});

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_DETECTOR_NOISE_H_
