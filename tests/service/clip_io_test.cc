// The client's clip files (client/clip_io.h): our JSON format round trip, its errors,
// OpenPose JSON folders (main person, frames without people, frame-size guess), the
// dispatch of LoadClip over every format, LoadOptions, ToOurJoints, and the OpenPose / NumPy
// writers read back through LoadClip.
#include "client/clip_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace transmomo::client {
namespace {

std::string TempDir(const std::string& tag) {
  auto dir = std::filesystem::temp_directory_path() /
             ("transmomo-clipio-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// One person of an OpenPose frame file: 25 BODY_25 points (x0 + scale i, 10 + scale i), 0.9.
nlohmann::json OpenPosePerson(float x0, float scale) {
  std::vector<float> k(75, 0.f);
  for (int i = 0; i < 25; ++i)
    k[3 * i] = x0 + scale * i, k[3 * i + 1] = 10 + scale * i, k[3 * i + 2] = 0.9f;
  return nlohmann::json{{"pose_keypoints_2d", k}};
}

TEST(ClipIoTest, OurFormatRoundTrips) {
  ClipFile c;
  c.layout = "coco17";
  c.joints = 17;
  c.width = 1920, c.height = 1080, c.fps = 25, c.frames = 2;
  for (int i = 0; i < 2 * 17; ++i) {
    c.data.insert(c.data.end(), {100.25f + i, 50.5f + i, 0.875f});
  }
  auto parsed = ParseClipJson(ClipToJson(c), "mem");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->layout, "coco17");
  EXPECT_EQ(parsed->joints, 17);
  EXPECT_EQ(parsed->frames, 2);
  EXPECT_EQ(parsed->width, 1920);
  EXPECT_EQ(parsed->data, c.data);
}

TEST(ClipIoTest, OurFormatErrors) {
  nlohmann::json j = {{"format", "transmomo.keypoints/1"},
                      {"layout", "body25"},
                      {"width", 10},
                      {"height", 10},
                      {"fps", 30},
                      {"frames", {{{1, 2, 1}}}}};
  auto bad = ParseClipJson(j, "clip.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("25 joints"), std::string::npos) << bad.status();
  j["layout"] = "mystery";
  EXPECT_FALSE(ParseClipJson(j, "clip.json").ok());
  // Frame size and rate: the server refuses them, so reading the file does too, and says why.
  j["layout"] = "coco17";
  j["frames"] = nlohmann::json::array();
  ASSERT_TRUE(ParseClipJson(j, "clip.json").ok()) << ParseClipJson(j, "clip.json").status();
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"width", 0}, {"height", -4}, {"fps", 0}, {"fps", -3.5}, {"fps", "30"}}) {
    nlohmann::json k = j;
    k[key] = value;
    auto refused = ParseClipJson(k, "clip.json");
    ASSERT_FALSE(refused.ok()) << key << " " << value.dump();
    EXPECT_NE(refused.status().message().find("\"" + key + "\" must be"), std::string::npos)
        << refused.status();
  }
  j["format"] = "other";
  EXPECT_FALSE(ParseClipJson(j, "clip.json").ok());
}

TEST(ClipIoTest, OpenPoseFolderTakesTheMainPerson) {
  const std::string dir = TempDir("openpose");
  std::ofstream(dir + "/clip_000000000000_keypoints.json")
      << nlohmann::json{{"people", {OpenPosePerson(0, 1), OpenPosePerson(100, 20)}}}.dump();
  std::ofstream(dir + "/clip_000000000001_keypoints.json")
      << nlohmann::json{{"people", nlohmann::json::array()}}.dump();
  std::ofstream(dir + "/notes.json") << "{}";  // ignored: *_keypoints.json files exist
  auto clip = LoadClip(dir, {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, "body25");
  EXPECT_EQ(clip->frames, 2);
  EXPECT_FLOAT_EQ(clip->data[3 * 1], 120.f);  // the larger person's joint 1
  EXPECT_FLOAT_EQ(clip->data[75 + 2], 0.f);   // no people: missing
  EXPECT_EQ(clip->width, 1280);  // max x 580, max y 490: the smallest standard size is 1280x720
  EXPECT_EQ(clip->height, 720);
  LoadOptions o;
  o.width = 1000, o.height = 800, o.fps = 24;
  clip = LoadClip(dir, o);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->width, 1000);
  EXPECT_EQ(clip->fps, 24);
}

// A walking figure in our 15 joints: joint j at (300 + 4 f + 9 j, 100 + 25 j).
ClipFile Walker(int frames) {
  ClipFile c;
  c.width = 1280, c.height = 720, c.fps = 25, c.frames = frames;
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 15; ++j) {
      c.data.insert(c.data.end(), {300.25f + 4.f * f + 9.f * j, 100.5f + 25.f * j, 0.85f});
    }
  }
  return c;
}

void ExpectSameJoints(const ClipFile& a, const ClipFile& b, float tolerance) {
  ASSERT_EQ(a.frames, b.frames);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (size_t i = 0; i < a.data.size(); ++i) {
    if (i % 3 == 2) continue;  // confidence: compared by the callers where it is kept
    EXPECT_NEAR(a.data[i], b.data[i], tolerance) << i;
  }
}

TEST(ClipIoTest, OurFormatAcceptsTheNewLayoutNames) {
  ClipFile c;
  c.layout = "mediapipe33";
  c.joints = 33;
  c.width = 640, c.height = 480, c.fps = 30, c.frames = 1;
  c.data.assign(33 * 3, 0.5f);
  nlohmann::json j = ClipToJson(c);
  j["layout"] = "MediaPipe33";
  auto parsed = ParseClipJson(j, "mem");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->layout, "mediapipe33");
  EXPECT_EQ(parsed->joints, 33);
  EXPECT_EQ(LayoutJoints("body25b"), 25);
  EXPECT_EQ(LayoutJoints("coco18"), 18);
  EXPECT_EQ(LayoutJoints("nope"), 0);
}

TEST(ClipIoTest, ValidateAndToOurJoints) {
  ClipFile coco;
  coco.layout = "coco17";
  coco.joints = 17;
  coco.width = 640, coco.height = 480, coco.fps = 30, coco.frames = 1;
  for (int j = 0; j < 17; ++j)
    coco.data.insert(coco.data.end(), {10.f * j + 10, 5.f * j + 5, 0.9f});
  ASSERT_TRUE(ValidateClip(coco).ok());
  const ClipFile ours = ToOurJoints(coco);
  EXPECT_EQ(ours.layout, "transmomo15");
  EXPECT_EQ(ours.joints, 15);
  EXPECT_EQ(ours.frames, 1);
  EXPECT_EQ(ours.width, 640);
  ASSERT_EQ(ours.data.size(), 45u);
  EXPECT_FLOAT_EQ(ours.data[3 * 1], 0.5f * (60.f + 70.f));  // neck: between the shoulders
  EXPECT_FLOAT_EQ(ours.data[3 * 2], 70.f);                  // right shoulder = COCO 6

  ClipFile bad = coco;
  bad.data.pop_back();
  EXPECT_FALSE(ValidateClip(bad).ok());
  EXPECT_EQ(ToOurJoints(bad).frames, 0);
  bad = coco;
  bad.layout = "body26";
  EXPECT_FALSE(ValidateClip(bad).ok());
  bad = coco;
  bad.joints = 25;
  EXPECT_FALSE(ValidateClip(bad).ok());
}

TEST(ClipIoTest, OpenPoseWriterRoundTripsThroughLoadClip) {
  const std::string dir = TempDir("write-openpose") + "/walker";
  const ClipFile walker = Walker(10);
  ASSERT_TRUE(WriteOpenPoseFolder(walker, dir, false).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/walker_000000000009_keypoints.json"));
  const absl::Status again = WriteOpenPoseFolder(walker, dir, false);
  EXPECT_EQ(again.code(), absl::StatusCode::kAlreadyExists) << again;
  ASSERT_TRUE(WriteOpenPoseFolder(walker, dir, true).ok());

  LoadOptions o;
  o.width = 1280, o.height = 720, o.fps = 25;
  auto back = LoadClip(dir, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, "body25");
  EXPECT_EQ(back->joints, 25);
  const ClipFile ours = ToOurJoints(*back);
  ExpectSameJoints(ours, walker, 1e-3f);
  EXPECT_NEAR(ours.data[2], 0.85f, 1e-6);

  ClipFile broken = walker;
  broken.joints = 17;
  EXPECT_EQ(WriteOpenPoseFolder(broken, dir + "2", false).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ClipIoTest, NpyWriterRoundTripsThroughLoadClip) {
  const std::string path = TempDir("write-npy") + "/walker.npy";
  const ClipFile walker = Walker(6);
  ASSERT_TRUE(WriteNpy(walker, path).ok());
  LoadOptions o;
  o.fps = 25;
  auto back = LoadClip(path, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, "transmomo15");
  EXPECT_EQ(back->fps, 25);
  EXPECT_EQ(back->width, 640);  // guessed: max (446, 450)
  EXPECT_EQ(back->height, 480);
  ExpectSameJoints(*back, walker, 0.f);
  EXPECT_EQ(back->data[2], 1.f);  // .npy stores no confidence
}

TEST(ClipIoTest, LoadClipDispatchesOnContent) {
  const std::string dir = TempDir("dispatch");
  // COCO results: two images.
  nlohmann::json coco = nlohmann::json::array();
  for (int id : {4, 3}) {
    std::vector<float> k;
    for (int j = 0; j < 17; ++j) k.insert(k.end(), {100.f + id + 5 * j, 50.f + 10 * j, 0.7f});
    coco.push_back({{"image_id", id}, {"category_id", 1}, {"keypoints", k}, {"score", 0.9}});
  }
  std::ofstream(dir + "/coco.json") << coco.dump();
  auto clip = LoadClip(dir + "/coco.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, "coco17");
  EXPECT_EQ(clip->frames, 2);
  EXPECT_FLOAT_EQ(clip->data[0], 103.f);  // image 3 first

  // MediaPipe landmarks.
  nlohmann::json pose = nlohmann::json::array();
  for (int k = 0; k < 33; ++k) pose.push_back({{"x", 0.4 + 0.005 * k}, {"y", 0.1 + 0.02 * k}});
  std::ofstream(dir + "/mp.json") << nlohmann::json{
      {"width", 200},
      {"height", 100},
      {"frames", {pose, pose, pose}}}.dump();
  clip = LoadClip(dir + "/mp.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, "mediapipe33");
  EXPECT_EQ(clip->joints, 33);
  EXPECT_EQ(clip->frames, 3);
  EXPECT_EQ(clip->width, 200);
  EXPECT_NEAR(clip->data[0], 80.f, 1e-4);

  // One OpenPose frame file.
  std::vector<float> body(75, 0.f);
  for (int j = 0; j < 25; ++j)
    body[3 * j] = 200 + 3 * j, body[3 * j + 1] = 40 + 9 * j, body[3 * j + 2] = 0.8f;
  std::ofstream(dir + "/frame_keypoints.json")
      << nlohmann::json{{"people", {{{"pose_keypoints_2d", body}}}}}.dump();
  clip = LoadClip(dir + "/frame_keypoints.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, "body25");
  EXPECT_EQ(clip->frames, 1);

  // Unknown shapes and broken files.
  std::ofstream(dir + "/other.json") << "{\"hello\": 1}";
  clip = LoadClip(dir + "/other.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("accepted:"), std::string::npos) << clip.status();
  EXPECT_NE(clip.status().message().find("MediaPipe"), std::string::npos);
  std::ofstream(dir + "/broken.json") << "[1, 2";
  clip = LoadClip(dir + "/broken.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("not valid JSON"), std::string::npos);
  std::ofstream(dir + "/bad.npy") << "not numpy";
  EXPECT_FALSE(LoadClip(dir + "/bad.npy", {}).ok());
  EXPECT_EQ(LoadClip(dir + "/absent.json", {}).status().code(), absl::StatusCode::kNotFound);
}

TEST(ClipIoTest, LoadOptionsLayoutAndPerson) {
  const std::string dir = TempDir("options");
  for (int f = 0; f < 3; ++f) {
    std::ofstream(dir + "/c_00000000000" + std::to_string(f) + "_keypoints.json") << nlohmann::json{
        {"people", {OpenPosePerson(0 + f, 2), OpenPosePerson(300 + f, 20)}}}.dump();
  }
  LoadOptions o;
  o.person = 1;
  auto clip = LoadClip(dir, o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FLOAT_EQ(clip->data[75 * 2 + 3], 2.f + 2.f);  // frame 2, joint 1 of the smaller one
  o.person = 2;
  EXPECT_FALSE(LoadClip(dir, o).ok());
  o.person = 0;
  o.layout = "BODY25B";
  clip = LoadClip(dir, o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, "body25b");
  o.layout = "coco17";
  EXPECT_FALSE(LoadClip(dir, o).ok());
  o.layout = "sideways";
  clip = LoadClip(dir, o);
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("unknown layout"), std::string::npos);
}

}  // namespace
}  // namespace transmomo::client
