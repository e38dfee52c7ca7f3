// bone_chains_test.cc: scaling a limb chain changes exactly the intended bone
// lengths, keeps every bone direction, the rotations and the root trajectory.
#include "mocap/bone_chains.h"

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "mocap/bvh_reader.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

// DAZ-style humanoid with a clavicle and buttock joint in the chains, posed
// with several non-zero rotations in frame 1.
MotionClip PosedClip() {
  testing::Convention c{"l",         "r",      "l",
                        "r",         {"hip"},  {"{}Buttock", "{}Thigh"},
                        "{}Shin",    "{}Foot", {"abdomen", "chest"},
                        "neck",      "head",   {"{}Collar", "{}Shldr"},
                        "{}ForeArm", "{}Hand", ""};
  const int channels = testing::HumanoidChannels(c);
  std::vector<std::string> rows;
  for (int f = 0; f < 2; ++f) {
    std::string row = absl::StrCat(5 * f, " 95 ", -3 * f);
    for (int k = 3; k < channels; ++k) row += absl::StrCat(" ", f == 0 ? 0 : (k * 37) % 80 - 40);
    rows.push_back(row);
  }
  absl::StatusOr<BvhData> bvh = ParseBvh(testing::HumanoidBvh(c, 2, 1.0 / 30, rows));
  EXPECT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);
  EXPECT_TRUE(clip.ok());
  return *clip;
}

Vec3 Unit(const Vec3& v) { return (1.0 / Norm(v)) * v; }

TEST(BoneChainsTest, ScalesOnlyTheChosenChainsAndKeepsDirections) {
  MotionClip clip = PosedClip();
  absl::StatusOr<JointMap15> map = MapJoints15(clip.skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  MotionClip scaled = clip;
  LimbScales limbs;
  limbs.l_thigh = 1.5;
  limbs.r_forearm = 0.8;
  ASSERT_TRUE(ScaleBoneChains(*map, ChainScalesFor(limbs), &scaled).ok());

  for (int f = 0; f < clip.num_frames; ++f) {
    SCOPED_TRACE(f);
    const auto a = Extract15(*map, ComputeGlobalPositions(clip, f));
    const auto b = Extract15(*map, ComputeGlobalPositions(scaled, f));
    auto len = [](const std::array<Vec3, kNumJoints15>& p, int i, int j) {
      return Norm(p[i] - p[j]);
    };
    EXPECT_NEAR(len(b, kLHip, kLKnee), 1.5 * len(a, kLHip, kLKnee), 1e-9);
    EXPECT_NEAR(len(b, kRElbow, kRWrist), 0.8 * len(a, kRElbow, kRWrist), 1e-9);
    // Directions of the scaled bones are unchanged.
    testing::ExpectNear(Unit(b[kLKnee] - b[kLHip]), Unit(a[kLKnee] - a[kLHip]), 1e-9);
    testing::ExpectNear(Unit(b[kRWrist] - b[kRElbow]), Unit(a[kRWrist] - a[kRElbow]), 1e-9);
    // Other bones keep their length and direction.
    for (auto [i, j] : std::vector<std::pair<int, int>>{{kLKnee, kLAnkle},
                                                        {kRHip, kRKnee},
                                                        {kRKnee, kRAnkle},
                                                        {kRShoulder, kRElbow},
                                                        {kLShoulder, kLElbow},
                                                        {kLElbow, kLWrist},
                                                        {kNeck, kNose},
                                                        {kMidHip, kNeck}}) {
      EXPECT_NEAR(len(b, i, j), len(a, i, j), 1e-9) << Joint15Name(i) << "-" << Joint15Name(j);
      testing::ExpectNear(b[j] - b[i], a[j] - a[i], 1e-9);
    }
    // Unaffected joints do not move at all; the root trajectory is kept.
    for (int k : {kNose, kNeck, kRShoulder, kRElbow, kLShoulder, kLElbow, kLWrist, kMidHip, kRHip,
                  kRKnee, kRAnkle, kLHip}) {
      testing::ExpectNear(b[k], a[k], 1e-9);
    }
    // The shin moves rigidly with the knee.
    testing::ExpectNear(b[kLAnkle] - b[kLKnee], a[kLAnkle] - a[kLKnee], 1e-9);
  }
  // Rotations are untouched.
  for (size_t i = 0; i < clip.rotations.size(); ++i) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(scaled.rotations[i].m[r][c], clip.rotations[i].m[r][c]);
      }
    }
  }
}

TEST(BoneChainsTest, SpineChainAndFactorsMultiply) {
  MotionClip clip = PosedClip();
  absl::StatusOr<JointMap15> map = MapJoints15(clip.skeleton);
  ASSERT_TRUE(map.ok());
  MotionClip scaled = clip;
  // hip -> neck covers abdomen, chest, neck; twice: 1.2 * 1.5.
  ASSERT_TRUE(ScaleBoneChains(*map, {{kMidHip, kNeck, 1.2}, {kMidHip, kNeck, 1.5}}, &scaled).ok());
  const auto src_a =
      Extract15(*map, ComputeGlobalPositions(clip, 1), CenterJointMode::kSourceJoints);
  const auto src_b =
      Extract15(*map, ComputeGlobalPositions(scaled, 1), CenterJointMode::kSourceJoints);
  EXPECT_NEAR(Norm(src_b[kNeck] - src_b[kMidHip]), 1.8 * Norm(src_a[kNeck] - src_a[kMidHip]), 1e-9);
  testing::ExpectNear(src_b[kMidHip], src_a[kMidHip], 1e-12);
  testing::ExpectNear(src_b[kLAnkle], src_a[kLAnkle], 1e-12);  // legs untouched
}

TEST(BoneChainsTest, RejectsBadRequestsWithoutTouchingTheClip) {
  MotionClip clip = PosedClip();
  absl::StatusOr<JointMap15> map = MapJoints15(clip.skeleton);
  ASSERT_TRUE(map.ok());
  MotionClip copy = clip;
  // Knee -> hip is upward: not a chain. Applied after a valid one: still no change.
  absl::Status s = ScaleBoneChains(*map, {{kLHip, kLKnee, 2.0}, {kLKnee, kLHip, 2.0}}, &copy);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("'lShin' is not an ancestor of 'lThigh'"), absl::string_view::npos)
      << s;
  EXPECT_EQ(ScaleBoneChains(*map, {{kLHip, kLKnee, 0.0}}, &copy).code(),
            absl::StatusCode::kInvalidArgument);
  for (int j = 0; j < clip.num_joints(); ++j) {
    testing::ExpectNear(copy.skeleton.joints[j].offset, clip.skeleton.joints[j].offset, 0);
  }
  testing::ExpectNear(ComputeGlobalPositions(copy, 1)[5], ComputeGlobalPositions(clip, 1)[5], 0);
}

}  // namespace
}  // namespace transmomo::mocap
