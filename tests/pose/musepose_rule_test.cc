// pose/musepose_rule.h: MusePose's alignment with parts. The calibration frame as the still
// changes nothing; a still with hands twice the size scales the hands by MusePose's
// scale_hand ((2 + arm + forearm) / 3); the face is not aligned; missing points stay missing.
#include "pose/musepose_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/pose/test_figures.h"

namespace transmomo::pose {
namespace {

// How far the figure leans each frame (LeaningFigure).
constexpr float kLean = 2.0f;

// n points per frame at `size` around joint `anchor`, point 0 on it.
std::vector<float> Around(const std::vector<float>& joints, int64_t frames, int anchor, int n,
                          float size) {
  return PointsAround(joints, frames, anchor, n, 0.5f, 1.0f,
                      [size](int i) { return i == 0 ? 0.0f : size; });
}

BodyParts PartsOf(const std::vector<float>& joints, int64_t frames, float hand) {
  BodyParts p;
  p.frames = frames;
  p.head = Around(joints, frames, 0, formats::kHeadPoints, 5);
  p.feet = Around(joints, frames, 14, formats::kFootPoints, 6);
  p.hand_left = Around(joints, frames, 7, formats::kHandPoints, hand);
  p.hand_right = Around(joints, frames, 4, formats::kHandPoints, hand);
  p.face = Around(joints, frames, 0, formats::kFacePoints, 9);
  p.face_points = formats::kFacePoints;
  return p;
}

void ExpectNear(const std::vector<float>& a, const std::vector<float>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-3) << what << " value " << i;
}

TEST(MusePoseRuleTest, TheCalibrationFrameAsTheStillChangesNothing) {
  const int64_t frames = 5;
  const std::vector<float> walk = LeaningFigure(frames, kLean);
  const BodyParts parts = PartsOf(walk, frames, 12);
  BodyParts still = PartsOf(walk, 1, 12);
  const AlignedPose out = MusePoseAlign(walk.data(), frames, parts, walk.data(), still, 0);
  ExpectNear(out.joints, walk, "joints");
  ExpectNear(out.parts.head, parts.head, "head");
  ExpectNear(out.parts.feet, parts.feet, "feet");
  ExpectNear(out.parts.hand_left, parts.hand_left, "left hand");
  ExpectNear(out.parts.face, parts.face, "face");
}

TEST(MusePoseRuleTest, HandsTwiceTheSizeScaleByMusePosesHandRatio) {
  const int64_t frames = 3;
  const std::vector<float> walk = LeaningFigure(frames, kLean);
  const BodyParts parts = PartsOf(walk, frames, 12);
  const BodyParts still = PartsOf(walk, 1, 24);  // same body, hands twice the size
  const AlignedPose out = MusePoseAlign(walk.data(), frames, parts, walk.data(), still, 0);
  const float s = (2.0f + 1 + 1) / 3;
  for (int64_t t = 0; t < frames; ++t) {
    const float* w = &walk[(t * kJoints + 7) * 2];
    for (int i = 0; i < formats::kHandPoints; ++i) {
      const float* p = &parts.hand_left[(t * 21 + i) * 3];
      const float* q = &out.parts.hand_left[(t * 21 + i) * 3];
      EXPECT_NEAR(q[0] - w[0], s * (p[0] - w[0]), 1e-3) << "frame " << t << " point " << i;
      EXPECT_NEAR(q[1] - w[1], s * (p[1] - w[1]), 1e-3) << "frame " << t << " point " << i;
    }
  }
  ExpectNear(out.parts.face, parts.face, "face (not aligned)");
}

TEST(MusePoseRuleTest, MissingPointsStayMissing) {
  const int64_t frames = 2;
  const std::vector<float> walk = LeaningFigure(frames, kLean);
  BodyParts parts = PartsOf(walk, frames, 12);
  for (int k = 0; k < 3; ++k) parts.hand_right[(1 * 21 + 4) * 3 + k] = 0;
  std::vector<float> longer = walk;  // a still with longer forearms moves the hands
  for (int j : {4, 7}) longer[j * 2 + 1] += 20;
  const AlignedPose out =
      MusePoseAlign(walk.data(), frames, parts, longer.data(), PartsOf(longer, 1, 12), 0);
  EXPECT_EQ(out.parts.hand_right[(1 * 21 + 4) * 3 + 2], 0);
  EXPECT_EQ(out.parts.hand_right[(1 * 21 + 4) * 3], 0);
  EXPECT_NE(out.parts.hand_right[(1 * 21 + 5) * 3 + 1], parts.hand_right[(1 * 21 + 5) * 3 + 1]);
}

}  // namespace
}  // namespace transmomo::pose
