// test_util.h: helpers shared by the mocap tests: a per-test temp folder to
// write tiny fixture files into, and a generator of humanoid BVH text for any
// joint-naming convention.
#ifndef TRANSMOMO_TESTS_MOCAP_TEST_UTIL_H_
#define TRANSMOMO_TESTS_MOCAP_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "mocap/math3d.h"
#include "tests/temp_files.h"

namespace transmomo::mocap::testing {

using ::transmomo::testing::MakeTempDir;
using ::transmomo::testing::WriteFile;

inline void ExpectNear(const Vec3& a, const Vec3& b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// Names of one naming convention. Templates contain "{}" for the side token
// (side_left / side_right), e.g. "{}Arm" with "Left"/"Right", and "{2}" for a
// second spelling (MotionBuilder: "{2}HipJoint" with "L"/"R").
struct Convention {
  std::string side_left;
  std::string side_right;
  std::string side_left2 = "L";
  std::string side_right2 = "R";
  std::vector<std::string> root_chain;  // unsided, e.g. {"Hips"}; [0] is the ROOT
  std::vector<std::string> hip_chain;   // sided joints from the root to the hip joint,
                                        // the last one is the hip (thigh) joint
  std::string knee, ankle;              // sided
  std::vector<std::string> spine;       // unsided joints from the root up to the neck base
  std::string neck, head;               // unsided ("" to omit the neck)
  std::vector<std::string> arm_chain;   // sided joints from the last spine joint to the
                                        // shoulder (upper-arm) joint, last = shoulder
  std::string elbow, wrist;             // sided
  std::string hand;                     // sided joint below the wrist ("" = none)
};

// A T-pose humanoid in cm, Y up, facing +Z, person's left = +X. Root: 6
// channels (Xposition Yposition Zposition Zrotation Xrotation Yrotation), every
// other joint 3 rotations (Z X Y). `frames` rows of zeros except the root
// height 95 unless `motion_rows` is given.
inline std::string HumanoidBvh(const Convention& c, int frames = 1, double frame_time = 1.0 / 30,
                               const std::vector<std::string>& motion_rows = {}) {
  int num_channels = 6;
  std::string h = absl::StrCat("HIERARCHY\nROOT ", c.root_chain[0], "\n{\n  OFFSET 0 0 0\n",
                               "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
                               "Yrotation\n");
  auto side = [&](const std::string& tmpl, bool left) {
    return absl::StrReplaceAll(tmpl, {{"{}", left ? c.side_left : c.side_right},
                                      {"{2}", left ? c.side_left2 : c.side_right2}});
  };
  auto open = [&](const std::string& name, double x, double y, double z) {
    num_channels += 3;
    return absl::StrCat("JOINT ", name, "\n{\n  OFFSET ", x, " ", y, " ", z,
                        "\n  CHANNELS 3 Zrotation Xrotation Yrotation\n");
  };
  const std::string end_site = "End Site\n{\n  OFFSET 0 -5 10\n}\n";
  for (size_t i = 1; i < c.root_chain.size(); ++i) h += open(c.root_chain[i], 0, 0, 0);
  for (bool left : {true, false}) {
    const double sx = left ? 1.0 : -1.0;
    std::string legs;
    int opened = 0;
    for (size_t i = 0; i < c.hip_chain.size(); ++i) {
      legs += open(side(c.hip_chain[i], left), i + 1 == c.hip_chain.size() ? sx * 10 : 0, -5, 0);
      ++opened;
    }
    legs += open(side(c.knee, left), 0, -42, 0);
    legs += open(side(c.ankle, left), 0, -40, 0);
    legs += end_site + "}\n}\n";
    for (int i = 0; i < opened; ++i) legs += "}\n";
    h += legs;
  }
  std::string spine;
  for (const std::string& s : c.spine) spine += open(s, 0, 15, 0);
  std::string upper;
  for (bool left : {true, false}) {
    const double sx = left ? 1.0 : -1.0;
    std::string arm;
    for (size_t i = 0; i < c.arm_chain.size(); ++i)
      arm += open(side(c.arm_chain[i], left), sx * 8, 0, 0);
    arm += open(side(c.elbow, left), sx * 28, 0, 0);
    arm += open(side(c.wrist, left), sx * 25, 0, 0);
    if (!c.hand.empty()) arm += open(side(c.hand, left), sx * 3, 0, 0);
    arm += "End Site\n{\n  OFFSET " + absl::StrCat(sx * 8) + " 0 0\n}\n}\n}\n";
    if (!c.hand.empty()) arm += "}\n";
    for (size_t i = 0; i < c.arm_chain.size(); ++i) arm += "}\n";
    upper += arm;
  }
  std::string head;
  if (!c.neck.empty()) head += open(c.neck, 0, 8, 0);
  head += open(c.head, 0, 10, 0) + "End Site\n{\n  OFFSET 0 18 0\n}\n}\n";
  if (!c.neck.empty()) head += "}\n";
  h += spine + upper + head;
  for (size_t i = 0; i < c.spine.size(); ++i) h += "}\n";
  for (size_t i = 0; i < c.root_chain.size(); ++i) h += "}\n";
  h += absl::StrCat("MOTION\nFrames: ", frames, "\nFrame Time: ", frame_time, "\n");
  for (int f = 0; f < frames; ++f) {
    if (!motion_rows.empty()) {
      h += motion_rows[f] + "\n";
      continue;
    }
    std::string row = "0 95 0";
    for (int k = 3; k < num_channels; ++k) row += " 0";
    h += row + "\n";
  }
  return h;
}

// Channels of HumanoidBvh(c): 6 + 3 per joint (End Sites excluded).
inline int HumanoidChannels(const Convention& c) {
  const int per_side = static_cast<int>(c.hip_chain.size()) + 2 +
                       static_cast<int>(c.arm_chain.size()) + 2 + (c.hand.empty() ? 0 : 1);
  return 6 + 3 * (2 * per_side + static_cast<int>(c.root_chain.size()) - 1 +
                  static_cast<int>(c.spine.size()) + (c.neck.empty() ? 0 : 1) + 1);
}

}  // namespace transmomo::mocap::testing

#endif  // TRANSMOMO_TESTS_MOCAP_TEST_UTIL_H_
