// motion_clip.h: a skeleton plus per-frame local joint transforms, and the
// forward kinematics (FK) that turns them into world joint positions.
//
// Every reader (BVH, ASF/AMC) produces a MotionClip. Local transform of joint j
// at frame f: world_j = world_parent * [R(f, j) | T(f, j)], i.e.
//   global_rotation_j = global_rotation_parent * R(f, j)
//   position_j        = position_parent + global_rotation_parent * T(f, j)
// T(f, j) equals the joint's rest offset unless the format animates it (BVH
// position channels). Lengths are in FILE units (convert with
// info.meters_per_unit); frame times in seconds. To play "the same motion on
// another body", scale T for chosen joints (ScaleJointTranslations, or
// ScaleBoneChains in bone_chains.h) and rerun FK: rotations and the root
// translation are untouched.
#ifndef TRANSMOMO_MOCAP_MOTION_CLIP_H_
#define TRANSMOMO_MOCAP_MOTION_CLIP_H_

#include <string>
#include <vector>

#include "mocap/math3d.h"
#include "mocap/skeleton.h"

namespace transmomo::mocap {

// Where a clip came from and how to read its numbers. Filled by the readers
// (format fields) and completed by LoadMotionClip (dataset rules).
struct ClipInfo {
  std::string source_path;         // file the motion was read from (.bvh or .amc)
  std::string name;                // file stem, e.g. "07_01" or "dataset-1_walk_normal_001"
  std::string family;              // skeleton family, see source_rules.h (e.g. "cmu_daz")
  std::string performer;           // e.g. "cmu/07", "bandai/happy", "xia"
  double meters_per_unit = 1.0;    // multiply file lengths by this to get metres
  double file_frame_time_s = 0;    // frame time written in the file (s)
  int dropped_leading_frames = 0;  // frames removed from the start (T-pose rule)
  int up_axis = 1;                 // detected up axis of the file: 0 X, 1 Y, 2 Z
  int up_sign = 1;                 // +1 or -1 (the up direction is up_sign * axis)
};

struct MotionClip {
  Skeleton skeleton;
  int num_frames = 0;
  double frame_time_s = 0.0;  // seconds between consecutive frames (after fps rules)
  // Indexed [frame * num_joints + joint]; size num_frames * num_joints.
  std::vector<Mat3> rotations;     // local rotation, relative to the parent
  std::vector<Vec3> translations;  // local translation (file units), parent frame
  ClipInfo info;

  int num_joints() const { return skeleton.num_joints(); }
  double fps() const { return frame_time_s > 0 ? 1.0 / frame_time_s : 0.0; }
  const Mat3& rotation(int frame, int joint) const {
    return rotations[static_cast<size_t>(frame) * num_joints() + joint];
  }
  const Vec3& translation(int frame, int joint) const {
    return translations[static_cast<size_t>(frame) * num_joints() + joint];
  }
};

// World positions (file units) of all joints at `frame`; `out` is resized to
// num_joints. Requires 0 <= frame < num_frames.
void ComputeGlobalPositions(const MotionClip& clip, int frame, std::vector<Vec3>* out);
std::vector<Vec3> ComputeGlobalPositions(const MotionClip& clip, int frame);

// Multiplies the rest offset AND every frame's local translation of `joint` by
// `factor` (the bone from joint's parent to joint gets `factor` times longer,
// same direction). Scaling the root joint (index 0) is ignored so the root
// trajectory is kept.
void ScaleJointTranslations(int joint, double factor, MotionClip* clip);

// Removes the first `count` frames (clamped to num_frames).
void DropLeadingFrames(int count, MotionClip* clip);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_MOTION_CLIP_H_
