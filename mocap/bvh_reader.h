// bvh_reader.h: strict Biovision BVH parser and conversion to a MotionClip.
//
// Supported: one ROOT hierarchy of JOINTs and End Sites; OFFSET (file units);
// CHANNELS with any subset of the 6 channels in any order on ANY joint (root or
// not, e.g. Bandai Namco writes 6 channels everywhere); joint names containing
// spaces ("Bip01 L Thigh"); MOTION with "Frames:" and "Frame Time:" (seconds).
// Errors (absl::InvalidArgumentError) name the file, the 1-based line and what
// was expected; every frame row must hold exactly the declared number of
// finite values, and the row count must equal "Frames:".
//
// Rotation convention (BvhToMotionClip): rotation channels are in DEGREES and
// the local rotation is the product of the per-axis rotations in the order the
// channels are listed, e.g. "Zrotation Xrotation Yrotation" gives
// R = Rz * Rx * Ry (intrinsic rotations; column vectors).
// Position channels: see PositionChannelMode.
#ifndef TRANSMOMO_MOCAP_BVH_READER_H_
#define TRANSMOMO_MOCAP_BVH_READER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "mocap/math3d.h"
#include "mocap/motion_clip.h"

namespace transmomo::mocap {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhJoint {
  std::string name;                  // End Sites are named "<parent>_End"
  int parent = -1;                   // index into BvhData::joints, -1 for ROOT
  Vec3 offset;                       // OFFSET, file units
  std::vector<BvhChannel> channels;  // in file order
  int first_channel = 0;             // column of channels[0] within a frame row
  bool is_end_site = false;
};

struct BvhData {
  std::vector<BvhJoint> joints;  // file order: parents precede children
  int num_channels = 0;          // values per frame row
  int num_frames = 0;
  double frame_time_s = 0.0;  // "Frame Time:", seconds
  // Raw channel values, [frame * num_channels + column]: positions in file
  // units, rotations in degrees.
  std::vector<double> values;
};

// `source_name` only labels error messages (usually the path).
absl::StatusOr<BvhData> ParseBvh(absl::string_view text, absl::string_view source_name = "<bvh>");
absl::StatusOr<BvhData> ReadBvhFile(const std::string& path);

// How a joint's position channels combine with its OFFSET to give the local
// translation. Only axes that have a position channel are affected; the other
// axes always keep the OFFSET component.
enum class PositionChannelMode {
  // translation = channel value (the usual reading, e.g. Blender's importer;
  // Bandai Namco writes offset-including values on all 22 joints).
  kReplaceOffset,
  // translation = OFFSET + channel value (iClone / Character Creator exports
  // write the root as a delta from its OFFSET of ~105 cm).
  kAddToOffset,
  // One decision per file. If non-root joints have position channels, each
  // votes "replace" when its mean channel vector, projected on its OFFSET,
  // exceeds half the OFFSET length (the values already contain the offset),
  // else "add"; the majority wins (Bandai Namco: all 21 vote replace, even
  // though its Hips OFFSET holds an arbitrary start position such as
  // z = -452). Otherwise the root decides on its axis with the largest OFFSET
  // component (usually the rest height): replace if the channel's mean
  // exceeds half of it (CC root: mean ~-2 vs OFFSET 105 -> add). Gives
  // constant bone lengths and grounded feet on every file of shared/data/mocap.
  kAuto,
};

absl::StatusOr<MotionClip> BvhToMotionClip(const BvhData& bvh,
                                           PositionChannelMode mode = PositionChannelMode::kAuto);

// Channel name as written in files ("Xrotation", ...).
absl::string_view BvhChannelName(BvhChannel channel);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_BVH_READER_H_
