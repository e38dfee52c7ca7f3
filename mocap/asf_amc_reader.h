// asf_amc_reader.h: Acclaim ASF (skeleton) and AMC (motion) parsers, and their
// conversion to the common MotionClip (FK per the Acclaim convention).
//
// ASF: ":units" (mass, length, angle deg|rad), ":root" (order, axis, position,
// orientation), ":bonedata" (id, name, direction, length, axis + order, dof,
// limits), ":hierarchy". AMC: ":FULLY-SPECIFIED", ":DEGREES"/":RADIANS",
// frames numbered 1, 2, ... each followed by "<segment> <values...>" lines.
//
// Units: bone lengths and root translations are in ASF length units; Acclaim
// defines them as inches * `length`, so metres per unit = 0.0254 / length (CMU:
// length 0.45 -> 0.056444 m). Angles are degrees unless the ASF says
// "angle rad" (axis values) / the AMC says ":RADIANS" (motion values).
//
// FK (column vectors; the Acclaim doc writes the same with row vectors as
// v*C^-1*M*C): for bone b with axis rotation C_b (from "axis ax ay az ORDER",
// the first letter of ORDER applied first, e.g. XYZ -> C = Rz*Ry*Rx) and
// motion rotation M_b (from the dof values, first listed dof applied first,
// e.g. "dof rx ry rz" -> M = Rz*Ry*Rx):
//   L_b = C_b * M_b * C_b^-1,  G_b = G_parent * L_b,
//   end_b = end_parent + G_b * direction_b * length_b.
// The root has G_root = M_root (from the AMC root rotation in the ":root order"
// dof order) and position = the AMC root translation.
//
// In the MotionClip every bone becomes a joint located at the bone's START (its
// parent's end), named after the bone, so "lfemur" is the hip, "ltibia" the
// knee, "lfoot" the ankle, like the joints of a cgspeed BVH; the joint's
// rotation is L_b and its children's offsets are direction_b * length_b. Leaf
// bones get an End Site "<bone>_End" at their end. Joint 0 is "root".
#ifndef TRANSMOMO_MOCAP_ASF_AMC_READER_H_
#define TRANSMOMO_MOCAP_ASF_AMC_READER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "mocap/math3d.h"
#include "mocap/motion_clip.h"

namespace transmomo::mocap {

enum class AsfDof { kRx, kRy, kRz, kTx, kTy, kTz, kL };

struct AsfBone {
  int id = 0;
  std::string name;
  Vec3 direction;            // unit vector in the global (rest) frame
  double length = 0.0;       // ASF length units
  Vec3 axis;                 // "axis" angles (x, y, z), degrees
  std::string axis_order;    // e.g. "XYZ": application order of the axis angles
  std::vector<AsfDof> dofs;  // AMC value order for this bone
  int parent = -1;           // index into AsfSkeleton::bones; -1 = the root
};

struct AsfSkeleton {
  double mass_unit = 1.0;
  double length_unit = 1.0;        // ":units length"; metres per unit = 0.0254 / length_unit
  bool angles_in_degrees = true;   // ":units angle"
  std::vector<AsfDof> root_order;  // e.g. TX TY TZ RX RY RZ
  std::string root_axis_order = "XYZ";
  Vec3 root_position;     // must be 0 (non-zero is rejected by the conversion)
  Vec3 root_orientation;  // degrees; must be 0
  // Bones ordered so that parents precede children (depth-first from the root
  // in ":hierarchy" order); bones not reachable from the root are an error.
  std::vector<AsfBone> bones;

  int FindBone(absl::string_view name) const;  // -1 if absent
  double meters_per_unit() const { return 0.0254 / length_unit; }
};

struct AmcMotion {
  bool angles_in_degrees = true;
  int num_frames = 0;
  // values[frame * values_per_frame + column]; segment s's values start at
  // column_of_segment[s], in its dof order; segment 0 is the root, segment
  // 1 + b is AsfSkeleton::bones[b]. Segments missing from a frame are 0.
  int values_per_frame = 0;
  std::vector<int> column_of_segment;
  std::vector<double> values;
};

absl::StatusOr<AsfSkeleton> ParseAsf(absl::string_view text,
                                     absl::string_view source_name = "<asf>");
absl::StatusOr<AsfSkeleton> ReadAsfFile(const std::string& path);
absl::StatusOr<AmcMotion> ParseAmc(absl::string_view text, const AsfSkeleton& asf,
                                   absl::string_view source_name = "<amc>");
absl::StatusOr<AmcMotion> ReadAmcFile(const std::string& path, const AsfSkeleton& asf);

// `frame_time_s`: AMC files carry no rate (CMU captures at 120 fps).
// Lengths of the result stay in ASF units; info.meters_per_unit is set from
// the ASF. Unimplemented for bone translation/length dofs (tx ty tz l) and a
// non-zero root position/orientation.
absl::StatusOr<MotionClip> AsfAmcToMotionClip(const AsfSkeleton& asf, const AmcMotion& amc,
                                              double frame_time_s = 1.0 / 120.0);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_ASF_AMC_READER_H_
