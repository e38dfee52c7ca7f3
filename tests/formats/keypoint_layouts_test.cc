// formats/keypoint_layouts.h: names, joint counts, IsMissing, and the mapping of every
// layout onto our 15 joints (direct joints, derived midpoints, missing ends).
#include "formats/keypoint_layouts.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace transmomo::formats {
namespace {

constexpr KeypointLayout kAll[] = {KeypointLayout::kTransmomo15, KeypointLayout::kBody25,
                                   KeypointLayout::kBody25B,     KeypointLayout::kCoco18,
                                   KeypointLayout::kCoco17,      KeypointLayout::kMediaPipe33};

// Point j of the hand-made frame: distinct coordinates and confidences per joint.
float X(int j) { return 100.f + 7.f * j; }
float Y(int j) { return 300.f - 3.f * j; }
float C(int j) { return 0.3f + 0.02f * j; }

std::vector<float> HandMadeFrame(KeypointLayout layout) {
  std::vector<float> k;
  for (int j = 0; j < JointCount(layout); ++j) k.insert(k.end(), {X(j), Y(j), C(j)});
  return k;
}

// Our joint `ours` must be the source joint `a`, or the midpoint of `a` and `b` (b >= 0).
void ExpectJoint(const std::vector<float>& out, int ours, int a, int b = -1) {
  SCOPED_TRACE(::testing::Message() << "our joint " << ours << " from " << a << "," << b);
  const float* p = &out[3 * ours];
  if (b < 0) {
    EXPECT_FLOAT_EQ(p[0], X(a));
    EXPECT_FLOAT_EQ(p[1], Y(a));
    EXPECT_FLOAT_EQ(p[2], C(a));
  } else {
    EXPECT_FLOAT_EQ(p[0], 0.5f * (X(a) + X(b)));
    EXPECT_FLOAT_EQ(p[1], 0.5f * (Y(a) + Y(b)));
    EXPECT_FLOAT_EQ(p[2], std::min(C(a), C(b)));
  }
}

// Where one of our 15 joints comes from in a layout: source joint `a`, or the midpoint of `a`
// and `b` (b >= 0). Implicit from an int, so that a table reads {0, 17, {11, 12}, ...}.
struct Source {
  Source(int a) : a(a) {}  // NOLINT(google-explicit-constructor)
  Source(int a, int b) : a(a), b(b) {}
  int a;
  int b = -1;
};

// Converts the hand-made frame of `layout` and checks our joint j against sources[j].
void ExpectMapping(KeypointLayout layout, const std::array<Source, 15>& sources) {
  const std::vector<float> in = HandMadeFrame(layout);
  const std::vector<float> out = ToTransmomo15(layout, 1, in.data());
  for (int ours = 0; ours < 15; ++ours) ExpectJoint(out, ours, sources[ours].a, sources[ours].b);
}

TEST(KeypointLayoutsTest, NamesCountsAndParsing) {
  const int counts[] = {15, 25, 25, 18, 17, 33};
  const char* names[] = {"transmomo15", "body25", "body25b", "coco18", "coco17", "mediapipe33"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(JointCount(kAll[i]), counts[i]);
    EXPECT_STREQ(LayoutName(kAll[i]), names[i]);
    EXPECT_EQ(LayoutFromName(names[i]), kAll[i]);
  }
  EXPECT_EQ(LayoutFromName("BODY25B"), KeypointLayout::kBody25B);
  EXPECT_EQ(LayoutFromName("MediaPipe33"), KeypointLayout::kMediaPipe33);
  EXPECT_FALSE(LayoutFromName("body25c").has_value());
  EXPECT_FALSE(LayoutFromName("body2").has_value());
  EXPECT_FALSE(LayoutFromName("").has_value());
}

TEST(KeypointLayoutsTest, IsMissing) {
  EXPECT_FALSE(IsMissing(10, 20, 0.05f));
  EXPECT_TRUE(IsMissing(10, 20, 0.049f));
  EXPECT_TRUE(IsMissing(0, 0, 0.9f));
  EXPECT_FALSE(IsMissing(0, 5, 0.9f));
  EXPECT_TRUE(IsMissing(std::nanf(""), 5, 0.9f));
  EXPECT_TRUE(IsMissing(5, std::numeric_limits<float>::infinity(), 0.9f));
}

TEST(KeypointLayoutsTest, OursAndBody25AreTheFirst15Joints) {
  for (KeypointLayout layout : {KeypointLayout::kTransmomo15, KeypointLayout::kBody25}) {
    const std::vector<float> in = HandMadeFrame(layout);
    const std::vector<float> out = ToTransmomo15(layout, 1, in.data());
    ASSERT_EQ(out.size(), 45u);
    for (int j = 0; j < 15; ++j) ExpectJoint(out, j, j);
  }
}

TEST(KeypointLayoutsTest, Body25B) {
  ExpectMapping(KeypointLayout::kBody25B,
                {0, 17, 6, 8, 10, 5, 7, 9, {11, 12}, 12, 14, 16, 11, 13, 15});
}

TEST(KeypointLayoutsTest, Coco18) {
  const std::vector<float> in = HandMadeFrame(KeypointLayout::kCoco18);
  const std::vector<float> out = ToTransmomo15(KeypointLayout::kCoco18, 1, in.data());
  for (int j = 0; j < 8; ++j) ExpectJoint(out, j, j);
  ExpectJoint(out, 8, 8, 11);
  for (int j = 9; j < 15; ++j) ExpectJoint(out, j, j - 1);
}

TEST(KeypointLayoutsTest, Coco17) {
  ExpectMapping(KeypointLayout::kCoco17,
                {0, {5, 6}, 6, 8, 10, 5, 7, 9, {11, 12}, 12, 14, 16, 11, 13, 15});
}

TEST(KeypointLayoutsTest, MediaPipe33) {
  ExpectMapping(KeypointLayout::kMediaPipe33,
                {0, {11, 12}, 12, 14, 16, 11, 13, 15, {23, 24}, 24, 26, 28, 23, 25, 27});
}

TEST(KeypointLayoutsTest, DerivedJointIsMissingWhenAnEndIsMissing) {
  std::vector<float> in = HandMadeFrame(KeypointLayout::kCoco17);
  in[3 * 6 + 2] = 0.01f;            // right shoulder: too unsure
  in[3 * 11] = in[3 * 11 + 1] = 0;  // left hip at (0, 0)
  const std::vector<float> out = ToTransmomo15(KeypointLayout::kCoco17, 1, in.data());
  for (int ours : {1, 2, 8, 12}) {  // neck, RShoulder, MidHip, LHip
    SCOPED_TRACE(ours);
    EXPECT_EQ(out[3 * ours], 0.f);
    EXPECT_EQ(out[3 * ours + 1], 0.f);
    EXPECT_EQ(out[3 * ours + 2], 0.f);
  }
  ExpectJoint(out, 5, 5);  // the other shoulder is unaffected
}

TEST(KeypointLayoutsTest, FramesAreConvertedIndependently) {
  std::vector<float> two = HandMadeFrame(KeypointLayout::kBody25B);
  std::vector<float> second = HandMadeFrame(KeypointLayout::kBody25B);
  for (size_t i = 0; i < second.size(); i += 3) second[i] += 1000.f;
  two.insert(two.end(), second.begin(), second.end());
  const std::vector<float> out = ToTransmomo15(KeypointLayout::kBody25B, 2, two.data());
  ASSERT_EQ(out.size(), 90u);
  EXPECT_FLOAT_EQ(out[45 + 3 * 1], X(17) + 1000.f);  // frame 1 neck
  EXPECT_FLOAT_EQ(out[45 + 3 * 8], 0.5f * (X(11) + X(12)) + 1000.f);
}

}  // namespace
}  // namespace transmomo::formats
