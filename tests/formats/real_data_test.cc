// Real OpenPose output from $TRANSMOMO_DATA/keypoints2d (default <source>/../shared/data):
// frame counts, layout detection (BODY_25 vs BODY_25B), that the tracked person is the main
// one and never jumps between people, and the treadmill clip's hands (read, at the wrists,
// through the POSE_KEYPOINT and OpenPose writers). Skips when the data folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "formats/openpose_reader.h"
#include "formats/openpose_writer.h"
#include "formats/people_tracking.h"
#include "formats/person_tracking.h"
#include "formats/pose_keypoint.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

std::string KeypointsDir(const std::string& relative) {
  return testing::DataDir() + "/keypoints2d/" + relative;
}

#define SKIP_WITHOUT(dir)                                                               \
  if (!std::filesystem::is_directory(dir)) {                                            \
    GTEST_SKIP() << "real keypoint data not found at " << (dir)                         \
                 << " (set TRANSMOMO_DATA to the shared/data folder to run this test)"; \
  }

constexpr char kTallMan[] = "chriswu_2d_motion_retargeting/examples/tall_man";
constexpr char kTreadmill27[] =
    "deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs/27";
constexpr char kPose2SimCam01[] =
    "pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/"
    "S00_P00_T01_BalancingTrial/pose/cam01_json";

struct Box {
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  double height() const { return y1 - y0; }
};

// Box of the confident points of frame f, joints [0, joints) of our 15.
Box OurBox(const std::vector<float>& ours, int64_t f) {
  Box b;
  for (int j = 0; j < kOurJoints; ++j) {
    const float* p = &ours[(f * kOurJoints + j) * 3];
    if (IsMissing(p[0], p[1], p[2])) continue;
    b.x0 = std::min<double>(b.x0, p[0]), b.x1 = std::max<double>(b.x1, p[0]);
    b.y0 = std::min<double>(b.y0, p[1]), b.y1 = std::max<double>(b.y1, p[1]);
  }
  return b;
}

// Largest mid-hip move between consecutive frames that both have it, over the median height of
// the person's box.
double LargestMidHipJump(const KeypointClip& clip) {
  const std::vector<float> ours = ToOurJoints(clip).data;
  std::vector<double> heights;
  for (int64_t f = 0; f < clip.frames; ++f) {
    const Box b = OurBox(ours, f);
    if (b.x1 >= b.x0) heights.push_back(b.height());
  }
  if (heights.empty()) return 1e30;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double height = heights[heights.size() / 2];
  double largest = 0;
  for (int64_t f = 1; f < clip.frames; ++f) {
    const float* a = &ours[((f - 1) * kOurJoints + 8) * 3];
    const float* b = &ours[(f * kOurJoints + 8) * 3];
    if (IsMissing(a[0], a[1], a[2]) || IsMissing(b[0], b[1], b[2])) continue;
    largest = std::max(largest, std::hypot(double(a[0]) - b[0], double(a[1]) - b[1]) / height);
  }
  return largest;
}

// Prints how the person was followed through `clip`: frames, frames with several people,
// untracked frames and the largest mid-hip step (`jump`).
void PrintTracking(const char* name, const KeypointClip& clip, double jump) {
  std::printf(
      "%s: %lld frames, %lld with several people, %lld untracked, largest mid-hip step %.3f "
      "body heights\n",
      name, static_cast<long long>(clip.frames), static_cast<long long>(clip.multi_person_frames),
      static_cast<long long>(clip.untracked_frames), jump);
}

TEST(RealDataTest, TallManIsOnePersonBody25) {
  const std::string dir = KeypointsDir(kTallMan);
  SKIP_WITHOUT(dir);
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir, {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
  EXPECT_EQ(clip->frames, 135);
  EXPECT_EQ(clip->multi_person_frames, 0);
  EXPECT_EQ(clip->untracked_frames, 0);
  EXPECT_LT(LargestMidHipJump(*clip), 0.1);
  std::printf("tall_man: %lld frames, %dx%d guessed, largest mid-hip step %.3f body heights\n",
              static_cast<long long>(clip->frames), clip->width, clip->height,
              LargestMidHipJump(*clip));
}

TEST(RealDataTest, Treadmill27FollowsTheWalker) {
  const std::string dir = KeypointsDir(kTreadmill27);
  SKIP_WITHOUT(dir);
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir, {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
  EXPECT_EQ(clip->frames, 90);
  EXPECT_GE(clip->multi_person_frames, 10);  // 2-3 detections in some frames
  EXPECT_LE(clip->untracked_frames, 2);
  const double jump = LargestMidHipJump(*clip);
  EXPECT_LT(jump, 0.15);
  PrintTracking("treadmill 27", *clip, jump);
}

// Frames of `clip` whose `hand` ([frames, 21, 3]) has at least `points` found points, each
// found point inside the frame.
int FramesWithHand(const KeypointClip& clip, const std::vector<float>& hand, int points) {
  int frames = 0;
  for (int64_t f = 0; f < clip.frames; ++f) {
    int found = 0;
    for (int k = 0; k < 21; ++k) {
      const float* p = &hand[(f * 21 + k) * 3];
      if (IsMissing(p[0], p[1], p[2])) continue;
      ++found;
      EXPECT_TRUE(p[0] >= 0 && p[0] < clip.width && p[1] >= 0 && p[1] < clip.height)
          << "frame " << f << " hand point " << k << " at " << p[0] << ", " << p[1];
    }
    frames += found >= points;
  }
  return frames;
}

TEST(RealDataTest, Treadmill27HasTheWalkersHands) {
  const std::string dir = KeypointsDir(kTreadmill27);
  SKIP_WITHOUT(dir);
  ReadOptions o;
  o.width = 720, o.height = 720, o.fps = 23.976;
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir, o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_EQ(clip->hand_left.size(), 90u * 21 * 3);
  ASSERT_EQ(clip->hand_right.size(), 90u * 21 * 3);
  EXPECT_TRUE(clip->face.empty());  // the files' faces are []
  const int left = FramesWithHand(*clip, clip->hand_left, 5);
  const int right = FramesWithHand(*clip, clip->hand_right, 5);
  EXPECT_GE(left, 60);  // 83 and 68 of 90 frames have 5 or more points of the hand
  EXPECT_GE(right, 60);
  // The hands are the walker's: each hand's root lies near the body's wrist of that side.
  int near = 0, compared = 0;
  for (int64_t f = 0; f < clip->frames; ++f) {
    for (auto [hand, wrist] : {std::pair{&clip->hand_left, 7}, std::pair{&clip->hand_right, 4}}) {
      const float* root = &(*hand)[f * 63];
      const float* w = &clip->data[(f * 25 + wrist) * 3];
      if (IsMissing(root[0], root[1], root[2]) || IsMissing(w[0], w[1], w[2])) continue;
      ++compared;
      near += std::hypot(root[0] - w[0], root[1] - w[1]) < 25;
    }
  }
  EXPECT_GE(compared, 120);
  EXPECT_GE(near, compared * 9 / 10);
  std::printf(
      "treadmill 27: hands in %d (left) and %d (right) of 90 frames; %d of %d hand roots "
      "within 25 px of the wrist\n",
      left, right, near, compared);

  // Through POSE_KEYPOINT (pixels, as read) and back: the same hands.
  const std::string path = (testing::MakeTempDir() / "t27.pose.json").string();
  ASSERT_TRUE(WritePoseKeypointFile(*clip, path).ok());
  absl::StatusOr<nlohmann::json> j = ReadJsonFile(path);
  ASSERT_TRUE(j.ok()) << j.status();
  absl::StatusOr<KeypointClip> back = ParsePoseKeypoint(*j, path, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_FALSE(back->normalized_input);
  ASSERT_EQ(back->hand_left.size(), clip->hand_left.size());
  for (size_t i = 0; i < clip->hand_left.size(); i += 3) {
    const bool missing =
        IsMissing(clip->hand_left[i], clip->hand_left[i + 1], clip->hand_left[i + 2]);
    EXPECT_NEAR(back->hand_left[i], missing ? 0.f : clip->hand_left[i], 1e-3) << i;
  }
  // Through an OpenPose folder and back: the 25 joints and the hands as they were.
  const std::string folder = (testing::MakeTempDir() / "t27").string();
  ASSERT_TRUE(WriteOpenPoseFolder(*clip, folder).ok());
  back = ReadOpenPoseFolder(folder, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, KeypointLayout::kBody25);
  ASSERT_EQ(back->data.size(), clip->data.size());
  ASSERT_EQ(back->hand_right.size(), clip->hand_right.size());
  for (size_t i = 0; i < clip->data.size(); ++i) {
    if (IsMissing(clip->data[i / 3 * 3], clip->data[i / 3 * 3 + 1], clip->data[i / 3 * 3 + 2])) {
      continue;
    }
    EXPECT_NEAR(back->data[i], clip->data[i], 1e-3) << i;
  }
  for (size_t i = 0; i < clip->hand_right.size(); i += 3) {
    if (IsMissing(clip->hand_right[i], clip->hand_right[i + 1], clip->hand_right[i + 2])) continue;
    EXPECT_NEAR(back->hand_right[i], clip->hand_right[i], 1e-3) << i;
    EXPECT_NEAR(back->hand_right[i + 2], clip->hand_right[i + 2], 1e-5) << i;
  }
}

TEST(RealDataTest, Pose2SimIsBody25BAndFollowsTheMainPerson) {
  const std::string dir = KeypointsDir(kPose2SimCam01);
  SKIP_WITHOUT(dir);
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir, {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25B);
  EXPECT_EQ(clip->frames, 100);
  EXPECT_GE(clip->multi_person_frames, 90);  // a second person in most frames
  EXPECT_LE(clip->untracked_frames, 2);
  EXPECT_EQ(clip->width, 1080);  // the video is 1080x1920 (portrait)
  EXPECT_EQ(clip->height, 1920);
  // The second person stands at the far left (x < 120 px) and is about 460 px tall; the
  // participant is about 800 px tall, right of x = 250.
  const std::vector<float> ours = ToOurJoints(*clip).data;
  int checked = 0;
  for (int64_t f = 0; f < clip->frames; ++f) {
    const Box b = OurBox(ours, f);
    if (b.x1 < b.x0) continue;
    ++checked;
    EXPECT_GT(b.x1, 300) << "frame " << f;
  }
  EXPECT_GE(checked, 98);
  const double jump = LargestMidHipJump(*clip);
  EXPECT_LT(jump, 0.15);

  ReadOptions second;
  second.tracking.person = 1;
  absl::StatusOr<KeypointClip> other = ReadOpenPoseFolder(dir, second);
  ASSERT_TRUE(other.ok()) << other.status();
  const std::vector<float> theirs = ToOurJoints(*other).data;
  for (int64_t f = 0; f < other->frames; ++f) {
    const Box b = OurBox(theirs, f);
    if (b.x1 >= b.x0) {
      EXPECT_LT(b.x1, 130) << "frame " << f;
    }
  }
  EXPECT_LE(other->untracked_frames, 2);
  std::printf("pose2sim cam01, person 1: %lld untracked\n",
              static_cast<long long>(other->untracked_frames));
  PrintTracking("pose2sim cam01", *clip, jump);
}

TEST(RealDataTest, EveryCameraAndClipLoads) {
  const std::string root = testing::DataDir() + "/keypoints2d";
  SKIP_WITHOUT(root);
  const std::string p2s =
      "pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/"
      "S00_P00_T01_BalancingTrial/pose/";
  struct Case {
    std::string dir;
    KeypointLayout layout;
    int64_t frames;
  };
  const Case cases[] = {
      {"chriswu_2d_motion_retargeting/examples/small_man", KeypointLayout::kBody25, 121},
      {"chriswu_2d_motion_retargeting/examples/model", KeypointLayout::kBody25, 121},
      {"deep_motion_editing_treadmill/style_transfer/data/treadmill/json_inputs/32",
       KeypointLayout::kBody25, 90},
      {p2s + "cam02_json", KeypointLayout::kBody25B, 100},
      {p2s + "cam03_json", KeypointLayout::kBody25B, 100},
      {p2s + "cam04_json", KeypointLayout::kBody25B, 100},
  };
  for (const Case& c : cases) {
    const std::string dir = KeypointsDir(c.dir);
    if (!std::filesystem::is_directory(dir)) continue;
    SCOPED_TRACE(dir);
    absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir, {});
    ASSERT_TRUE(clip.ok()) << clip.status();
    EXPECT_EQ(clip->layout, c.layout);
    EXPECT_EQ(clip->frames, c.frames);
    EXPECT_LT(LargestMidHipJump(*clip), 0.15);
    EXPECT_LE(clip->untracked_frames, 2);
    std::printf("%s: %lld frames, %s, %lld with several people, %lld untracked\n", c.dir.c_str(),
                static_cast<long long>(clip->frames), LayoutName(clip->layout),
                static_cast<long long>(clip->multi_person_frames),
                static_cast<long long>(clip->untracked_frames));
  }
}

// Every person of the real multi-person clips tracked (people_tracking.h): track 0 is the person
// the single-person reader follows (TrackPerson, person 0) in every frame it finds them.
TEST(RealDataTest, TrackZeroOfEveryPersonIsTheMainPerson) {
  const std::string p2s =
      "pose2sim_demo/Pose2Sim/S00_Demo_BatchSession/S00_P00_SingleParticipant/"
      "S00_P00_T01_BalancingTrial/pose/";
  int clips = 0;
  for (const std::string& relative : {std::string(kTreadmill27), std::string(kPose2SimCam01),
                                     p2s + "cam02_json", p2s + "cam03_json", p2s + "cam04_json"}) {
    const std::string dir = KeypointsDir(relative);
    if (!std::filesystem::is_directory(dir)) continue;
    SCOPED_TRACE(relative);
    absl::StatusOr<std::vector<std::string>> files = ListFiles(dir, ".json");
    ASSERT_TRUE(files.ok()) << files.status();
    std::vector<Candidates> frames;
    for (const std::string& f : *files) {
      absl::StatusOr<nlohmann::json> j = ReadJsonFile(f);
      ASSERT_TRUE(j.ok()) << j.status();
      absl::StatusOr<Candidates> people = ParseOpenPoseFrame(*j, f);
      ASSERT_TRUE(people.ok()) << people.status();
      frames.push_back(*std::move(people));
    }
    constexpr int kJoints = 25;  // BODY_25 and BODY_25B
    absl::StatusOr<TrackedPeople> people = TrackPeople(frames, kJoints);
    absl::StatusOr<TrackedPerson> main = TrackPerson(frames, kJoints, {});
    ASSERT_TRUE(people.ok()) << people.status();
    ASSERT_TRUE(main.ok()) << main.status();
    ASSERT_FALSE(people->tracks.empty());
    const PersonTrack& zero = people->tracks[0];
    int64_t agree = 0, followed = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      if (main->chosen[f] < 0) continue;
      ++followed;
      const int64_t at = static_cast<int64_t>(f) - zero.first_frame;
      agree += at >= 0 && at < static_cast<int64_t>(zero.chosen.size()) &&
               zero.chosen[at] == main->chosen[f];
    }
    EXPECT_EQ(agree, followed);
    std::printf("%s: %zu tracks;", relative.c_str(), people->tracks.size());
    for (const PersonTrack& t : people->tracks) {
      std::printf(" %d: frames %lld-%lld (%lld seen)", t.id, static_cast<long long>(t.first_frame),
                  static_cast<long long>(t.last_frame), static_cast<long long>(t.seen_frames));
    }
    std::printf("; track 0 = the main person in %lld of %lld frames\n",
                static_cast<long long>(agree), static_cast<long long>(followed));
    ++clips;
  }
  if (clips == 0) GTEST_SKIP() << "no real multi-person clip found under " << testing::DataDir();
}

}  // namespace
}  // namespace transmomo::formats
