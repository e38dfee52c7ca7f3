// formats/person_tracking.h: main-person ranking, following a person through crossings and
// list reorderings, ignoring spurious detections, the gate, `person`, frames without people.
#include "formats/person_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

using testing::Figure;

constexpr int kJoints = 15;

float JointX(const TrackedPerson& t, int64_t frame, int joint) {
  return t.data[(frame * kJoints + joint) * 3];
}

TEST(PersonTrackingTest, ScoreAndDistance) {
  // Bounding box 140 x 280 px, every confidence 0.5.
  const std::vector<float> a = Figure(kJoints, 5, 5, 1, 0.5f);
  EXPECT_NEAR(MainPersonScore(a.data(), kJoints), 140.0 * 280.0 * 0.5, 1e-6);
  std::vector<float> half = a;
  for (int j = 8; j < kJoints; ++j) half[3 * j + 2] = 0;  // 8 joints left: box 70 x 140
  EXPECT_NEAR(MainPersonScore(half.data(), kJoints), 70.0 * 140.0 * 0.5 * 8 / 15, 1e-6);

  std::vector<float> moved = a;
  for (int j = 0; j < kJoints; ++j) moved[3 * j] += 30, moved[3 * j + 1] += 40;  // 50 px
  EXPECT_NEAR(PoseDistance(a.data(), moved.data(), kJoints), 50.0 / std::hypot(140.0, 280.0), 1e-9);
  std::vector<float> none = moved;
  for (int j = 0; j < kJoints; ++j) none[3 * j + 2] = 0;
  EXPECT_TRUE(std::isinf(PoseDistance(a.data(), none.data(), kJoints)));
}

// Person A (taller) walks right, B (farther back, lower in the image) walks left; their boxes
// overlap most around frame 10, and the detector lists them in alternating order.
std::vector<Candidates> Crossing(int frames) {
  std::vector<Candidates> out;
  for (int f = 0; f < frames; ++f) {
    std::vector<float> a = Figure(kJoints, 100.f + 20.f * f, 100, 1.2f);
    std::vector<float> b = Figure(kJoints, 500.f - 20.f * f, 200, 1.0f);
    out.push_back(f % 2 == 0 ? Candidates{a, b} : Candidates{b, a});
  }
  return out;
}

TEST(PersonTrackingTest, FollowsTheMainPersonThroughACrossing) {
  absl::StatusOr<TrackedPerson> t = TrackPerson(Crossing(20), kJoints, {});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->untracked_frames, 0);
  EXPECT_EQ(t->multi_person_frames, 20);
  for (int f = 0; f < 20; ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(t->chosen[f], f % 2 == 0 ? 0 : 1);
    EXPECT_FLOAT_EQ(JointX(*t, f, 0), 100.f + 20.f * f);
  }
}

TEST(PersonTrackingTest, PersonOneFollowsTheSecond) {
  TrackingOptions o;
  o.person = 1;
  absl::StatusOr<TrackedPerson> t = TrackPerson(Crossing(20), kJoints, o);
  ASSERT_TRUE(t.ok()) << t.status();
  for (int f = 0; f < 20; ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(t->chosen[f], f % 2 == 0 ? 1 : 0);
    EXPECT_FLOAT_EQ(JointX(*t, f, 0), 500.f - 20.f * f);
  }
  o.person = 2;
  absl::StatusOr<TrackedPerson> missing = TrackPerson(Crossing(20), kJoints, o);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("only 2"), std::string::npos) << missing.status();
}

TEST(PersonTrackingTest, IgnoresSpuriousDetectionsAndDoesNotJump) {
  // A small, very confident spurious detection: 3 points far to the right.
  std::vector<float> spurious(kJoints * 3, 0.f);
  for (int j = 0; j < 3; ++j) {
    spurious[3 * j] = 900.f + 5.f * j, spurious[3 * j + 1] = 50.f + 5.f * j;
    spurious[3 * j + 2] = 1.f;
  }
  std::vector<Candidates> frames;
  for (int f = 0; f < 8; ++f) {
    const std::vector<float> person = Figure(kJoints, 100.f + 5.f * f, 100, 1, 0.6f);
    if (f == 4) {
      frames.push_back({spurious});  // the person is not detected: only the spurious one
    } else {
      frames.push_back({spurious, person});
    }
  }
  absl::StatusOr<TrackedPerson> t = TrackPerson(frames, kJoints, {});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->untracked_frames, 1);
  EXPECT_EQ(t->multi_person_frames, 7);
  for (int f = 0; f < 8; ++f) {
    SCOPED_TRACE(f);
    if (f == 4) {
      EXPECT_EQ(t->chosen[f], -1);
      for (int i = 0; i < kJoints * 3; ++i) EXPECT_EQ(t->data[f * kJoints * 3 + i], 0.f);
    } else {
      EXPECT_EQ(t->chosen[f], 1);
      EXPECT_FLOAT_EQ(JointX(*t, f, 0), 100.f + 5.f * f);
    }
  }
}

TEST(PersonTrackingTest, AFragmentOnThePersonIsNotFollowed) {
  // Frame 1: the detector swaps the person's legs (joints 9-14 move by 150 px) and also
  // reports a 4-joint fragment lying exactly on the person's arm.
  const std::vector<float> person = Figure(kJoints, 100, 100);
  std::vector<float> swapped = person;
  for (int j = 9; j < kJoints; ++j) swapped[3 * j] += 150;
  std::vector<float> fragment(kJoints * 3, 0.f);
  for (int j = 2; j < 6; ++j) std::copy(&person[3 * j], &person[3 * j + 3], &fragment[3 * j]);
  std::vector<Candidates> frames = {{person}, {fragment, swapped}, {person}};
  absl::StatusOr<TrackedPerson> t = TrackPerson(frames, kJoints, {});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->chosen, (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(t->untracked_frames, 0);
  // Without the shared-joints rule the fragment (distance 0) would win.
  TrackingOptions any;
  any.min_shared = 0;
  t = TrackPerson(frames, kJoints, any);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->chosen[1], 0);
}

TEST(PersonTrackingTest, GateRejectsAFarCandidate) {
  // A second person far away (x 900) makes this a multi-person clip, where the gate applies.
  std::vector<Candidates> frames = {{Figure(kJoints, 100, 100), Figure(kJoints, 900, 100)},
                                    {Figure(kJoints, 220, 100)}};
  // Moved 120 px; the previous diagonal is hypot(140, 280) = 313 px: distance 0.38.
  absl::StatusOr<TrackedPerson> t = TrackPerson(frames, kJoints, {});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->chosen[1], 0);
  TrackingOptions tight;
  tight.gate = 0.3;
  t = TrackPerson(frames, kJoints, tight);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->chosen[1], -1);
  EXPECT_EQ(t->untracked_frames, 1);
}

TEST(PersonTrackingTest, SinglePersonClipKeepsEveryDetectionHoweverFarItMoves) {
  // Nobody else is ever seen: a jump of 800 px (a detector glitch or a cut) is still them.
  std::vector<Candidates> frames = {
      {Figure(kJoints, 100, 100)}, {Figure(kJoints, 900, 100)}, {Figure(kJoints, 104, 100)}};
  TrackingOptions tight;
  tight.gate = 0.3;
  absl::StatusOr<TrackedPerson> t = TrackPerson(frames, kJoints, tight);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->chosen, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(t->untracked_frames, 0);
}

TEST(PersonTrackingTest, FramesWithoutPeople) {
  std::vector<float> empty_pose(kJoints * 3, 0.f);  // a "person" with no confident point
  std::vector<Candidates> frames = {
      {}, {empty_pose}, {Figure(kJoints, 100, 100)}, {}, {Figure(kJoints, 104, 100)}};
  absl::StatusOr<TrackedPerson> t = TrackPerson(frames, kJoints, {});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->chosen, (std::vector<int>{-1, -1, 0, -1, 0}));
  EXPECT_EQ(t->untracked_frames, 3);
  EXPECT_EQ(t->multi_person_frames, 0);
  EXPECT_FLOAT_EQ(JointX(*t, 4, 0), 104.f);
  EXPECT_EQ(JointX(*t, 3, 0), 0.f);

  absl::StatusOr<TrackedPerson> nobody = TrackPerson({{}, {}}, kJoints, {});
  ASSERT_TRUE(nobody.ok());
  EXPECT_EQ(nobody->untracked_frames, 2);
  TrackingOptions second;
  second.person = 1;
  EXPECT_FALSE(TrackPerson({{}, {}}, kJoints, second).ok());
}

TEST(PersonTrackingTest, RejectsWrongCandidateSize) {
  absl::StatusOr<TrackedPerson> t = TrackPerson({{std::vector<float>(10, 1.f)}}, kJoints, {});
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.status().message().find("10 numbers"), std::string::npos) << t.status();
}

}  // namespace
}  // namespace transmomo::formats
