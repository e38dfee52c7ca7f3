// joint_mapping_test.cc: every supported naming convention maps to the right
// 15 joints (tiny generated BVH skeletons), person's left stays left, and an
// unmappable skeleton fails listing exactly the missing joints.
#include "mocap/joint_mapping.h"

#include <gtest/gtest.h>

#include "absl/strings/str_replace.h"
#include "mocap/bvh_reader.h"
#include "mocap/clip_loader.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

using ::transmomo::mocap::testing::Convention;
using ::transmomo::mocap::testing::HumanoidBvh;

struct Case {
  const char* label;
  Convention convention;
  // Expected source joint names, in our order (Nose, Neck, RShoulder, ...).
  std::array<const char*, kNumJoints15> expected;
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"cgspeed MotionBuilder",
                   {"Left",
                    "Right",
                    "L",
                    "R",
                    {"Hips"},
                    {"{2}HipJoint", "{}UpLeg"},
                    "{}Leg",
                    "{}Foot",
                    {"LowerBack", "Spine", "Spine1"},
                    "Neck",
                    "Head",
                    {"{}Shoulder", "{}Arm"},
                    "{}ForeArm",
                    "{}Hand",
                    "{}FingerBase"},
                   {"Head", "Neck", "RightArm", "RightForeArm", "RightHand", "LeftArm",
                    "LeftForeArm", "LeftHand", "Hips", "RightUpLeg", "RightLeg", "RightFoot",
                    "LeftUpLeg", "LeftLeg", "LeftFoot"}});
  cases.push_back({"CMU ASF bone names",
                   {"l",
                    "r",
                    "l",
                    "r",
                    {"root"},
                    {"{}hipjoint", "{}femur"},
                    "{}tibia",
                    "{}foot",
                    {"lowerback", "upperback", "thorax"},
                    "lowerneck",
                    "head",
                    {"{}clavicle", "{}humerus"},
                    "{}radius",
                    "{}wrist",
                    "{}hand"},
                   {"head", "lowerneck", "rhumerus", "rradius", "rwrist", "lhumerus", "lradius",
                    "lwrist", "root", "rfemur", "rtibia", "rfoot", "lfemur", "ltibia", "lfoot"}});
  cases.push_back({"DAZ (cgspeed DAZ-friendly)",
                   {"l",
                    "r",
                    "l",
                    "r",
                    {"hip"},
                    {"{}Buttock", "{}Thigh"},
                    "{}Shin",
                    "{}Foot",
                    {"abdomen", "chest"},
                    "neck",
                    "head",
                    {"{}Collar", "{}Shldr"},
                    "{}ForeArm",
                    "{}Hand",
                    ""},
                   {"head", "neck", "rShldr", "rForeArm", "rHand", "lShldr", "lForeArm", "lHand",
                    "hip", "rThigh", "rShin", "rFoot", "lThigh", "lShin", "lFoot"}});
  cases.push_back(
      {"DAZ Genesis",
       {"l",
        "r",
        "l",
        "r",
        {"hip", "pelvis"},
        {"{}ThighBend"},
        "{}Shin",
        "{}Foot",
        {"abdomenLower", "chestUpper"},
        "neckLower",
        "head",
        {"{}Collar", "{}ShldrBend"},
        "{}ForearmBend",
        "{}Hand",
        ""},
       {"head", "neckLower", "rShldrBend", "rForearmBend", "rHand", "lShldrBend", "lForearmBend",
        "lHand", "hip", "rThighBend", "rShin", "rFoot", "lThighBend", "lShin", "lFoot"}});
  cases.push_back(
      {"Mixamo",
       {"Left",
        "Right",
        "L",
        "R",
        {"mixamorig:Hips"},
        {"mixamorig:{}UpLeg"},
        "mixamorig:{}Leg",
        "mixamorig:{}Foot",
        {"mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2"},
        "mixamorig:Neck",
        "mixamorig:Head",
        {"mixamorig:{}Shoulder", "mixamorig:{}Arm"},
        "mixamorig:{}ForeArm",
        "mixamorig:{}Hand",
        ""},
       {"mixamorig:Head", "mixamorig:Neck", "mixamorig:RightArm", "mixamorig:RightForeArm",
        "mixamorig:RightHand", "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
        "mixamorig:Hips", "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot",
        "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot"}});
  cases.push_back(
      {"Mixamo, other prefix",
       {"Left",
        "Right",
        "L",
        "R",
        {"Armature_mixamorig7:Hips"},
        {"Armature_mixamorig7:{}UpLeg"},
        "Armature_mixamorig7:{}Leg",
        "Armature_mixamorig7:{}Foot",
        {"Armature_mixamorig7:Spine"},
        "Armature_mixamorig7:Neck",
        "Armature_mixamorig7:Head",
        {"Armature_mixamorig7:{}Arm"},
        "Armature_mixamorig7:{}ForeArm",
        "Armature_mixamorig7:{}Hand",
        ""},
       {"Armature_mixamorig7:Head", "Armature_mixamorig7:Neck", "Armature_mixamorig7:RightArm",
        "Armature_mixamorig7:RightForeArm", "Armature_mixamorig7:RightHand",
        "Armature_mixamorig7:LeftArm", "Armature_mixamorig7:LeftForeArm",
        "Armature_mixamorig7:LeftHand", "Armature_mixamorig7:Hips",
        "Armature_mixamorig7:RightUpLeg", "Armature_mixamorig7:RightLeg",
        "Armature_mixamorig7:RightFoot", "Armature_mixamorig7:LeftUpLeg",
        "Armature_mixamorig7:LeftLeg", "Armature_mixamorig7:LeftFoot"}});
  cases.push_back(
      {"Bandai Namco",
       {"L",
        "R",
        "L",
        "R",
        {"joint_Root", "Hips"},
        {"UpperLeg_{}"},
        "LowerLeg_{}",
        "Foot_{}",
        {"Spine", "Chest"},
        "Neck",
        "Head",
        {"Shoulder_{}", "UpperArm_{}"},
        "LowerArm_{}",
        "Hand_{}",
        ""},
       {"Head", "Neck", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperArm_L", "LowerArm_L", "Hand_L",
        "Hips", "UpperLeg_R", "LowerLeg_R", "Foot_R", "UpperLeg_L", "LowerLeg_L", "Foot_L"}});
  cases.push_back(
      {"Character Creator",
       {"L",
        "R",
        "L",
        "R",
        {"CC_Base_Hip", "CC_Base_Pelvis"},
        {"CC_Base_{}_Thigh"},
        "CC_Base_{}_Calf",
        "CC_Base_{}_Foot",
        {"CC_Base_Waist", "CC_Base_Spine01", "CC_Base_Spine02"},
        "CC_Base_NeckTwist01",
        "CC_Base_Head",
        {"CC_Base_{}_Clavicle", "CC_Base_{}_Upperarm"},
        "CC_Base_{}_Forearm",
        "CC_Base_{}_Hand",
        ""},
       {"CC_Base_Head", "CC_Base_NeckTwist01", "CC_Base_R_Upperarm", "CC_Base_R_Forearm",
        "CC_Base_R_Hand", "CC_Base_L_Upperarm", "CC_Base_L_Forearm", "CC_Base_L_Hand",
        "CC_Base_Hip", "CC_Base_R_Thigh", "CC_Base_R_Calf", "CC_Base_R_Foot", "CC_Base_L_Thigh",
        "CC_Base_L_Calf", "CC_Base_L_Foot"}});
  cases.push_back({"classic BVH / cgspeed 3dsMax-friendly",
                   {"Left",
                    "Right",
                    "L",
                    "R",
                    {"Hips"},
                    {"{}Hip"},
                    "{}Knee",
                    "{}Ankle",
                    {"Chest"},
                    "Neck",
                    "Head",
                    {"{}Collar", "{}Shoulder"},
                    "{}Elbow",
                    "{}Wrist",
                    ""},
                   {"Head", "Neck", "RightShoulder", "RightElbow", "RightWrist", "LeftShoulder",
                    "LeftElbow", "LeftWrist", "Hips", "RightHip", "RightKnee", "RightAnkle",
                    "LeftHip", "LeftKnee", "LeftAnkle"}});
  cases.push_back({"Up/Low limb names",
                   {"Left",
                    "Right",
                    "L",
                    "R",
                    {"Hips"},
                    {"{}UpLeg"},
                    "{}LowLeg",
                    "{}Foot",
                    {"Chest"},
                    "Neck",
                    "Head",
                    {"{}Collar", "{}UpArm"},
                    "{}LowArm",
                    "{}Hand",
                    ""},
                   {"Head", "Neck", "RightUpArm", "RightLowArm", "RightHand", "LeftUpArm",
                    "LeftLowArm", "LeftHand", "Hips", "RightUpLeg", "RightLowLeg", "RightFoot",
                    "LeftUpLeg", "LeftLowLeg", "LeftFoot"}});
  cases.push_back(
      {"3ds Max Biped",
       {"L",
        "R",
        "L",
        "R",
        {"Bip01", "Bip01 Pelvis"},
        {"Bip01 {} Thigh"},
        "Bip01 {} Calf",
        "Bip01 {} Foot",
        {"Bip01 Spine", "Bip01 Spine1"},
        "Bip01 Neck",
        "Bip01 Head",
        {"Bip01 {} Clavicle", "Bip01 {} UpperArm"},
        "Bip01 {} Forearm",
        "Bip01 {} Hand",
        ""},
       {"Bip01 Head", "Bip01 Neck", "Bip01 R UpperArm", "Bip01 R Forearm", "Bip01 R Hand",
        "Bip01 L UpperArm", "Bip01 L Forearm", "Bip01 L Hand", "Bip01 Pelvis", "Bip01 R Thigh",
        "Bip01 R Calf", "Bip01 R Foot", "Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot"}});
  cases.push_back(
      {"Unreal",
       {"l",
        "r",
        "l",
        "r",
        {"root", "pelvis"},
        {"thigh_{}"},
        "calf_{}",
        "foot_{}",
        {"spine_01", "spine_02"},
        "neck_01",
        "head",
        {"clavicle_{}", "upperarm_{}"},
        "lowerarm_{}",
        "hand_{}",
        ""},
       {"head", "neck_01", "upperarm_r", "lowerarm_r", "hand_r", "upperarm_l", "lowerarm_l",
        "hand_l", "pelvis", "thigh_r", "calf_r", "foot_r", "thigh_l", "calf_l", "foot_l"}});
  cases.push_back(
      {"Blender",
       {"L",
        "R",
        "L",
        "R",
        {"hips"},
        {"thigh.{}"},
        "shin.{}",
        "foot.{}",
        {"spine", "chest"},
        "neck",
        "head",
        {"shoulder.{}", "upper_arm.{}"},
        "forearm.{}",
        "hand.{}",
        ""},
       {"head", "neck", "upper_arm.R", "forearm.R", "hand.R", "upper_arm.L", "forearm.L", "hand.L",
        "hips", "thigh.R", "shin.R", "foot.R", "thigh.L", "shin.L", "foot.L"}});
  return cases;
}

TEST(JointMappingTest, NormalizeJointName) {
  EXPECT_EQ(NormalizeJointName("CC_Base_L_Upperarm"), "lupperarm");
  EXPECT_EQ(NormalizeJointName("UpperArm_L"), "upperarml");
  EXPECT_EQ(NormalizeJointName("mixamorig:LeftArm"), "leftarm");
  EXPECT_EQ(NormalizeJointName("mixamorig_LeftArm"), "leftarm");
  EXPECT_EQ(NormalizeJointName("Bip01 L Thigh"), "lthigh");
  EXPECT_EQ(NormalizeJointName("upper_arm.L"), "upperarml");
  EXPECT_EQ(Joint15Name(kLAnkle), "LAnkle");
}

TEST(JointMappingTest, EveryConventionMapsToTheRightJoints) {
  for (const Case& c : Cases()) {
    SCOPED_TRACE(c.label);
    absl::StatusOr<BvhData> bvh = ParseBvh(HumanoidBvh(c.convention));
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);
    ASSERT_TRUE(clip.ok()) << clip.status();
    absl::StatusOr<JointMap15> map = MapJoints15(clip->skeleton);
    ASSERT_TRUE(map.ok()) << map.status();
    for (int k = 0; k < kNumJoints15; ++k) {
      ASSERT_GE(map->source[k], 0) << Joint15Name(k);
      EXPECT_EQ(clip->skeleton.joints[map->source[k]].name, c.expected[k]) << Joint15Name(k);
    }
    // The fixture puts the person's left at +X: left joints must be at +X.
    const std::array<Vec3, kNumJoints15> p = Extract15(*map, ComputeGlobalPositions(*clip, 0));
    for (int left : {kLShoulder, kLElbow, kLWrist, kLHip, kLKnee, kLAnkle}) {
      EXPECT_GT(p[left].x, 0) << Joint15Name(left);
      EXPECT_LT(p[left - 3].x, 0) << Joint15Name(left - 3);  // the matching right joint
    }
    EXPECT_GT(p[kNose].y, p[kNeck].y);
    EXPECT_GT(p[kNeck].y, p[kMidHip].y);
    EXPECT_GT(p[kLKnee].y, p[kLAnkle].y);
  }
}

TEST(JointMappingTest, MidpointsAndSourceCenterJoints) {
  const Case c = Cases()[2];  // DAZ: neck is above the collar branch point
  absl::StatusOr<BvhData> bvh = ParseBvh(HumanoidBvh(c.convention));
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);
  absl::StatusOr<JointMap15> map = MapJoints15(clip->skeleton);
  ASSERT_TRUE(map.ok());
  const std::vector<Vec3> g = ComputeGlobalPositions(*clip, 0);
  const auto mid = Extract15(*map, g, CenterJointMode::kMidpoints);
  const auto src = Extract15(*map, g, CenterJointMode::kSourceJoints);
  testing::ExpectNear(mid[kNeck], 0.5 * (mid[kLShoulder] + mid[kRShoulder]));
  testing::ExpectNear(mid[kMidHip], 0.5 * (mid[kLHip] + mid[kRHip]));
  testing::ExpectNear(src[kNeck], g[clip->skeleton.FindJoint("neck")]);
  testing::ExpectNear(src[kMidHip], g[clip->skeleton.FindJoint("hip")]);
}

TEST(JointMappingTest, UnmappableFileListsMissingJointsAndFileJoints) {
  const std::string text =
      "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT A\n {\n  OFFSET 0 1 0\n  CHANNELS 1 Zrotation\n  JOINT B\n  {\n   OFFSET 0 1 0\n"
      "   CHANNELS 1 Zrotation\n   End Site\n   {\n    OFFSET 0 1 0\n   }\n  }\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 0\n";
  const std::string path = testing::WriteFile(testing::MakeTempDir() / "odd.bvh", text);
  absl::StatusOr<Clip15> clip = LoadClip15(path);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(clip.status().message().find(
                "missing: Nose, RShoulder, RElbow, RWrist, LShoulder, LElbow, LWrist, RHip, "
                "RKnee, RAnkle, LHip, LKnee, LAnkle. The file's joints: Root, A, B"),
            absl::string_view::npos)
      << clip.status();
  EXPECT_NE(clip.status().message().find(path), absl::string_view::npos);

  // Only the right forearm and hand renamed: exactly those two are missing.
  std::string partial = HumanoidBvh(Cases()[0].convention);
  partial =
      absl::StrReplaceAll(partial, {{"RightForeArm", "RightLowerPart"}, {"RightHand", "RightPaw"}});
  absl::StatusOr<BvhData> bvh = ParseBvh(partial);
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<MotionClip> mc = BvhToMotionClip(*bvh);
  absl::StatusOr<JointMap15> map = MapJoints15(mc->skeleton);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.status().message().find("missing: RElbow, RWrist. The file's joints: Hips,"),
            absl::string_view::npos)
      << map.status();
}

TEST(JointMappingTest, LimbsMustBeChains) {
  // Knee and ankle names swapped: the "ankle" is above the "knee".
  std::string text = HumanoidBvh(Cases()[0].convention);
  text = absl::StrReplaceAll(text, {{"LeftLeg", "TMP"}, {"LeftFoot", "LeftLeg"}});
  text = absl::StrReplaceAll(text, {{"TMP", "LeftFoot"}});
  absl::StatusOr<BvhData> bvh = ParseBvh(text);
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<MotionClip> mc = BvhToMotionClip(*bvh);
  absl::StatusOr<JointMap15> map = MapJoints15(mc->skeleton);
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(map.status().message().find("LKnee <- 'LeftLeg' is not an ancestor of LAnkle"),
            absl::string_view::npos)
      << map.status();
}

TEST(JointMappingTest, MotionBuilderShoulderIsTheClavicleNotTheShoulderJoint) {
  // Without "LeftArm", MotionBuilder's clavicle "LeftShoulder" must not be
  // taken as the shoulder: its child is not the elbow.
  Convention c = Cases()[0].convention;
  c.arm_chain = {"{}Shoulder", "{}Bicep"};
  absl::StatusOr<BvhData> bvh = ParseBvh(HumanoidBvh(c));
  ASSERT_TRUE(bvh.ok());
  absl::StatusOr<MotionClip> mc = BvhToMotionClip(*bvh);
  absl::StatusOr<JointMap15> map = MapJoints15(mc->skeleton);
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.status().message().find("missing: RShoulder, LShoulder."), absl::string_view::npos)
      << map.status();
}

}  // namespace
}  // namespace transmomo::mocap
