// The service's plain (no LibTorch, no protobuf) value types at the model boundary: how a clip
// is cleaned and the clip cleaned (a formats::KeypointClip, the one pose type of the project,
// and what the cleaning made of it); the codes and results are the model's (model/codes.h).
#ifndef TRANSMOMO_SERVER_TYPES_CLIP_H_
#define TRANSMOMO_SERVER_TYPES_CLIP_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "formats/keypoint_clip.h"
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

// A clip cleaned for the model: the pose as it came and what the cleaning made of it.
struct PreparedClip {
  // The clip as sent or read (its layout, frame, rate and whole-body parts), not cleaned.
  formats::KeypointClip pose;
  std::vector<float> xy;  // [pose.frames, 15, 2] pixels: our 15 joints cleaned, every point filled
  CleaningReport cleaning;
  // Per frame, the left/right exchanges the cleaning undid (model/track_repair.h kArmsExchanged,
  // kLegsExchanged), or empty.
  std::vector<uint8_t> exchanged;

  int64_t frames() const { return pose.frames; }
  // The cleaned joints as the model takes them (valid while this clip lives).
  PoseRows rows() const { return {pose.frames, xy.data(), pose.fps, pose.width, pose.height}; }
  // The pose's eyes, ears, feet, hands and face (formats/body_parts.h), pixels; the hands and
  // feet exchanged where the cleaning undid a swap, so that they stay with their wrists and
  // ankles. Every part empty when the pose has none.
  formats::BodyParts parts() const;
};

// The codes, the decoded sequences and the retarget spec are the model's plain types
// (model/codes.h, model/inference.h): transmomo::Codes, transmomo::Decoded, ...

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_CLIP_H_
