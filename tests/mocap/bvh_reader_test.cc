// bvh_reader_test.cc: BVH parsing, validation errors, rotation order, position
// channels (6-channel non-root joints, replace vs add) and FK on hand-written
// fixtures whose answers are worked out by hand in the comments.
#include "mocap/bvh_reader.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "mocap/motion_clip.h"
#include "tests/mocap/test_util.h"

namespace transmomo::mocap {
namespace {

using ::transmomo::mocap::testing::ExpectNear;

// Root at (1,2,3) with a spine (0,10,0) and a leg: hip offset (2,0,0), shin
// (0,-4,0), foot End Site (0,-4,0).
constexpr char kTinyBvh[] = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
  JOINT LeftUpLeg
  {
    OFFSET 2 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -4 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 -4 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
1 2 3 0 0 0 0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 0 0 0 90 0 0 0 0
)";

TEST(BvhReaderTest, ParsesHierarchyAndMotion) {
  absl::StatusOr<BvhData> bvh = ParseBvh(kTinyBvh);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  ASSERT_EQ(bvh->joints.size(), 6u);  // 4 joints + 2 End Sites
  EXPECT_EQ(bvh->joints[0].name, "Hips");
  EXPECT_EQ(bvh->joints[2].name, "Spine_End");
  EXPECT_TRUE(bvh->joints[2].is_end_site);
  EXPECT_EQ(bvh->joints[4].parent, 3);
  EXPECT_EQ(bvh->num_channels, 15);
  EXPECT_EQ(bvh->joints[3].first_channel, 9);
  EXPECT_EQ(bvh->num_frames, 2);
  EXPECT_NEAR(bvh->frame_time_s, 0.0333333, 1e-12);
  EXPECT_EQ(bvh->values.size(), 30u);
  EXPECT_EQ(bvh->values[15 + 3], 90.0);
}

TEST(BvhReaderTest, ForwardKinematicsOfAKnownPose) {
  absl::StatusOr<BvhData> bvh = ParseBvh(kTinyBvh);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);
  ASSERT_TRUE(clip.ok()) << clip.status();
  // Frame 0, rest pose: just offsets added.
  std::vector<Vec3> p = ComputeGlobalPositions(*clip, 0);
  ExpectNear(p[0], {1, 2, 3});
  ExpectNear(p[1], {1, 12, 3});
  ExpectNear(p[2], {1, 17, 3});
  ExpectNear(p[3], {3, 2, 3});
  ExpectNear(p[4], {3, -2, 3});
  ExpectNear(p[5], {3, -6, 3});
  // Frame 1: root Rz(90) maps (x,y,z) -> (-y,x,z); LeftUpLeg Xrotation 90
  // maps (x,y,z) -> (x,-z,y).
  p = ComputeGlobalPositions(*clip, 1);
  ExpectNear(p[1], {1 - 10, 2, 3});       // Rz90 (0,10,0) = (-10,0,0)
  ExpectNear(p[2], {1 - 15, 2, 3});       // + Rz90 (0,5,0)
  ExpectNear(p[3], {1, 4, 3});            // Rz90 (2,0,0) = (0,2,0)
  ExpectNear(p[4], {1, 4, 3 - 4}, 1e-9);  // Rz90 Rx90 (0,-4,0) = Rz90 (0,0,-4)
  ExpectNear(p[5], {1, 4, 3 - 8}, 1e-9);
}

// One joint with rotations Z=90, X=90 given in two channel orders; child
// offset (0,1,0).
std::string OrderBvh(const std::string& channels, const std::string& row) {
  const int count = static_cast<int>(std::count(channels.begin(), channels.end(), ' ')) + 1;
  return absl::StrCat("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS ", count, " ", channels,
                      "\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\n"
                      "Frame Time: 0.01\n",
                      row, "\n");
}

TEST(BvhReaderTest, ChannelOrderDefinesTheRotationProduct) {
  // ZXY: R = Rz90 * Rx90; Rx90 (0,1,0) = (0,0,1); Rz90 (0,0,1) = (0,0,1).
  absl::StatusOr<BvhData> zxy = ParseBvh(OrderBvh("Zrotation Xrotation Yrotation", "90 90 0"));
  // XYZ: R = Rx90 * Ry0 * Rz90; Rz90 (0,1,0) = (-1,0,0); Rx90 keeps it.
  absl::StatusOr<BvhData> xyz = ParseBvh(OrderBvh("Xrotation Yrotation Zrotation", "90 0 90"));
  ASSERT_TRUE(zxy.ok() && xyz.ok());
  absl::StatusOr<MotionClip> a = BvhToMotionClip(*zxy);
  absl::StatusOr<MotionClip> b = BvhToMotionClip(*xyz);
  ASSERT_TRUE(a.ok() && b.ok());
  ExpectNear(ComputeGlobalPositions(*a, 0)[1], {0, 0, 1}, 1e-12);
  ExpectNear(ComputeGlobalPositions(*b, 0)[1], {-1, 0, 0}, 1e-12);
  // A non-trivial rotation about each axis, checked against the formula.
  absl::StatusOr<BvhData> c = ParseBvh(OrderBvh("Yrotation Zrotation", "90 90"));
  ASSERT_TRUE(c.ok());
  absl::StatusOr<MotionClip> cc = BvhToMotionClip(*c);
  ASSERT_TRUE(cc.ok());
  // Ry90 * Rz90 (0,1,0) = Ry90 (-1,0,0) = (0,0,1).
  ExpectNear(ComputeGlobalPositions(*cc, 0)[1], {0, 0, 1}, 1e-12);
}

// Bandai-Namco style: every joint has 6 channels; Hips OFFSET holds a start
// position, its channels the full local translation.
constexpr char kSixChannelBvh[] = R"(HIERARCHY
ROOT joint_Root
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Hips
  {
    OFFSET 0 90 -400
    CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
    JOINT Spine
    {
      OFFSET 10 0 0
      CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
      End Site
      {
        OFFSET 0 0 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 0 0 0 0 0 1 88 2 90 0 0 10 0 0 0 0 0
0 0 0 0 0 0 1 88 2 90 0 0 12 0 0 0 0 0
)";

TEST(BvhReaderTest, SixChannelsOnNonRootJoints) {
  absl::StatusOr<BvhData> bvh = ParseBvh(kSixChannelBvh);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  EXPECT_EQ(bvh->num_channels, 18);
  absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);  // kAuto -> replace
  ASSERT_TRUE(clip.ok()) << clip.status();
  std::vector<Vec3> p = ComputeGlobalPositions(*clip, 0);
  ExpectNear(p[1], {1, 88, 2});
  ExpectNear(p[2], {1, 98, 2}, 1e-9);  // Rz90 (10,0,0) = (0,10,0)
  // The bone length follows the channel values (12 in frame 1), not OFFSET.
  p = ComputeGlobalPositions(*clip, 1);
  ExpectNear(p[2], {1, 100, 2}, 1e-9);
  // Forced add mode: Hips = OFFSET + channels.
  absl::StatusOr<MotionClip> add = BvhToMotionClip(*bvh, PositionChannelMode::kAddToOffset);
  ASSERT_TRUE(add.ok());
  ExpectNear(ComputeGlobalPositions(*add, 0)[1], {1, 178, -398});
}

TEST(BvhReaderTest, RootDeltaPositionsAreAddedToTheOffset) {
  // iClone / Character Creator style: root OFFSET is the rest height and the
  // channels are small deltas.
  const std::string text =
      "HIERARCHY\nROOT CC_Base_Hip\n{\n OFFSET 0 100 0\n CHANNELS 6 Xposition Yposition "
      "Zposition Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 -1 0\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.016667\n0.5 -2 300 0 0 0\n0.5 -3 310 0 0 0\n";
  absl::StatusOr<BvhData> bvh = ParseBvh(text);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<MotionClip> clip = BvhToMotionClip(*bvh);
  ASSERT_TRUE(clip.ok());
  ExpectNear(ComputeGlobalPositions(*clip, 0)[0], {0.5, 98, 300});
  absl::StatusOr<MotionClip> replace = BvhToMotionClip(*bvh, PositionChannelMode::kReplaceOffset);
  ASSERT_TRUE(replace.ok());
  ExpectNear(ComputeGlobalPositions(*replace, 0)[0], {0.5, -2, 300});
}

TEST(BvhReaderTest, AcceptsNamesWithSpacesTabsAndOddNumbers) {
  const std::string text =
      "HIERARCHY\r\nROOT Bip01 L Thigh\r\n{\r\n\tOFFSET +1 .5 -0\r\n\tCHANNELS 3 XROTATION "
      "yrotation Zrotation\r\n\tEnd Site\r\n\t{\r\n\t\tOFFSET 0 1e1 0\r\n\t}\r\n}\r\n"
      "MOTION\r\nFrames:\t2\r\nFrame Time:\t.5\r\n0 0 0\r\n\r\n1e-3 -2.5 +3\r\n";
  absl::StatusOr<BvhData> bvh = ParseBvh(text);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  EXPECT_EQ(bvh->joints[0].name, "Bip01 L Thigh");
  ExpectNear(bvh->joints[0].offset, {1, 0.5, 0});
  EXPECT_EQ(bvh->joints[1].offset.y, 10.0);
  EXPECT_EQ(bvh->frame_time_s, 0.5);
  EXPECT_EQ(bvh->values[3], 1e-3);
  EXPECT_EQ(bvh->values[5], 3.0);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* expected;  // substring of the error
};

TEST(BvhReaderTest, StrictValidationNamesTheLineAndTheProblem) {
  const std::string head =
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
      " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\n";  // MOTION on line 11
  const std::vector<BadCase> cases = {
      {"too few values", head + "Frames: 2\nFrame Time: 0.1\n0 0 0\n0 0\n",
       "<bvh>:15: frame 1 has 2 values, expected 3"},
      {"too many values", head + "Frames: 1\nFrame Time: 0.1\n0 0 0 0\n",
       "<bvh>:14: frame 0 has more than the 3 values"},
      {"not a number", head + "Frames: 1\nFrame Time: 0.1\n0 x 0\n",
       "<bvh>:14: frame 0: value 2 is not a finite number: 'x'"},
      {"nan", head + "Frames: 1\nFrame Time: 0.1\n0 nan 0\n", "not a finite number: 'nan'"},
      {"missing rows", head + "Frames: 3\nFrame Time: 0.1\n0 0 0\n", "'Frames: 3' but only 1"},
      {"extra rows", head + "Frames: 1\nFrame Time: 0.1\n0 0 0\n1 1 1\n",
       "<bvh>:15: more frame rows than 'Frames: 1'"},
      {"bad frame time", head + "Frames: 1\nFrame Time: 0\n0 0 0\n",
       "<bvh>:13: expected a positive frame time"},
      {"no Frames", head + "Frame Time: 0.1\n", "<bvh>:12: expected 'Frames:', found 'Frame'"},
      {"bad channel",
       "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Zrotation Wrotation\n}\nMOTION\n",
       "<bvh>:5: CHANNELS of 'A': expected channel 2 of 2"},
      {"duplicate channel",
       "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Zrotation Zrotation\n}\nMOTION\n",
       "duplicate 'Zrotation'"},
      {"missing offset", "HIERARCHY\nROOT A\n{\n CHANNELS 1 Zrotation\n}\nMOTION\n",
       "<bvh>:5: 'A' (opened at line 2) has no OFFSET"},
      {"bad offset", "HIERARCHY\nROOT A\n{\n OFFSET 0 zero 0\n", "<bvh>:4: OFFSET of 'A'"},
      {"unclosed", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Zrotation\n", "missing '}'"},
      {"no hierarchy", "ROOT A\n", "<bvh>:1: expected 'HIERARCHY', found 'ROOT'"},
      {"junk token", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNEL 1 Zrotation\n}\n",
       "<bvh>:5: unexpected 'CHANNEL' in 'A'"},
      {"two roots", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\nROOT B\n",
       "a second ROOT"},
  };
  for (const BadCase& c : cases) {
    absl::StatusOr<BvhData> bvh = ParseBvh(c.text);
    ASSERT_FALSE(bvh.ok()) << c.what;
    EXPECT_EQ(bvh.status().code(), absl::StatusCode::kInvalidArgument) << c.what;
    EXPECT_NE(bvh.status().message().find(c.expected), absl::string_view::npos)
        << c.what << ": " << bvh.status();
  }
}

TEST(BvhReaderTest, ReadBvhFileReportsMissingFilesAndPaths) {
  absl::StatusOr<BvhData> missing = ReadBvhFile("/nonexistent/x.bvh");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  const std::string path =
      testing::WriteFile(testing::MakeTempDir() / "bad.bvh", "HIERARCHY\nROOT\n");
  absl::StatusOr<BvhData> bad = ReadBvhFile(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find(path + ":2: expected a joint name"),
            absl::string_view::npos)
      << bad.status();
}

}  // namespace
}  // namespace transmomo::mocap
