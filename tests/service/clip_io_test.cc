// The client's clip files (client/clip_io.h): our JSON format round trip, its errors, and
// OpenPose JSON folders (largest person, frames without people, frame-size guess).
#include "client/clip_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace transmomo::client {
namespace {

std::string TempDir(const std::string& tag) {
  auto dir = std::filesystem::temp_directory_path() /
             ("transmomo-clipio-" + tag + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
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
  j["format"] = "other";
  EXPECT_FALSE(ParseClipJson(j, "clip.json").ok());
}

TEST(ClipIoTest, OpenPoseFolderTakesTheLargestPerson) {
  const std::string dir = TempDir("openpose");
  auto person = [](float x0, float scale) {
    std::vector<float> k(75, 0.f);
    for (int i = 0; i < 25; ++i)
      k[3 * i] = x0 + scale * i, k[3 * i + 1] = 10 + scale * i, k[3 * i + 2] = 0.9f;
    return nlohmann::json{{"pose_keypoints_2d", k}};
  };
  std::ofstream(dir + "/clip_000000000000_keypoints.json")
      << nlohmann::json{{"people", {person(0, 1), person(100, 20)}}}.dump();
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
  OpenPoseOptions o;
  o.width = 1000, o.height = 800, o.fps = 24;
  clip = LoadClip(dir, o);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(clip->width, 1000);
  EXPECT_EQ(clip->fps, 24);
}

}  // namespace
}  // namespace transmomo::client
