// The 15-joint skeleton the network works on: the first 15 joints of OpenPose BODY_25,
// their parents, the 14 limbs and the 8 limb-scale groups of TransMoMo
// (see ../shared/notes/model-reference.md §1.1-1.2).
//
// Plain C++ (no LibTorch): used by the model, the data pipeline, the benchmark and the server.
#ifndef TRANSMOMO_MODEL_SKELETON_H_
#define TRANSMOMO_MODEL_SKELETON_H_

#include <array>
#include <string_view>

namespace transmomo {

inline constexpr int kNumJoints = 15;
inline constexpr int kNumLimbs = 14;
inline constexpr int kNumLimbGroups = 8;

enum Joint : int {
  kNose = 0,
  kNeck = 1,
  kRShoulder = 2,
  kRElbow = 3,
  kRWrist = 4,
  kLShoulder = 5,
  kLElbow = 6,
  kLWrist = 7,
  kMidHip = 8,  // the root
  kRHip = 9,
  kRKnee = 10,
  kRAnkle = 11,
  kLHip = 12,
  kLKnee = 13,
  kLAnkle = 14,
};

// Joint names in index order (OpenPose spelling).
inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {
    "Nose", "Neck",  "RShoulder", "RElbow", "RWrist", "LShoulder", "LElbow", "LWrist",
    "MidHip", "RHip", "RKnee",    "RAnkle", "LHip",   "LKnee",     "LAnkle"};

// Parent of each joint; the root (MidHip) has parent -1.
inline constexpr std::array<int, kNumJoints> kParents = {1, 8, 1, 2, 3, 1, 5, 6, -1, 8, 9, 10, 8, 12, 13};

struct Limb {
  int parent;  // limb vector = position(child) - position(parent)
  int child;
  int group;   // limb-scale group, 0..7
};

// The 14 limbs in the reference's order: neck, r_shoulder, r_arm, r_forearm, l_shoulder, l_arm,
// l_forearm, spine, r_pelvis, r_thigh, r_shin, l_pelvis, l_thigh, l_shin.
inline constexpr std::array<Limb, kNumLimbs> kLimbs = {{
    {1, 0, 0},   // neck
    {1, 2, 1},   // r_shoulder
    {2, 3, 2},   // r_arm
    {3, 4, 3},   // r_forearm
    {1, 5, 1},   // l_shoulder
    {5, 6, 2},   // l_arm
    {6, 7, 3},   // l_forearm
    {8, 1, 4},   // spine
    {8, 9, 5},   // r_pelvis
    {9, 10, 6},  // r_thigh
    {10, 11, 7}, // r_shin
    {8, 12, 5},  // l_pelvis
    {12, 13, 6}, // l_thigh
    {13, 14, 7}, // l_shin
}};

// Names of the 8 limb-scale groups (left and right share a factor).
inline constexpr std::array<std::string_view, kNumLimbGroups> kLimbGroupNames = {
    "neck", "shoulders", "arms", "forearms", "spine", "pelvis", "thighs", "shins"};

// Limb whose child is `joint` (every joint but the root has exactly one), or -1 for the root.
constexpr int LimbEndingAt(int joint) {
  for (int l = 0; l < kNumLimbs; ++l) {
    if (kLimbs[l].child == joint) return l;
  }
  return -1;
}

// True when `ancestor` lies on the path from `joint` up to the root (a joint is its own ancestor).
constexpr bool IsAncestor(int ancestor, int joint) {
  for (int j = joint; j >= 0; j = kParents[j]) {
    if (j == ancestor) return true;
  }
  return false;
}

// Joints in an order where every parent comes before its children (root first).
inline constexpr std::array<int, kNumJoints> kTopologicalOrder = {8, 1, 9, 12, 0, 2, 5, 10, 13,
                                                                  3, 6, 11, 14, 4, 7};

// Left/right mirror of each joint (used to mirror poses).
inline constexpr std::array<int, kNumJoints> kMirrorJoint = {0, 1, 5, 6, 7, 2, 3, 4, 8, 12, 13, 14,
                                                             9, 10, 11};

// Joints whose positions are recomputed as midpoints before use: neck := mean(shoulders),
// mid-hip := mean(hips). A detector's own neck and mid-hip are never used.
template <typename Point>
void RecomputeMidpoints(Point* joints /* [kNumJoints] */) {
  for (size_t d = 0; d < joints[0].size(); ++d) {
    joints[kNeck][d] = 0.5f * (joints[kRShoulder][d] + joints[kLShoulder][d]);
    joints[kMidHip][d] = 0.5f * (joints[kRHip][d] + joints[kLHip][d]);
  }
}

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_SKELETON_H_
