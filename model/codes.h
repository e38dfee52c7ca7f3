// The model's codes and decoded sequences as plain C++ values (no LibTorch): what an encode
// gives (the motion, body and view codes, the placement, the body's limb lengths and lift
// geometry), what a decode gives, and code blending on them. The inference entry
// (model/inference.h), the server, its stores and the proto conversion carry these types.
#ifndef TRANSMOMO_MODEL_CODES_H_
#define TRANSMOMO_MODEL_CODES_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "model/code_blending.h"
#include "model/code_sizes.h"
#include "model/placement.h"

namespace transmomo {

struct MotionCode {
  int64_t frames = 0;         // frames it decodes to
  int64_t length = 0;         // L steps, one per kTemporalDownsampling padded frames
  std::vector<float> values;  // [L, 128], time-major
};

// What a lifted-3D retarget needs of a body: limb lengths in the source's view and when the
// view turns, and the body's mean facing (model/lifting.h).
struct LiftGeometry {
  std::vector<float> lengths;        // [8] body heights; empty unless computed
  std::vector<float> depth_lengths;  // [8] body heights
  float facing = 0;                  // radians (lifting.h MeanFacing)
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
// kNumLimbGroups + kNumLimbGroups, or a value that is not finite.
inline std::string LiftGeometryProblem(const LiftGeometry& lift) {
  if (lift.empty() && lift.depth_lengths.empty()) return "";
  const size_t n = kNumLimbGroups;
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
  // hands carried onto it are scaled to; 0 when its detection had no hands. Set by the
  // caller: the network sees no hands.
  float hand_size = 0;
};

// `codes` with its motion, body and view codes moved toward those of `with` by `weights`
// (code_blending.h); a part that `with` lacks stays as it is.
inline Codes BlendedCodes(Codes codes, const Codes& with, const CodeWeights& weights) {
  codes.motion.values = BlendCodes(codes.motion.values, with.motion.values, weights.motion);
  codes.body = BlendCodes(codes.body, with.body, weights.body);
  codes.view = BlendCodes(codes.view, with.view, weights.view);
  return codes;
}

// A decoded sequence in pixels of its frame.
struct Decoded {
  int64_t frames = 0;
  std::vector<float> joints3d;  // [frames, 15, 3]: (x right, depth, y down)
  std::vector<float> joints2d;  // [frames, 15, 2]: projection at the requested yaw
};

// Whether every number of `codes` (codes, placement, lengths, facing) is finite.
inline bool AllFinite(const Codes& codes) {
  return AllFinite(codes.motion.values) && AllFinite(codes.body) && AllFinite(codes.view) &&
         AllFinite(codes.limb_lengths) && AllFinite(codes.lift.lengths) &&
         AllFinite(codes.lift.depth_lengths) && std::isfinite(codes.lift.facing) &&
         std::isfinite(codes.placement.scale) && std::isfinite(codes.placement.start_x) &&
         std::isfinite(codes.placement.start_y);
}
inline bool AllFinite(const Decoded& d) { return AllFinite(d.joints2d) && AllFinite(d.joints3d); }

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_CODES_H_
