// Refilling missing points from the joints seen in their frames (model/seen_joint_fill.h) and
// its place in the keypoint preparation: a joint hidden for long is found from the joints tied
// to it where its own track's fill goes astray, a short gap keeps (nearly) its own fill, seen
// points and frames where nothing was seen are left alone, and the result does not depend on
// the coordinates' unit.
#include "model/seen_joint_fill.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/keypoint_preparation.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

// A dancing figure seen from the front swaying 150 px left and right every 60 frames:
// [frames, 15, 2] pixels (300 px per metre, y down; the body about 500 px tall).
std::vector<float> SwayingDancer(int64_t frames) {
  SyntheticOptions o;
  o.style = SyntheticStyle::kDance;
  o.frames = frames;
  const auto p3 = SynthesizeMotion(BodyShape{}, o);
  std::vector<float> xy(frames * kNumJoints * 2);
  for (int64_t f = 0; f < frames; ++f) {
    const double sway = 150.0 * std::sin(2 * M_PI * static_cast<double>(f) / 60.0);
    for (int j = 0; j < kNumJoints; ++j) {
      const int64_t i = f * kNumJoints + j;
      xy[i * 2] = static_cast<float>(800.0 + sway + 300.0 * p3[i * 3]);
      xy[i * 2 + 1] = static_cast<float>(600.0 - 300.0 * p3[i * 3 + 1]);
    }
  }
  return xy;
}

// The clip as a detector gives it with `hidden` (frame, joint) points missing.
Keypoints2d Detected(const std::vector<float>& xy, int64_t frames,
                     const std::vector<std::pair<int64_t, int>>& hidden) {
  Keypoints2d k;
  k.frames = frames;
  k.xy = xy;
  k.confidence.assign(frames * kNumJoints, 0.9f);
  for (const auto& [f, j] : hidden) {
    k.confidence[f * kNumJoints + j] = 0;
    k.xy[(f * kNumJoints + j) * 2] = 0;
    k.xy[(f * kNumJoints + j) * 2 + 1] = 0;
  }
  return k;
}

// RMS distance, pixels, between `a` and `b` over the `points`.
double RmsOver(const std::vector<float>& a, const std::vector<float>& b,
               const std::vector<std::pair<int64_t, int>>& points) {
  double sum = 0;
  for (const auto& [f, j] : points) {
    const int64_t i = (f * kNumJoints + j) * 2;
    sum += std::pow(a[i] - b[i], 2) + std::pow(a[i + 1] - b[i + 1], 2);
  }
  return std::sqrt(sum / static_cast<double>(points.size()));
}

std::vector<float> Prepared(const Keypoints2d& k, bool fill_from_seen_joints) {
  PrepareOptions o = ServingPrepareOptions();
  o.fill_from_seen_joints = fill_from_seen_joints;
  auto prepared = PrepareKeypointRows(k, o);
  EXPECT_TRUE(prepared.ok()) << prepared.status();
  return prepared.ok() ? prepared->xy : std::vector<float>{};
}

TEST(SeenJointFillTest, AHipHiddenForLongIsFoundFromTheJointsSeen) {
  const int64_t frames = 180;
  const auto truth = SwayingDancer(frames);
  std::vector<std::pair<int64_t, int>> hidden;
  for (int64_t f = 40; f < 120; ++f) hidden.push_back({f, kRHip});
  const auto k = Detected(truth, frames, hidden);
  const double own = RmsOver(Prepared(k, false), truth, hidden);
  const double refilled = RmsOver(Prepared(k, true), truth, hidden);
  // The track's own fill is a curve through the gap's ends: the sway (150 px) is lost.
  EXPECT_GT(own, 40.0);
  // The other hip and the torso move with it.
  EXPECT_LT(refilled, 0.2 * own);
  EXPECT_LT(refilled, 10.0);
}

TEST(SeenJointFillTest, AShortGapKeepsNearlyItsOwnFill) {
  const int64_t frames = 120;
  const auto truth = SwayingDancer(frames);
  const std::vector<std::pair<int64_t, int>> hidden = {{50, kRWrist}, {51, kRWrist}};
  const auto k = Detected(truth, frames, hidden);
  const auto own = Prepared(k, false);
  const auto refilled = Prepared(k, true);
  // Within 3 px of it (0.6 % of the body's height), and within 1 % of the height of the truth.
  EXPECT_LT(RmsOver(refilled, own, hidden), 3.0);
  EXPECT_LT(RmsOver(refilled, truth, hidden), 5.0);
}

TEST(SeenJointFillTest, SeenPointsAndFramesWithNothingSeenAreLeftAlone) {
  const int64_t frames = 90;
  auto xy = SwayingDancer(frames);
  std::vector<char> seen(frames * kNumJoints, 1);
  int64_t expected = 0;
  for (int64_t f = 20; f < 60; ++f) {  // the left arm hidden for 40 frames
    for (int j : {kLElbow, kLWrist}) {
      seen[f * kNumJoints + j] = 0;
      ++expected;
    }
  }
  for (int64_t f = 70; f < 75; ++f) {  // nobody seen for 5 frames
    for (int j = 0; j < kNumJoints; ++j) seen[f * kNumJoints + j] = 0;
  }
  const auto before = xy;
  EXPECT_EQ(FillFromSeenJoints(&xy, seen, frames), expected);
  int64_t changed = 0;
  for (int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      const int64_t i = (f * kNumJoints + j) * 2;
      const bool same = xy[i] == before[i] && xy[i + 1] == before[i + 1];
      if (seen[f * kNumJoints + j] || (f >= 70 && f < 75)) {
        EXPECT_TRUE(same) << "frame " << f << " joint " << kJointNames[j];
      } else {
        changed += !same;
      }
    }
  }
  EXPECT_GT(changed, 0);
}

TEST(SeenJointFillTest, AJointHiddenWhileTheBodyTurnsIsFoundFromTheJointsAroundIt) {
  // A still pose turned about its mid-hip in the image plane, 1.5 degrees a frame (a cartwheel):
  // every offset between two joints turns with it, so an offset carried across a gap cuts the
  // arc's chord; a joint's place in the frame of two others stays the same.
  const int64_t frames = 120;
  const auto still = SwayingDancer(1);
  std::vector<float> xy(frames * kNumJoints * 2);
  const float cx = still[kMidHip * 2], cy = still[kMidHip * 2 + 1];
  for (int64_t f = 0; f < frames; ++f) {
    const double a = M_PI / 4 * std::sin(2 * M_PI * static_cast<double>(f) / 60.0);
    for (int j = 0; j < kNumJoints; ++j) {
      const double x = still[j * 2] - cx, y = still[j * 2 + 1] - cy;
      xy[(f * kNumJoints + j) * 2] = static_cast<float>(cx + x * std::cos(a) - y * std::sin(a));
      xy[(f * kNumJoints + j) * 2 + 1] = static_cast<float>(cy + x * std::sin(a) + y * std::cos(a));
    }
  }
  std::vector<std::pair<int64_t, int>> hidden;
  for (int64_t f = 30; f < 70; ++f) hidden.push_back({f, kRElbow});
  const auto k = Detected(xy, frames, hidden);
  const double own = RmsOver(Prepared(k, false), xy, hidden);
  const double refilled = RmsOver(Prepared(k, true), xy, hidden);
  EXPECT_GT(own, 30.0);  // pixels; the body is about 500 px tall
  EXPECT_LT(refilled, 2.0);
}

TEST(SeenJointFillTest, TheUnitDoesNotMatter) {
  const int64_t frames = 120;
  const auto pixels = SwayingDancer(frames);
  std::vector<char> seen(frames * kNumJoints, 1);
  for (int64_t f = 30; f < 90; ++f) seen[f * kNumJoints + kLKnee] = 0;
  std::vector<float> normalized(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i) normalized[i] = pixels[i] / 1920.0f;
  auto a = pixels, b = normalized;
  FillFromSeenJoints(&a, seen, frames);
  FillFromSeenJoints(&b, seen, frames);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i] * 1920.0f, a[i], 0.05f) << i;
}

}  // namespace
}  // namespace transmomo
