// formats/openpose_reader.h and openpose_writer.h: folders of BODY_25 / BODY_25B / COCO-18
// frames (order, tracking, layout detection and override, frame size, errors) and the
// BODY_25 writer (contents, round trip, overwrite rules).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "formats/openpose_reader.h"
#include "formats/openpose_writer.h"
#include "tests/formats/body_poses.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

namespace fs = std::filesystem;
using testing::Body25;
using testing::Body25B;
using testing::Coco18;
using testing::MakeTempDir;
using testing::Ours;
using testing::StandingBody;
using testing::WriteFile;

std::string FrameJson(const std::vector<std::vector<float>>& people) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& k : people) {
    list.push_back({{"person_id", {-1}}, {"pose_keypoints_2d", k}, {"face_keypoints_2d", {}}});
  }
  return nlohmann::json{{"version", 1.3}, {"people", list}}.dump();
}

// Frames with a main person walking right and a smaller one standing at the left.
void WriteTwoPeopleFolder(const fs::path& dir, bool body25b, int frames) {
  for (int f = 0; f < frames; ++f) {
    const auto main = StandingBody(200.f + 6.f * f, 300);
    const auto side = StandingBody(-250, 350, 0.5f);
    auto k = [&](const testing::Body& b) { return body25b ? Body25B(b) : Body25(b); };
    // Natural order: "clip_9" before "clip_10" (not lexicographic).
    WriteFile(
        dir / ("clip_" + std::to_string(f) + "_keypoints.json"),
        FrameJson(f % 3 == 0 ? std::vector{k(side), k(main)} : std::vector{k(main), k(side)}));
  }
}

TEST(OpenPoseReaderTest, FollowsTheMainPersonInNaturalFileOrder) {
  const fs::path dir = MakeTempDir();
  WriteTwoPeopleFolder(dir, false, 12);
  WriteFile(dir / "notes.json", "not json at all");  // ignored: *_keypoints.json files exist
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
  EXPECT_EQ(clip->frames, 12);
  EXPECT_EQ(clip->data.size(), 12u * 25 * 3);
  EXPECT_EQ(clip->untracked_frames, 0);
  EXPECT_EQ(clip->multi_person_frames, 12);
  for (int f = 0; f < 12; ++f) {
    EXPECT_FLOAT_EQ(clip->data[f * 75 + 0], 200.f + 6.f * f + 320.f) << f;  // nose x
  }
  // Points reach x = 200 + 66 + 365 = 631, y = 300 + 420 = 720: 1280x720 does not hold
  // y = 720, portrait 720x1280 does.
  EXPECT_EQ(clip->width, 720);
  EXPECT_EQ(clip->height, 1280);
  EXPECT_EQ(clip->fps, 30);

  ReadOptions o;
  o.width = 1000, o.height = 800, o.fps = 24;
  o.tracking.person = 1;
  clip = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->width, 1000);
  EXPECT_EQ(clip->height, 800);
  EXPECT_EQ(clip->fps, 24);
  EXPECT_FLOAT_EQ(clip->data[5 * 75 + 0], -250.f + 160.f);  // the smaller person's nose
}

TEST(OpenPoseReaderTest, DetectsBody25B) {
  const fs::path dir = MakeTempDir();
  WriteTwoPeopleFolder(dir, true, 5);
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25B);
  const std::vector<float> ours = ToOurJoints(*clip).data;
  const std::vector<float> expected = Ours(StandingBody(200.f + 6.f * 2, 300));
  for (int i = 0; i < 45; ++i) EXPECT_FLOAT_EQ(ours[2 * 45 + i], expected[i]) << i;

  // The layout option overrides the detection.
  ReadOptions o;
  o.layout = KeypointLayout::kBody25;
  clip = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
  o.layout = KeypointLayout::kCoco18;
  clip = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("75 numbers"), std::string::npos) << clip.status();
}

TEST(OpenPoseReaderTest, DetectionRuleUsesNeckAndHipMidpoints) {
  const testing::Body b = StandingBody();
  EXPECT_EQ(DetectBody25Variant({{Body25(b)}}), KeypointLayout::kBody25);
  EXPECT_EQ(DetectBody25Variant({{Body25B(b)}}), KeypointLayout::kBody25B);
  // Without ears, eyes and feet (as many real detections): the neck checks still decide.
  std::vector<float> body25 = Body25(b), body25b = Body25B(b);
  for (int j = 15; j < 25; ++j) body25[3 * j + 2] = 0;
  for (int j : {1, 2, 3, 4, 18, 19, 20, 21, 22, 23, 24}) body25b[3 * j + 2] = 0;
  EXPECT_EQ(DetectBody25Variant({{body25}}), KeypointLayout::kBody25);
  EXPECT_EQ(DetectBody25Variant({{body25b}}), KeypointLayout::kBody25B);
  EXPECT_EQ(DetectBody25Variant({{}}), KeypointLayout::kBody25);  // no evidence
}

TEST(OpenPoseReaderTest, Coco18AndJsonFallbackAndEmptyFrames) {
  const fs::path dir = MakeTempDir();
  WriteFile(dir / "000.json", FrameJson({Coco18(StandingBody())}));
  WriteFile(dir / "001.json", FrameJson({}));
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, KeypointLayout::kCoco18);
  EXPECT_EQ(clip->frames, 2);
  EXPECT_EQ(clip->untracked_frames, 1);
  const std::vector<float> ours = ToOurJoints(*clip).data;
  const std::vector<float> expected = Ours(StandingBody());
  for (int i = 0; i < 45; ++i) EXPECT_FLOAT_EQ(ours[i], expected[i]) << i;
  for (int i = 45; i < 90; ++i) EXPECT_EQ(ours[i], 0.f);
  EXPECT_EQ(clip->width, 640);
  EXPECT_EQ(clip->height, 480);
}

TEST(OpenPoseReaderTest, Errors) {
  const fs::path dir = MakeTempDir();
  absl::StatusOr<KeypointClip> clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("no *.json"), std::string::npos) << clip.status();

  EXPECT_EQ(ReadOpenPoseFolder((dir / "absent").string(), {}).status().code(),
            absl::StatusCode::kNotFound);

  WriteFile(dir / "a_000_keypoints.json", FrameJson({Body25(StandingBody())}));
  WriteFile(dir / "a_001_keypoints.json", "{\"people\": [");
  clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("a_001_keypoints.json: not valid JSON"), std::string::npos)
      << clip.status();

  WriteFile(dir / "a_001_keypoints.json", FrameJson({std::vector<float>(42, 1.f)}));
  clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("a_001_keypoints.json"), std::string::npos);
  EXPECT_NE(clip.status().message().find("has 42 numbers"), std::string::npos) << clip.status();

  WriteFile(dir / "a_001_keypoints.json", FrameJson({Coco18(StandingBody())}));
  clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("54 numbers, but earlier frames have 75"),
            std::string::npos)
      << clip.status();

  WriteFile(dir / "a_001_keypoints.json", "{\"version\": 1.3}");
  clip = ReadOpenPoseFolder(dir.string(), {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("no \"people\""), std::string::npos) << clip.status();
}

KeypointClip WalkingClip(int frames) {
  KeypointClip c;
  c.layout = KeypointLayout::kTransmomo15;
  c.width = 1280, c.height = 720, c.fps = 25, c.frames = frames;
  for (int f = 0; f < frames; ++f) {
    std::vector<float> k = Ours(StandingBody(3.3337f * f, 0.25f * f), 0.7f + 0.01f * f);
    c.data.insert(c.data.end(), k.begin(), k.end());
  }
  return c;
}

TEST(OpenPoseWriterTest, WritesOpenPoseJson) {
  const std::vector<float> ours = Ours(StandingBody(0.12345f, 0), 0.654321f);
  const nlohmann::json j = OpenPoseFrameJson(ours.data());
  EXPECT_EQ(j["version"], 1.3);
  ASSERT_EQ(j["people"].size(), 1u);
  const nlohmann::json& p = j["people"][0];
  EXPECT_EQ(p["person_id"], nlohmann::json({-1}));
  ASSERT_EQ(p["pose_keypoints_2d"].size(), 75u);
  EXPECT_DOUBLE_EQ(p["pose_keypoints_2d"][0].get<double>(), 320.123);
  EXPECT_DOUBLE_EQ(p["pose_keypoints_2d"][2].get<double>(), 0.654321);
  for (int i = 45; i < 75; ++i) EXPECT_EQ(p["pose_keypoints_2d"][i], 0) << i;
  for (const char* key : {"face_keypoints_2d", "hand_left_keypoints_2d", "hand_right_keypoints_2d",
                          "pose_keypoints_3d", "face_keypoints_3d", "hand_left_keypoints_3d",
                          "hand_right_keypoints_3d"}) {
    EXPECT_EQ(p[key], nlohmann::json::array()) << key;
  }
  const std::vector<float> nothing(45, 0.f);
  EXPECT_EQ(OpenPoseFrameJson(nothing.data())["people"], nlohmann::json::array());
}

TEST(OpenPoseWriterTest, RoundTripsThroughTheReader) {
  const fs::path dir = MakeTempDir() / "walker";
  KeypointClip clip = WalkingClip(14);
  for (int i = 0; i < 45; ++i) clip.data[3 * 45 + i] = 0;  // frame 3: nobody
  clip.data[5 * 45 + 3 * 7 + 2] = 0;                       // frame 5: no left wrist
  ASSERT_TRUE(WriteOpenPoseFolder(clip, dir.string()).ok());
  EXPECT_TRUE(fs::exists(dir / "walker_000000000000_keypoints.json"));
  EXPECT_TRUE(fs::exists(dir / "walker_000000000013_keypoints.json"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".json") << e.path();  // no temporaries left
  }
  EXPECT_EQ(files, 14);

  ReadOptions o;
  o.width = 1280, o.height = 720, o.fps = 25;
  absl::StatusOr<KeypointClip> back = ReadOpenPoseFolder(dir.string(), o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, KeypointLayout::kBody25);
  EXPECT_EQ(back->frames, 14);
  EXPECT_EQ(back->untracked_frames, 1);
  const std::vector<float> ours = ToOurJoints(*back).data;
  const std::vector<float> expected = ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  ASSERT_EQ(ours.size(), expected.size());
  for (size_t i = 0; i < ours.size(); ++i) EXPECT_NEAR(ours[i], expected[i], 1e-3) << i;
}

TEST(OpenPoseWriterTest, OverwriteRules) {
  const fs::path dir = MakeTempDir();
  ASSERT_TRUE(WriteOpenPoseFolder(WalkingClip(6), dir.string(), {"take", false}).ok());
  const absl::Status again = WriteOpenPoseFolder(WalkingClip(3), dir.string(), {"take", false});
  EXPECT_EQ(again.code(), absl::StatusCode::kAlreadyExists) << again;
  EXPECT_TRUE(WriteOpenPoseFolder(WalkingClip(3), dir.string(), {"other", false}).ok());

  ASSERT_TRUE(WriteOpenPoseFolder(WalkingClip(3), dir.string(), {"take", true}).ok());
  absl::StatusOr<std::vector<std::string>> take = ListFiles(dir.string(), "_keypoints.json");
  ASSERT_TRUE(take.ok());
  int taken = 0;
  for (const std::string& f : *take)
    taken += fs::path(f).filename().string().rfind("take_", 0) == 0;
  EXPECT_EQ(taken, 3);  // the 3 stale frames of the longer take are gone
  EXPECT_FALSE(fs::exists(dir / "take_000000000005_keypoints.json"));

  KeypointClip bad = WalkingClip(2);
  bad.data.pop_back();
  EXPECT_EQ(WriteOpenPoseFolder(bad, (dir / "bad").string()).code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace transmomo::formats
