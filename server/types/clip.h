// The service's plain (no LibTorch, no protobuf) value types at the model boundary:
// a 15-joint keypoint clip, codes, placement, decoded sequences.
#ifndef TRANSMOMO_SERVER_TYPES_CLIP_H_
#define TRANSMOMO_SERVER_TYPES_CLIP_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "model/code_sizes.h"
#include "model/codes.h"
#include "model/inference.h"
#include "model/skeleton.h"

namespace transmomo::server {

// The model's sizes (model/skeleton.h, model/code_sizes.h: plain headers, no LibTorch).
inline constexpr int kJoints = kNumJoints;  // our joints: the first 15 of OpenPose BODY_25
inline constexpr int kMotionChannels = kMotionCodeChannels;
inline constexpr int kBodyChannels = kBodyCodeChannels;
inline constexpr int kViewChannels = kViewCodeChannels;
inline constexpr int kLimbGroups = kNumLimbGroups;  // limb-length groups

// A 2D sequence of our 15 joints in pixels of a width x height frame (x right, y down).
struct Clip {
  int64_t frames = 0;
  std::vector<float> xy;          // [frames, 15, 2] pixels
  std::vector<float> confidence;  // [frames, 15] in [0, 1]
  int width = 0, height = 0;      // frame, pixels
  double fps = 0;
  // Eyes, ears, feet, hands and face beside the 15 joints (formats/body_parts.h), pixels of the
  // same frame; every part empty when the sequence has none.
  formats::BodyParts parts;
};

// How a clip is cleaned (transmomo.v1.Smoothing, model/keypoint_preparation.h): the robust
// front end, the points as detected (gaps filled linearly), or the front end's repairs and a
// Gaussian of `sigma` frames.
struct Cleaning {
  enum class Mode { kRobust, kOff, kGaussian };
  Mode mode = Mode::kRobust;
  double sigma = 0;  // frames, for kGaussian
};

// What the cleaning did to one clip.
struct CleaningReport {
  Cleaning cleaning;
  int64_t filled_points = 0;     // (frame, joint) points missing, filled in
  int64_t outliers_dropped = 0;  // detected points dropped as outliers (and filled in)
  int64_t swaps_undone = 0;      // (frame, arms or legs) left/right exchanges undone
};

// Cleaned keypoints: complete (missing points filled), neck / mid-hip recomputed.
struct PreparedClip {
  int64_t frames = 0;
  std::vector<float> xy;  // [frames, 15, 2] pixels
  CleaningReport cleaning;
  int width = 0, height = 0;
  double fps = 0;
  formats::BodyParts parts;  // the clip's, as they came (not cleaned)

  // The cleaned joints as the model takes them (valid while this clip lives).
  PoseRows rows() const { return {frames, xy.data(), fps, width, height}; }
};

// The codes, the decoded sequences and the retarget spec are the model's plain types
// (model/codes.h, model/inference.h): transmomo::Codes, transmomo::Decoded, ...

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_CLIP_H_
