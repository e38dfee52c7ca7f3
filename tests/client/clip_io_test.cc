// The client's clip files (client/cli/clip_io.h): our JSON format round trip (hands and face
// included), its errors, OpenPose JSON folders (main person, frames without people,
// frame-size guess), the dispatch of LoadClip over every format (POSE_KEYPOINT and
// COCO-WholeBody included), LoadOptions, ToOurJoints, and the OpenPose / POSE_KEYPOINT /
// NumPy writers read back through LoadClip.
#include "client/cli/clip_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "formats/transmomo_json.h"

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
  formats::KeypointClip c;
  c.layout = formats::KeypointLayout::kCoco17;
  c.width = 1920, c.height = 1080, c.fps = 25, c.frames = 2;
  for (int i = 0; i < 2 * 17; ++i) {
    c.data.insert(c.data.end(), {100.25f + i, 50.5f + i, 0.875f});
  }
  auto parsed = formats::ParseTransmomoJson(formats::TransmomoJson(c), "mem");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->layout, formats::KeypointLayout::kCoco17);
  EXPECT_EQ(formats::JointCount(parsed->layout), 17);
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
  auto bad = formats::ParseTransmomoJson(j, "clip.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("25 joints"), std::string::npos) << bad.status();
  j["layout"] = "mystery";
  EXPECT_FALSE(formats::ParseTransmomoJson(j, "clip.json").ok());
  // Frame size and rate: the server refuses them, so reading the file does too, and says why.
  j["layout"] = "coco17";
  j["frames"] = nlohmann::json::array();
  ASSERT_TRUE(formats::ParseTransmomoJson(j, "clip.json").ok())
      << formats::ParseTransmomoJson(j, "clip.json").status();
  for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
           {"width", 0}, {"height", -4}, {"fps", 0}, {"fps", -3.5}, {"fps", "30"}}) {
    nlohmann::json k = j;
    k[key] = value;
    auto refused = formats::ParseTransmomoJson(k, "clip.json");
    ASSERT_FALSE(refused.ok()) << key << " " << value.dump();
    EXPECT_NE(refused.status().message().find("\"" + key + "\" must be"), std::string::npos)
        << refused.status();
  }
  j["format"] = "other";
  EXPECT_FALSE(formats::ParseTransmomoJson(j, "clip.json").ok());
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
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kBody25);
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
formats::KeypointClip Walker(int frames) {
  formats::KeypointClip c;
  c.width = 1280, c.height = 720, c.fps = 25, c.frames = frames;
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 15; ++j) {
      c.data.insert(c.data.end(), {300.25f + 4.f * f + 9.f * j, 100.5f + 25.f * j, 0.85f});
    }
  }
  return c;
}

void ExpectSameJoints(const formats::KeypointClip& a, const formats::KeypointClip& b,
                      float tolerance) {
  ASSERT_EQ(a.frames, b.frames);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (size_t i = 0; i < a.data.size(); ++i) {
    if (i % 3 == 2) continue;  // confidence: compared by the callers where it is kept
    EXPECT_NEAR(a.data[i], b.data[i], tolerance) << i;
  }
}

TEST(ClipIoTest, OurFormatAcceptsTheNewLayoutNames) {
  formats::KeypointClip c;
  c.layout = formats::KeypointLayout::kMediaPipe33;
  c.width = 640, c.height = 480, c.fps = 30, c.frames = 1;
  c.data.assign(33 * 3, 0.5f);
  nlohmann::json j = formats::TransmomoJson(c);
  j["layout"] = "MediaPipe33";
  auto parsed = formats::ParseTransmomoJson(j, "mem");
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->layout, formats::KeypointLayout::kMediaPipe33);
  EXPECT_EQ(formats::JointCount(parsed->layout), 33);
}

TEST(ClipIoTest, ValidateAndToOurJoints) {
  formats::KeypointClip coco;
  coco.layout = formats::KeypointLayout::kCoco17;
  coco.width = 640, coco.height = 480, coco.fps = 30, coco.frames = 1;
  for (int j = 0; j < 17; ++j)
    coco.data.insert(coco.data.end(), {10.f * j + 10, 5.f * j + 5, 0.9f});
  ASSERT_TRUE(formats::ValidateClip(coco).ok());
  const formats::KeypointClip ours = formats::ToOurJoints(coco);
  EXPECT_EQ(ours.layout, formats::KeypointLayout::kTransmomo15);
  EXPECT_EQ(formats::JointCount(ours.layout), 15);
  EXPECT_EQ(ours.frames, 1);
  EXPECT_EQ(ours.width, 640);
  ASSERT_EQ(ours.data.size(), 45u);
  EXPECT_FLOAT_EQ(ours.data[3 * 1], 0.5f * (60.f + 70.f));  // neck: between the shoulders
  EXPECT_FLOAT_EQ(ours.data[3 * 2], 70.f);                  // right shoulder = COCO 6

  formats::KeypointClip bad = coco;
  bad.data.pop_back();
  EXPECT_FALSE(formats::ValidateClip(bad).ok());
  EXPECT_EQ(formats::ToOurJoints(bad).frames, 0);
  bad = coco;
  bad.layout = formats::KeypointLayout::kBody25;  // 17 joints' numbers in a 25-joint layout
  EXPECT_FALSE(formats::ValidateClip(bad).ok());
  EXPECT_EQ(formats::ToOurJoints(bad).frames, 0);
}

TEST(ClipIoTest, OpenPoseWriterRoundTripsThroughLoadClip) {
  const std::string dir = TempDir("write-openpose") + "/walker";
  const formats::KeypointClip walker = Walker(10);
  ASSERT_TRUE(WriteOpenPoseFolder(walker, dir, false).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/walker_000000000009_keypoints.json"));
  const absl::Status again = WriteOpenPoseFolder(walker, dir, false);
  EXPECT_EQ(again.code(), absl::StatusCode::kAlreadyExists) << again;
  ASSERT_TRUE(WriteOpenPoseFolder(walker, dir, true).ok());

  LoadOptions o;
  o.width = 1280, o.height = 720, o.fps = 25;
  auto back = LoadClip(dir, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, formats::KeypointLayout::kBody25);
  EXPECT_EQ(formats::JointCount(back->layout), 25);
  const formats::KeypointClip ours = formats::ToOurJoints(*back);
  ExpectSameJoints(ours, walker, 1e-3f);
  EXPECT_NEAR(ours.data[2], 0.85f, 1e-6);

  formats::KeypointClip broken = walker;
  broken.layout = formats::KeypointLayout::kCoco17;  // 25 joints' numbers
  EXPECT_EQ(WriteOpenPoseFolder(broken, dir + "2", false).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ClipIoTest, NpyWriterRoundTripsThroughLoadClip) {
  const std::string path = TempDir("write-npy") + "/walker.npy";
  const formats::KeypointClip walker = Walker(6);
  ASSERT_TRUE(WriteNpy(walker, path).ok());
  LoadOptions o;
  o.fps = 25;
  auto back = LoadClip(path, o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, formats::KeypointLayout::kTransmomo15);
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
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kCoco17);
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
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kMediaPipe33);
  EXPECT_EQ(formats::JointCount(clip->layout), 33);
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
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kBody25);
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
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kBody25B);
  o.layout = "coco17";
  EXPECT_FALSE(LoadClip(dir, o).ok());
  o.layout = "sideways";
  clip = LoadClip(dir, o);
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("unknown layout"), std::string::npos);
}

// A BODY_25 clip of `frames` frames with both hands and a `face_points` face, pixels of
// 1280x720: point k of frame f of any part at (400 + 5 k + f, 200 + 3 k).
formats::KeypointClip WholeBody(int frames, int face_points) {
  formats::KeypointClip c;
  c.layout = formats::KeypointLayout::kBody25;
  c.width = 1280, c.height = 720, c.fps = 25, c.frames = frames;
  c.face_points = face_points;
  auto fill = [&](std::vector<float>* part, int points, float dx, float c0) {
    for (int f = 0; f < frames; ++f) {
      for (int k = 0; k < points; ++k) {
        part->insert(part->end(), {400.f + 5 * k + f + dx, 200.f + 3 * k, c0});
      }
    }
  };
  fill(&c.data, 25, 0, 0.9f);
  fill(&c.hand_left, 21, 100, 0.6f);
  fill(&c.hand_right, 21, -100, 0.7f);
  fill(&c.face, face_points, 10, 0.5f);
  return c;
}

void ExpectNearAll(const std::vector<float>& a, const std::vector<float>& b, float tolerance,
                   const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tolerance) << what << " " << i;
}

TEST(ClipIoWholeBodyTest, OurFormatCarriesHandsAndFace) {
  formats::KeypointClip c = WholeBody(3, 68);
  c.hand_right[63 + 5] = 0;  // frame 1, point 1 of the right hand: missing
  c.normalized_input = true;
  const nlohmann::json j = formats::TransmomoJson(c, 3);
  ASSERT_TRUE(j.contains("hand_left"));
  ASSERT_EQ(j["hand_left"].size(), 3u);
  ASSERT_EQ(j["hand_left"][0].size(), 21u);
  ASSERT_EQ(j["face"][2].size(), 68u);
  EXPECT_EQ(j["hand_right"][1][1], nlohmann::json({0, 0, 0}));
  EXPECT_EQ(j["normalized_input"], true);
  auto back = formats::ParseTransmomoJson(j, "mem");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, formats::KeypointLayout::kBody25);
  EXPECT_EQ(back->face_points, 68);
  EXPECT_TRUE(back->normalized_input);
  ExpectNearAll(back->data, c.data, 1e-3f, "body");
  ExpectNearAll(back->hand_left, c.hand_left, 1e-3f, "left hand");
  EXPECT_FLOAT_EQ(back->hand_right[63 + 3], 0.f);  // the missing point: [0, 0, 0]
  EXPECT_NEAR(back->hand_right[63 + 6], c.hand_right[63 + 6], 1e-3f);
  ExpectNearAll(back->face, c.face, 1e-3f, "face");
  EXPECT_TRUE(formats::ValidateClip(*back).ok());

  // Without parts the keys are absent, and absent keys read as no parts.
  formats::KeypointClip bare = WholeBody(2, 70);
  bare.hand_left.clear(), bare.hand_right.clear(), bare.face.clear(), bare.face_points = 0;
  const nlohmann::json b = formats::TransmomoJson(bare);
  EXPECT_FALSE(b.contains("hand_left"));
  EXPECT_FALSE(b.contains("face"));
  EXPECT_FALSE(b.contains("normalized_input"));
  back = formats::ParseTransmomoJson(b, "mem");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(back->hand_left.empty());
  EXPECT_TRUE(back->face.empty());
  EXPECT_EQ(back->face_points, 0);
  EXPECT_FALSE(back->normalized_input);
}

TEST(ClipIoWholeBodyTest, OurFormatPartErrors) {
  const nlohmann::json good = formats::TransmomoJson(WholeBody(2, 70));
  auto expect_error = [](const nlohmann::json& j, const std::string& expected) {
    auto clip = formats::ParseTransmomoJson(j, "clip.json");
    ASSERT_FALSE(clip.ok()) << expected;
    EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(clip.status().message().find(expected), std::string::npos) << clip.status();
  };
  nlohmann::json j = good;
  j["hand_left"][1].erase(0);
  expect_error(j, "clip.json: \"hand_left\" frame 1 has 20 points; expected 21");
  j = good;
  j["face"][0].erase(0);
  expect_error(j, "\"face\" frame 0 has 69 points; expected 68 or 70");
  j = good;
  j["hand_right"].erase(0);
  expect_error(j, "\"hand_right\" must be an array of 2 frames");
  j = good;
  j["face"][1][3] = {1, 2};
  expect_error(j, "\"face\" frame 1 point 3 must be [x, y, c]");
  j = good;
  j["normalized_input"] = "yes";
  expect_error(j, "\"normalized_input\" must be true or false");
}

TEST(ClipIoWholeBodyTest, LoadClipReadsTheWholeBodyFormats) {
  const std::string dir = TempDir("whole-body");
  std::vector<float> body18, hand, face;
  for (int k = 0; k < 18; ++k) body18.insert(body18.end(), {0.3f + 0.01f * k, 0.2f + 0.03f * k, 1});
  for (int k = 0; k < 21; ++k) hand.insert(hand.end(), {0.5f + 0.002f * k, 0.5f, 1});
  for (int k = 0; k < 70; ++k) face.insert(face.end(), {0.31f + 0.001f * k, 0.2f, 1});
  // POSE_KEYPOINT, normalized, two frames.
  nlohmann::json person = {{"pose_keypoints_2d", body18},
                           {"face_keypoints_2d", face},
                           {"hand_left_keypoints_2d", hand},
                           {"hand_right_keypoints_2d", nullptr}};
  nlohmann::json frame = {
      {"people", nlohmann::json::array({person})}, {"canvas_width", 1000}, {"canvas_height", 500}};
  std::ofstream(dir + "/comfy.json") << nlohmann::json::array({frame, frame}).dump();
  auto clip = LoadClip(dir + "/comfy.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kCoco18);
  EXPECT_EQ(clip->frames, 2);
  EXPECT_EQ(clip->width, 1000);
  EXPECT_EQ(clip->height, 500);
  EXPECT_TRUE(clip->normalized_input);
  EXPECT_NEAR(clip->data[0], 300.f, 1e-3);
  ASSERT_EQ(clip->hand_left.size(), 2u * 63);
  EXPECT_NEAR(clip->hand_left[1], 250.f, 1e-3);
  EXPECT_TRUE(clip->hand_right.empty());
  EXPECT_EQ(clip->face_points, 70);
  // One frame object alone is a one-frame clip.
  std::ofstream(dir + "/comfy1.json") << frame.dump();
  clip = LoadClip(dir + "/comfy1.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kCoco18);
  EXPECT_EQ(clip->frames, 1);

  // COCO-WholeBody results: 133 points.
  std::vector<float> k133;
  for (int k = 0; k < 133; ++k) k133.insert(k133.end(), {100.f + k, 50.f + 2 * k, 0.8f});
  std::ofstream(dir + "/wb.json")
      << nlohmann::json::array(
             {{{"image_id", 1}, {"category_id", 1}, {"keypoints", k133}, {"score", 0.9}}})
             .dump();
  clip = LoadClip(dir + "/wb.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->layout, formats::KeypointLayout::kBody25);
  EXPECT_EQ(formats::JointCount(clip->layout), 25);
  EXPECT_EQ(clip->face_points, 68);
  EXPECT_FLOAT_EQ(clip->data[19 * 3], 117.f);         // LBigToe = WholeBody 17
  EXPECT_FLOAT_EQ(clip->hand_right[0], 100.f + 112);  // right hand root = WholeBody 112

  // One OpenPose frame file with hands.
  std::vector<float> body25(75, 0.f), hand63(63, 0.f);
  for (int j = 0; j < 25; ++j)
    body25[3 * j] = 200 + 3 * j, body25[3 * j + 1] = 40 + 9 * j, body25[3 * j + 2] = 0.8f;
  for (int j = 0; j < 21; ++j)
    hand63[3 * j] = 300 + j, hand63[3 * j + 1] = 100, hand63[3 * j + 2] = 0.5f;
  std::ofstream(dir + "/one_keypoints.json")
      << nlohmann::json{{"people",
                         nlohmann::json::array({{{"pose_keypoints_2d", body25},
                                                 {"hand_left_keypoints_2d", hand63},
                                                 {"hand_right_keypoints_2d", hand63},
                                                 {"face_keypoints_2d", nlohmann::json::array()}}})}}
             .dump();
  clip = LoadClip(dir + "/one_keypoints.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frames, 1);
  ExpectNearAll(clip->hand_left, hand63, 0, "one frame's hand");
  EXPECT_TRUE(clip->face.empty());

  // A part of the wrong length names the field.
  hand63.pop_back();
  person["hand_left_keypoints_2d"] = hand63;
  frame["people"] = nlohmann::json::array({person});
  std::ofstream(dir + "/bad.json") << nlohmann::json::array({frame}).dump();
  clip = LoadClip(dir + "/bad.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(
      clip.status().message().find("frame 0: people[0].hand_left_keypoints_2d has 62 numbers"),
      std::string::npos)
      << clip.status();
}

TEST(ClipIoWholeBodyTest, WritersKeepHandsAndFaceThroughLoadClip) {
  const std::string dir = TempDir("whole-body-write");
  const formats::KeypointClip c = WholeBody(4, 70);
  // OpenPose folder: the 25 joints, hands and face as they are.
  ASSERT_TRUE(WriteOpenPoseFolder(c, dir + "/op", false).ok());
  LoadOptions o;
  o.width = 1280, o.height = 720, o.fps = 25;
  auto back = LoadClip(dir + "/op", o);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->layout, formats::KeypointLayout::kBody25);
  ExpectNearAll(back->data, c.data, 1e-3f, "body");
  ExpectNearAll(back->hand_left, c.hand_left, 1e-3f, "left hand");
  ExpectNearAll(back->hand_right, c.hand_right, 1e-3f, "right hand");
  ExpectNearAll(back->face, c.face, 1e-3f, "face");

  // POSE_KEYPOINT: pixels, then normalized as the clip was read; confidences become 1.
  for (bool normalized : {false, true}) {
    formats::KeypointClip in = c;
    in.normalized_input = normalized;
    const std::string path = dir + (normalized ? "/n.pose.json" : "/p.pose.json");
    ASSERT_TRUE(WritePoseKeypoint(in, path).ok());
    back = LoadClip(path, o);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->layout, formats::KeypointLayout::kCoco18);
    EXPECT_EQ(back->normalized_input, normalized);
    EXPECT_EQ(back->width, 1280);
    EXPECT_EQ(back->height, 720);
    ASSERT_EQ(back->hand_left.size(), c.hand_left.size());
    for (size_t i = 0; i < c.hand_left.size(); i += 3) {
      EXPECT_NEAR(back->hand_left[i], c.hand_left[i], normalized ? 2e-3f : 1e-3f) << i;
      EXPECT_NEAR(back->hand_left[i + 1], c.hand_left[i + 1], 1e-3f) << i;
      EXPECT_EQ(back->hand_left[i + 2], 1.f) << i;
    }
    ASSERT_EQ(back->face.size(), c.face.size());
    // The 15 joints survive (COCO-18 has no mid-hip: derived again from the hips).
    const formats::KeypointClip ours = formats::ToOurJoints(*back);
    EXPECT_NEAR(ours.data[3], c.data[3], 2e-3f);  // neck x
  }
  formats::KeypointClip broken = c;
  broken.face.pop_back();
  EXPECT_EQ(WritePoseKeypoint(broken, dir + "/x.pose.json").code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ClipIoWholeBodyTest, ToOurJointsKeepsHandsFaceAndNormalization) {
  formats::KeypointClip c = WholeBody(2, 68);
  c.normalized_input = true;
  const formats::KeypointClip ours = formats::ToOurJoints(c);
  EXPECT_EQ(ours.layout, formats::KeypointLayout::kTransmomo15);
  EXPECT_EQ(ours.hand_left, c.hand_left);
  EXPECT_EQ(ours.face, c.face);
  EXPECT_EQ(ours.face_points, 68);
  EXPECT_TRUE(ours.normalized_input);
}

}  // namespace
}  // namespace transmomo::client
