// pose/part_transfer.h: a body moved by a similarity (turn, scale, shift) carries every part
// by the same similarity; a forearm turned alone turns its hand about the wrist; the target's
// own hand size sets the hands' scale; missing points and absent parts stay so; robust lengths.
#include "pose/part_transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/pose/test_figures.h"

namespace transmomo::pose {
namespace {

// How far the figure leans each frame (LeaningFigure).
constexpr float kLean = 0.5f;

// n points per frame scattered around `anchor` joint of `joints`, confidence 0.9.
std::vector<float> PointsAround(const std::vector<float>& joints, int64_t frames, int anchor, int n,
                                float spread) {
  return pose::PointsAround(joints, frames, anchor, n, 0.7f, 0.9f,
                            [spread](int i) { return spread * (1 + 0.1f * i); });
}

BodyParts PartsOf(const std::vector<float>& joints, int64_t frames) {
  BodyParts p;
  p.frames = frames;
  p.head = PointsAround(joints, frames, 0, formats::kHeadPoints, 6);
  p.feet = PointsAround(joints, frames, 14, formats::kFootPoints, 8);
  p.hand_left = PointsAround(joints, frames, 7, formats::kHandPoints, 10);
  // The hand's point 0 is its wrist: put it on the body's wrist, as detectors nearly do.
  for (int64_t t = 0; t < frames; ++t) {
    p.hand_left[t * 63] = joints[(t * kJoints + 7) * 2];
    p.hand_left[t * 63 + 1] = joints[(t * kJoints + 7) * 2 + 1];
  }
  p.face = PointsAround(joints, frames, 0, formats::kFacePoints, 12);
  p.face_points = formats::kFacePoints;
  return p;
}

struct Similarity {
  float angle = 0, scale = 1, dx = 0, dy = 0;
  void Apply(float* x, float* y) const {
    const float c = std::cos(angle) * scale, s = std::sin(angle) * scale;
    const float nx = c * *x - s * *y + dx, ny = s * *x + c * *y + dy;
    *x = nx, *y = ny;
  }
};

void ExpectMovedBy(const std::vector<float>& in, const std::vector<float>& out, const Similarity& m,
                   const char* part) {
  ASSERT_EQ(in.size(), out.size()) << part;
  for (size_t i = 0; i < in.size(); i += 3) {
    float x = in[i], y = in[i + 1];
    if (in[i + 2] == 0) {
      EXPECT_EQ(out[i + 2], 0) << part << " point " << i / 3 << " was missing";
      continue;
    }
    m.Apply(&x, &y);
    EXPECT_NEAR(out[i], x, 1e-2) << part << " point " << i / 3;
    EXPECT_NEAR(out[i + 1], y, 1e-2) << part << " point " << i / 3;
    EXPECT_EQ(out[i + 2], in[i + 2]) << part << " keeps its confidence";
  }
}

TEST(PartTransferTest, ABodyMovedByASimilarityCarriesEveryPartByIt) {
  const int64_t frames = 12;
  const std::vector<float> source = LeaningFigure(frames, kLean);
  const BodyParts parts = PartsOf(source, frames);
  const Similarity m{0.5f, 1.7f, 300, -20};
  std::vector<float> moved = source;
  for (size_t i = 0; i < moved.size(); i += 2) m.Apply(&moved[i], &moved[i + 1]);
  const BodyParts out = TransferParts(parts, source.data(), moved.data(), frames, {});
  ExpectMovedBy(parts.head, out.head, m, "head");
  ExpectMovedBy(parts.feet, out.feet, m, "feet");
  ExpectMovedBy(parts.hand_left, out.hand_left, m, "left hand");
  ExpectMovedBy(parts.face, out.face, m, "face");
  EXPECT_TRUE(out.hand_right.empty()) << "a part the source has none of stays empty";
  EXPECT_EQ(out.face_points, 68);
}

TEST(PartTransferTest, AForearmTurnedAloneTurnsItsHandAboutTheWrist) {
  const int64_t frames = 4;
  const std::vector<float> source = LeaningFigure(frames, kLean);
  const BodyParts parts = PartsOf(source, frames);
  std::vector<float> moved = source;
  for (int64_t t = 0; t < frames; ++t) {  // the left wrist a quarter turn about the elbow
    float* elbow = &moved[(t * kJoints + 6) * 2];
    float* wrist = &moved[(t * kJoints + 7) * 2];
    const float dx = wrist[0] - elbow[0], dy = wrist[1] - elbow[1];
    wrist[0] = elbow[0] - dy, wrist[1] = elbow[1] + dx;
  }
  const BodyParts out = TransferParts(parts, source.data(), moved.data(), frames, {});
  for (int64_t t = 0; t < frames; ++t) {
    const float* sw = &source[(t * kJoints + 7) * 2];
    const float* mw = &moved[(t * kJoints + 7) * 2];
    for (int i = 0; i < formats::kHandPoints; ++i) {
      const float* p = &parts.hand_left[(t * 21 + i) * 3];
      const float* q = &out.hand_left[(t * 21 + i) * 3];
      EXPECT_NEAR(q[0] - mw[0], -(p[1] - sw[1]), 1e-3) << "frame " << t << " point " << i;
      EXPECT_NEAR(q[1] - mw[1], p[0] - sw[0], 1e-3) << "frame " << t << " point " << i;
    }
  }
  ExpectMovedBy(parts.face, out.face, {}, "face (its head did not move)");
}

TEST(PartTransferTest, TheTargetsOwnHandSizeSetsTheHandsScale) {
  const int64_t frames = 6;
  const std::vector<float> source = LeaningFigure(frames, kLean);
  const BodyParts parts = PartsOf(source, frames);
  const float source_hand = HandSize(parts);
  ASSERT_GT(source_hand, 5);
  const BodyParts same =
      TransferParts(parts, source.data(), source.data(), frames, {2.5f * source_hand});
  BodyParts as_out;
  as_out.frames = frames;
  as_out.hand_left = same.hand_left;
  EXPECT_NEAR(HandSize(as_out), 2.5f * source_hand, 1e-2 * source_hand);
  // The rest of the body keeps its size (its limbs did not change).
  ExpectMovedBy(parts.face, same.face, {}, "face");
}

TEST(PartTransferTest, MissingPointsStayMissingAndAreNeverInvented) {
  const int64_t frames = 3;
  const std::vector<float> source = LeaningFigure(frames, kLean);
  BodyParts parts = PartsOf(source, frames);
  for (int k = 0; k < 3; ++k) parts.hand_left[(1 * 21 + 8) * 3 + k] = 0;  // frame 1, index tip
  for (size_t i = 0; i < 21 * 3; ++i) parts.hand_left[2 * 63 + i] = 0;    // frame 2: no hand
  std::vector<float> moved = source;
  for (float& v : moved) v += 5;
  const BodyParts out = TransferParts(parts, source.data(), moved.data(), frames, {});
  EXPECT_EQ(out.hand_left[(1 * 21 + 8) * 3 + 2], 0);
  EXPECT_EQ(out.hand_left[(1 * 21 + 8) * 3], 0);
  for (size_t i = 0; i < 21 * 3; ++i) EXPECT_EQ(out.hand_left[2 * 63 + i], 0) << i;
  EXPECT_NEAR(out.hand_left[(1 * 21 + 9) * 3], parts.hand_left[(1 * 21 + 9) * 3] + 5, 1e-3);
}

TEST(PartTransferTest, RobustLengthIsTheUpperQuartileAndHandSizeNeedsAHand) {
  EXPECT_EQ(RobustLength({}), 0);
  EXPECT_EQ(RobustLength({4, 1, 3, 2, 5}), 4);
  BodyParts none;
  none.frames = 2;
  EXPECT_EQ(HandSize(none), 0);
}

}  // namespace
}  // namespace transmomo::pose
