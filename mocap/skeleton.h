// skeleton.h: the joint hierarchy shared by every mocap format (BVH, ASF/AMC).
//
// A Skeleton is a list of joints in which every parent precedes its children
// (index 0 is the root). Each joint stores its rest OFFSET: the translation
// from its parent's origin to its own origin, expressed in the parent's local
// frame, in the FILE'S length units (no conversion here; see
// ClipInfo::meters_per_unit). BVH "End Site" entries are kept as leaf joints
// named "<parent>_End" with is_end_site = true (they carry no channels).
#ifndef TRANSMOMO_MOCAP_SKELETON_H_
#define TRANSMOMO_MOCAP_SKELETON_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "mocap/math3d.h"

namespace transmomo::mocap {

struct Joint {
  std::string name;
  int parent = -1;  // index into Skeleton::joints; -1 for the root only
  Vec3 offset;      // rest translation from the parent, file units
  bool is_end_site = false;
};

struct Skeleton {
  std::vector<Joint> joints;  // parents precede children; joints[0] is the root

  int num_joints() const { return static_cast<int>(joints.size()); }
  // Index of the joint named exactly `name`, or -1.
  int FindJoint(absl::string_view name) const;
  // True if `ancestor` is a strict ancestor of `joint`.
  bool IsAncestor(int ancestor, int joint) const;
  // Joints on the path from `ancestor` (excluded) down to `joint` (included),
  // ordered top-down. Empty if `ancestor` is not a strict ancestor of `joint`.
  std::vector<int> ChainBelow(int ancestor, int joint) const;
  // Sum of |offset| along the tree path between joints a and b (through their
  // lowest common ancestor), in file units. The rest-pose "bone length" of a
  // multi-joint chain.
  double TreePathLength(int a, int b) const;
  // Direct children of `joint`, in index order.
  std::vector<int> Children(int joint) const;
  // Names of all joints except End Sites, comma separated (for error messages).
  std::string JointNamesForError() const;
};

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_SKELETON_H_
