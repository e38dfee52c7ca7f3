// joint_mapping.h: maps a source skeleton's joints (any naming convention) to
// our 15 joints, which are the first 15 of OpenPose BODY_25, in this order:
//   0 Nose, 1 Neck, 2 RShoulder, 3 RElbow, 4 RWrist, 5 LShoulder, 6 LElbow,
//   7 LWrist, 8 MidHip, 9 RHip, 10 RKnee, 11 RAnkle, 12 LHip, 13 LKnee, 14 LAnkle.
// L/R are the PERSON's left/right (OpenPose convention); every supported rig
// also names sides after the character's own left/right.
//
// Which source joint is used (names compared case-insensitively after
// NormalizeJointName):
//   Nose      <- the head joint (base of the skull for most rigs; it is the
//                most consistent face-level point across rigs, End Sites and
//                eye joints are not present everywhere)
//   Shoulder  <- upper-arm joint (lShldr, LeftArm, UpperArm_L, CC_Base_L_Upperarm,
//                lhumerus, mixamorig:LeftArm, LeftUpArm, Bip01 L UpperArm,
//                lShldrBend; classic "LeftShoulder" only when the elbow is its child)
//   Elbow     <- forearm joint (lForeArm, LeftForeArm, LowerArm_L, CC_Base_L_Forearm,
//                lradius, LeftLowArm, LeftElbow, lForearmBend)
//   Wrist     <- wrist/hand joint (lwrist, LeftWrist, lHand, LeftHand, Hand_L)
//   Hip       <- thigh joint (lThigh, LeftUpLeg, UpperLeg_L, CC_Base_L_Thigh, lfemur,
//                lThighBend; classic "LeftHip" only when the knee is its child)
//   Knee      <- shin joint (lShin, LeftLeg, LowerLeg_L, CC_Base_L_Calf, ltibia,
//                LeftLowLeg, LeftKnee)
//   Ankle     <- foot joint (lFoot, LeftFoot, Foot_L, CC_Base_L_Foot, lfoot, LeftAnkle)
//   Neck, MidHip (optional) <- neck / hips-root joint if present.
// Each limb must be a chain (shoulder above elbow above wrist, hip above knee
// above ankle in the hierarchy), otherwise mapping fails.
#ifndef TRANSMOMO_MOCAP_JOINT_MAPPING_H_
#define TRANSMOMO_MOCAP_JOINT_MAPPING_H_

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "mocap/math3d.h"
#include "mocap/skeleton.h"
#include "model/skeleton.h"

namespace transmomo::mocap {

// Our 15 joints are the model's (model/skeleton.h, header-only and LibTorch-free): one
// definition for the whole project.
inline constexpr int kNumJoints15 = ::transmomo::kNumJoints;
using Joint15 = ::transmomo::Joint;
using ::transmomo::kLAnkle;
using ::transmomo::kLElbow;
using ::transmomo::kLHip;
using ::transmomo::kLKnee;
using ::transmomo::kLShoulder;
using ::transmomo::kLWrist;
using ::transmomo::kMidHip;
using ::transmomo::kNeck;
using ::transmomo::kNose;
using ::transmomo::kRAnkle;
using ::transmomo::kRElbow;
using ::transmomo::kRHip;
using ::transmomo::kRKnee;
using ::transmomo::kRShoulder;
using ::transmomo::kRWrist;

// "Nose", "Neck", "RShoulder", ... (OpenPose spelling).
absl::string_view Joint15Name(int joint15);

struct JointMap15 {
  // Index into Skeleton::joints of the source joint of each of our joints;
  // -1 only for kNeck / kMidHip when the skeleton has no such joint.
  std::array<int, kNumJoints15> source;
};

// Lower-cases, drops everything up to the last ':' (Mixamo "mixamorig:"),
// removes ' ', '_', '-', '.', '|', then a leading "ccbase", "bip01", "bip001" or
// "mixamorig". "CC_Base_L_Upperarm" -> "lupperarm", "UpperArm_L" -> "upperarml".
std::string NormalizeJointName(absl::string_view name);

// NotFoundError listing exactly which of our joints are missing (and the
// file's joint names) when the skeleton cannot be mapped; InvalidArgument if a
// limb is not a parent->child chain.
absl::StatusOr<JointMap15> MapJoints15(const Skeleton& skeleton);

// How Neck and MidHip are produced from the source joints.
enum class CenterJointMode {
  kMidpoints,     // Neck = mid-shoulders, MidHip = mid-hips (OpenPose-like). Default.
  kSourceJoints,  // the mapped neck / hips joints (midpoints where unmapped)
};

// Picks our 15 joints out of all joints' world positions (any unit).
std::array<Vec3, kNumJoints15> Extract15(const JointMap15& map, const std::vector<Vec3>& global,
                                         CenterJointMode mode = CenterJointMode::kMidpoints);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_JOINT_MAPPING_H_
