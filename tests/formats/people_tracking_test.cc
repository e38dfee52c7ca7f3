// formats/people_tracking.h: every person tracked through crossings (the same size, the same
// height, one hidden behind the other), people entering, leaving and coming back (the gap rule),
// the numbering (track k is TrackPerson's person k), one person without gate, bad input.
#include "formats/people_tracking.h"

#include <gtest/gtest.h>

#include <vector>

#include "formats/keypoint_clip.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

using testing::Figure;

constexpr int kJoints = 15;

// The track's joint 0 x in frame f (0 where not seen), and whether it is seen there.
float X(const PersonTrack& t, int64_t f) { return t.data[(f - t.first_frame) * kJoints * 3]; }
bool Seen(const PersonTrack& t, int64_t f) { return t.chosen[f - t.first_frame] >= 0; }

// Two people of one size at one height walk toward each other and pass: A from the left, B from
// the right, 12 px a frame each, their poses the same shape. Around the middle they overlap
// completely, and in frames [hide_from, hide_to) only the one in front (A) is detected. The
// detector lists them in alternating order.
std::vector<Candidates> Passing(int frames, int hide_from = -1, int hide_to = -1) {
  std::vector<Candidates> out;
  for (int f = 0; f < frames; ++f) {
    const std::vector<float> a = Figure(kJoints, 100.f + 12.f * f, 100);
    const std::vector<float> b = Figure(kJoints, 100.f + 12.f * (frames - 1) - 12.f * f, 100);
    if (f >= hide_from && f < hide_to) {
      out.push_back({a});
    } else {
      out.push_back(f % 2 == 0 ? Candidates{a, b} : Candidates{b, a});
    }
  }
  return out;
}

// Each track stays on one person: its x moves one way only.
void ExpectEachTrackMovesOneWay(const TrackedPeople& people) {
  for (const PersonTrack& t : people.tracks) {
    SCOPED_TRACE(t.id);
    float previous = X(t, t.first_frame);
    const float direction = X(t, t.last_frame) - previous;
    for (int64_t f = t.first_frame + 1; f <= t.last_frame; ++f) {
      if (!Seen(t, f)) continue;
      EXPECT_GT((X(t, f) - previous) * direction, 0) << "frame " << f;
      previous = X(t, f);
    }
  }
}

TEST(PeopleTrackingTest, KeepsBothIdentitiesThroughACrossing) {
  auto people = TrackPeople(Passing(41), kJoints);
  ASSERT_TRUE(people.ok()) << people.status();
  ASSERT_EQ(people->tracks.size(), 2u);
  EXPECT_EQ(people->multi_person_frames, 41);
  for (const PersonTrack& t : people->tracks) {
    EXPECT_EQ(t.first_frame, 0);
    EXPECT_EQ(t.last_frame, 40);
    EXPECT_EQ(t.seen_frames, 41);
  }
  ExpectEachTrackMovesOneWay(*people);
}

TEST(PeopleTrackingTest, OneHiddenBehindTheOtherComesBackAsItself) {
  auto people = TrackPeople(Passing(41, 17, 24), kJoints);
  ASSERT_TRUE(people.ok()) << people.status();
  ASSERT_EQ(people->tracks.size(), 2u);
  int hidden = 0;
  for (const PersonTrack& t : people->tracks) {
    EXPECT_EQ(t.first_frame, 0);
    EXPECT_EQ(t.last_frame, 40);
    hidden += t.seen_frames == 41 - 7;
  }
  EXPECT_EQ(hidden, 1);  // B, unseen for the 7 frames
  ExpectEachTrackMovesOneWay(*people);
}

// A stands still; B enters at frame 10, leaves after frame 19 and comes back at frame 20 + gap.
std::vector<Candidates> ComingBack(int gap) {
  std::vector<Candidates> out;
  for (int f = 0; f < 40 + gap; ++f) {
    Candidates c = {Figure(kJoints, 100, 100)};
    const bool b_here = (f >= 10 && f < 20) || f >= 20 + gap;
    if (b_here) c.push_back(Figure(kJoints, 600, 100, 0.8f));
    out.push_back(c);
  }
  return out;
}

TEST(PeopleTrackingTest, APersonBackWithinTheGapIsOneTrackAndLaterANewOne) {
  auto soon = TrackPeople(ComingBack(10), kJoints);
  ASSERT_TRUE(soon.ok()) << soon.status();
  ASSERT_EQ(soon->tracks.size(), 2u);
  EXPECT_EQ(soon->tracks[1].first_frame, 10);  // entered later: after the first frame's people
  EXPECT_EQ(soon->tracks[1].last_frame, 49);
  EXPECT_EQ(soon->tracks[1].seen_frames, 10 + 20);

  PeopleTrackingOptions o;
  o.max_gap_frames = 30;
  auto late = TrackPeople(ComingBack(31), kJoints, o);
  ASSERT_TRUE(late.ok()) << late.status();
  ASSERT_EQ(late->tracks.size(), 3u);
  EXPECT_EQ(late->tracks[1].first_frame, 10);
  EXPECT_EQ(late->tracks[1].last_frame, 19);
  EXPECT_EQ(late->tracks[2].first_frame, 51);
  auto exactly = TrackPeople(ComingBack(30), kJoints, o);  // 30 frames unseen: still one track
  ASSERT_TRUE(exactly.ok());
  EXPECT_EQ(exactly->tracks.size(), 2u);
}

TEST(PeopleTrackingTest, TrackKIsThePersonTrackPersonFollowsAsK) {
  // Three people from the first frame, listed in another order than their size, and one that
  // enters later.
  std::vector<Candidates> frames;
  for (int f = 0; f < 20; ++f) {
    Candidates c = {Figure(kJoints, 100 + f, 100, 0.8f), Figure(kJoints, 400 - f, 100, 1.2f),
                    Figure(kJoints, 700, 100, 1.0f)};
    if (f >= 5) c.insert(c.begin(), Figure(kJoints, 1000, 100, 1.5f));
    frames.push_back(c);
  }
  auto people = TrackPeople(frames, kJoints);
  ASSERT_TRUE(people.ok()) << people.status();
  ASSERT_EQ(people->tracks.size(), 4u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    TrackingOptions o;
    o.person = k;
    auto one = TrackPerson(frames, kJoints, o);
    ASSERT_TRUE(one.ok()) << one.status();
    EXPECT_EQ(people->tracks[k].chosen, one->chosen);
    EXPECT_EQ(people->tracks[k].data, one->data);
  }
  EXPECT_EQ(people->tracks[3].first_frame, 5);      // the largest, but it came later
  EXPECT_EQ(people->tracks[3].chosen.size(), 15u);  // frames 5-19
  EXPECT_EQ(people->tracks[3].data.size(), 15u * kJoints * 3);
}

// A reader's clip (ClipFromCandidates) lists the tracks, and a person number past the first
// frame's people follows someone who appears later.
TEST(PeopleTrackingTest, AReaderFollowsAPersonWhoAppearsLater) {
  std::vector<Candidates> frames;
  for (int f = 0; f < 20; ++f) {
    Candidates c = {Figure(kJoints, 100 + f, 100)};
    if (f >= 8) c.push_back(Figure(kJoints, 600 - f, 100, 0.9f));
    frames.push_back(c);
  }
  ReadOptions o;
  o.width = 1280, o.height = 720;
  auto main = ClipFromCandidates(KeypointLayout::kTransmomo15, frames, o);
  ASSERT_TRUE(main.ok()) << main.status();
  ASSERT_EQ(main->people.size(), 2u);
  EXPECT_EQ(main->people[1].track, 1);
  EXPECT_EQ(main->people[1].first_frame, 8);
  EXPECT_EQ(main->people[1].seen_frames, 12);
  o.tracking.person = 1;
  std::vector<int> chosen;
  auto later = ClipFromCandidates(KeypointLayout::kTransmomo15, frames, o, &chosen);
  ASSERT_TRUE(later.ok()) << later.status();
  EXPECT_EQ(later->untracked_frames, 8);
  EXPECT_EQ(later->data[0], 0.f);  // not there yet
  EXPECT_FLOAT_EQ(later->data[8 * kJoints * 3], 600 - 8);
  EXPECT_EQ(chosen[7], -1);
  EXPECT_EQ(chosen[8], 1);
  o.tracking.person = 2;
  auto none = ClipFromCandidates(KeypointLayout::kTransmomo15, frames, o);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("show 2 people"), std::string::npos) << none.status();
}

// AsScene: a clip of one person is a scene of one (track 0 over every frame, seen where it was
// tracked); a scene stays as it is.
TEST(PeopleTrackingTest, AClipOfOnePersonIsASceneOfOne) {
  KeypointClip one;
  one.layout = KeypointLayout::kTransmomo15;
  one.frames = 4, one.width = 640, one.height = 480, one.fps = 30;
  one.data.assign(4 * kJoints * 3, 1.f);
  one.untracked_frames = 1;
  const KeypointClip scene = AsScene(one);
  ASSERT_EQ(scene.everyone.size(), 1u);
  ASSERT_EQ(scene.people.size(), 1u);
  EXPECT_EQ(scene.people[0].last_frame, 3);
  EXPECT_EQ(scene.people[0].seen_frames, 3);
  EXPECT_EQ(scene.everyone[0].data, one.data);
  EXPECT_TRUE(scene.everyone[0].people.empty());
  EXPECT_EQ(AsScene(scene).everyone.size(), 1u);  // already a scene
}

TEST(PeopleTrackingTest, OnePersonIsOneTrackWithoutGateOrGap) {
  std::vector<Candidates> frames;
  for (int f = 0; f < 100; ++f) {
    if (f >= 20 && f < 70) {
      frames.push_back({});  // 50 frames without anyone
    } else {
      // A jump the gate would refuse between two people.
      frames.push_back({Figure(kJoints, f < 50 ? 100.f : 900.f, 100)});
    }
  }
  auto people = TrackPeople(frames, kJoints);
  ASSERT_TRUE(people.ok()) << people.status();
  ASSERT_EQ(people->tracks.size(), 1u);
  EXPECT_EQ(people->tracks[0].seen_frames, 50);
  EXPECT_EQ(people->tracks[0].first_frame, 0);
  EXPECT_EQ(people->tracks[0].last_frame, 99);
  EXPECT_EQ(people->multi_person_frames, 0);
}

TEST(PeopleTrackingTest, NoPeopleNoTracksAndBadInputIsRefused) {
  auto none = TrackPeople({{}, {}}, kJoints);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->tracks.empty());
  auto bad = TrackPeople({{Figure(kJoints, 0, 0)}, {std::vector<float>(10, 1.f)}}, kJoints);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("frame 1 candidate 0 has 10 numbers"), std::string::npos)
      << bad.status();
  EXPECT_FALSE(TrackPeople({}, 0).ok());
}

}  // namespace
}  // namespace transmomo::formats
