// The service's plain (no LibTorch, no protobuf) value types at the model boundary:
// a 15-joint keypoint clip, codes, placement, decoded sequences.
#ifndef TRANSMOMO_SERVER_TYPES_CLIP_H_
#define TRANSMOMO_SERVER_TYPES_CLIP_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "model/code_blending.h"
#include "model/code_sizes.h"
#include "model/placement.h"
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
};

// Placement: the model's one type (model/placement.h), transmomo::Placement.

struct MotionCode {
  int64_t frames = 0;         // frames it decodes to
  int64_t length = 0;         // L steps (one per 8 padded frames)
  std::vector<float> values;  // [L, 128], time-major
};

// What a lifted-3D retarget needs of a body (model/retargeter.h, EncodedSequence::lift): limb
// lengths in the source's view and when the view turns, and the body's mean facing.
struct LiftGeometry {
  std::vector<float> lengths;        // [8] body heights; empty unless computed
  std::vector<float> depth_lengths;  // [8] body heights
  float facing = 0;                  // radians (model/lifting.h MeanFacing)
  bool empty() const { return lengths.empty(); }
  bool operator==(const LiftGeometry& o) const {
    return lengths == o.lengths && depth_lengths == o.depth_lengths && facing == o.facing;
  }
};

// Whether every value is finite (no NaN, no infinity).
inline bool AllFinite(const std::vector<float>& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// What is wrong with `lift` for storing or using it, "" when nothing: lengths other than none or
// kLimbGroups + kLimbGroups, or a value that is not finite.
inline std::string LiftGeometryProblem(const LiftGeometry& lift) {
  if (lift.empty() && lift.depth_lengths.empty()) return "";
  const size_t n = kLimbGroups;
  if (lift.lengths.size() != n || lift.depth_lengths.size() != n) {
    return "its lift lengths have " + std::to_string(lift.lengths.size()) + " and " +
           std::to_string(lift.depth_lengths.size()) + " values, expected " + std::to_string(n) +
           " each or none";
  }
  const bool finite =
      std::isfinite(lift.facing) && AllFinite(lift.lengths) && AllFinite(lift.depth_lengths);
  return finite ? "" : "its lift geometry is not finite";
}

// Codes and the frame they refer to; any part may come from a different sequence.
struct Codes {
  MotionCode motion;        // empty for structure-only encodes (actor profiles)
  std::vector<float> body;  // [256]
  std::vector<float> view;  // [8]
  Placement placement;
  int width = 0, height = 0;  // frame of the placement, pixels
  double fps = 0;
  // The body's 3D limb lengths as the network decodes them, one per limb group of
  // model/skeleton.h (left and right averaged), in body heights (pixels / placement.scale).
  std::vector<float> limb_lengths;  // [8] body heights; empty unless computed
  LiftGeometry lift;                // computed with limb_lengths
  // The body's hand size in pixels of its frame (pose/part_transfer.h HandSize), what the
  // hands carried onto it are scaled to; 0 when its detection had no hands.
  float hand_size = 0;
};

// `codes` with its motion, body and view codes moved toward those of `with` by `weights`
// (model/code_blending.h); a part that `with` lacks stays as it is.
inline Codes BlendedCodes(Codes codes, const Codes& with, const CodeWeights& weights) {
  codes.motion.values = BlendCodes(codes.motion.values, with.motion.values, weights.motion);
  codes.body = BlendCodes(codes.body, with.body, weights.body);
  codes.view = BlendCodes(codes.view, with.view, weights.view);
  return codes;
}

// A decoded sequence in pixels of its frame.
struct Decoded {
  int64_t frames = 0;
  std::vector<float> joints3d;  // [frames, 15, 3]: (x right, depth, y down), unrotated
  std::vector<float> joints2d;  // [frames, 15, 2]: projection at the requested yaw
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_CLIP_H_
