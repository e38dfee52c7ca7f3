// formats/pose_keypoint.h: ComfyUI POSE_KEYPOINT JSON in pixels and normalized (the per-clip
// rule, the OpenPose node's (-1/W, -1/H, 1) missing points), nulls, one frame object alone,
// several people, the errors (lengths, canvas, animals), and the writer (COCO-18 from other
// layouts, exactly 1.0 / (0, 0, 0), nulls, 70-point faces) through read -> write -> read.
#include "formats/pose_keypoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "formats/file_io.h"
#include "tests/formats/body_poses.h"
#include "tests/formats/test_util.h"
#include "tests/formats/whole_body_poses.h"

namespace transmomo::formats {
namespace {

using testing::Body25;
using testing::Coco18;
using testing::FaceAt;
using testing::HandAt;
using testing::StandingBody;

constexpr int kWidth = 1280, kHeight = 720;

// `k` ([n, 3]) divided by the canvas when `normalized`.
nlohmann::json Coords(std::vector<float> k, bool normalized) {
  if (k.empty()) return nullptr;
  for (size_t i = 0; normalized && i + 2 < k.size(); i += 3) {
    if (k[i + 2] == 0) continue;
    k[i] /= kWidth, k[i + 1] /= kHeight;
  }
  return k;
}

// A DWPose-node person of `b`: COCO-18, both hands, a 70-point face, confidences 1.
nlohmann::json PersonJson(const testing::Body& b, bool normalized) {
  return {{"pose_keypoints_2d", Coords(Coco18(b, 1.f), normalized)},
          {"face_keypoints_2d", Coords(FaceAt(b.nose, 70, 1.f), normalized)},
          {"hand_left_keypoints_2d", Coords(HandAt(b.l_wrist, 1.f), normalized)},
          {"hand_right_keypoints_2d", Coords(HandAt(b.r_wrist, 1.f), normalized)}};
}

nlohmann::json FrameJson(const nlohmann::json& people) {
  return {{"people", people}, {"canvas_width", kWidth}, {"canvas_height", kHeight}};
}

testing::Body Walker(int f) { return StandingBody(200.f + 7.f * f, 50.f + f); }

// Frames of the walker; frame 1 has no left hand (null), frame 2 no face ([]).
nlohmann::json WalkerFrames(int frames, bool normalized) {
  nlohmann::json list = nlohmann::json::array();
  for (int f = 0; f < frames; ++f) {
    nlohmann::json person = PersonJson(Walker(f), normalized);
    if (f == 1) person["hand_left_keypoints_2d"] = nullptr;
    if (f == 2) person["face_keypoints_2d"] = nlohmann::json::array();
    list.push_back(FrameJson(nlohmann::json::array({person})));
  }
  return list;
}

void ExpectNear(const std::vector<float>& got, size_t offset, const std::vector<float>& want,
                double tolerance, const std::string& what) {
  ASSERT_GE(got.size(), offset + want.size()) << what;
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[offset + i], want[i], tolerance) << what << " " << i;
  }
}

void ExpectWalker(const KeypointClip& clip, int frames, double tolerance) {
  ASSERT_EQ(clip.frames, frames);
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco18);
  EXPECT_EQ(clip.width, kWidth);
  EXPECT_EQ(clip.height, kHeight);
  EXPECT_EQ(clip.face_points, 70);
  ASSERT_TRUE(ValidateClip(clip).ok()) << ValidateClip(clip);
  for (int f = 0; f < frames; ++f) {
    const testing::Body b = Walker(f);
    const std::string at = "frame " + std::to_string(f);
    ExpectNear(clip.data, f * 54, Coco18(b, 1.f), tolerance, at + " body");
    ExpectNear(clip.hand_left, f * 63,
               f == 1 ? std::vector<float>(63, 0.f) : HandAt(b.l_wrist, 1.f), tolerance,
               at + " left hand");
    ExpectNear(clip.hand_right, f * 63, HandAt(b.r_wrist, 1.f), tolerance, at + " right hand");
    ExpectNear(clip.face, f * 210, f == 2 ? std::vector<float>(210, 0.f) : FaceAt(b.nose, 70, 1.f),
               tolerance, at + " face");
  }
}

TEST(PoseKeypointTest, ReadsPixelFrames) {
  const nlohmann::json j = WalkerFrames(4, false);
  EXPECT_TRUE(LooksLikePoseKeypoint(j));
  ReadOptions o;
  o.fps = 24;
  o.width = 10, o.height = 10;  // the canvas wins
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(j, "pk.json", o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FALSE(clip->normalized_input);
  EXPECT_EQ(clip->fps, 24);
  ExpectWalker(*clip, 4, 1e-4);
}

TEST(PoseKeypointTest, ReadsNormalizedFramesInPixels) {
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(WalkerFrames(4, true), "pk.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_TRUE(clip->normalized_input);
  ExpectWalker(*clip, 4, 1e-3);

  // One coordinate above 1 makes the clip pixels (ComfyUI's rule, no tolerance).
  nlohmann::json j = WalkerFrames(2, true);
  j[1]["people"][0]["hand_right_keypoints_2d"][0] = 1.02;
  clip = ParsePoseKeypoint(j, "pk.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FALSE(clip->normalized_input);
  EXPECT_NEAR(clip->data[0], Walker(0).nose.x / kWidth, 1e-6);
}

TEST(PoseKeypointTest, OpenPoseNodeMissingPointsAreMissing) {
  // The OpenPose node: normalized, missing hand / face points (-1/W', -1/H', 1) for its padded
  // detect size W' x H'.
  nlohmann::json j = WalkerFrames(2, true);
  nlohmann::json& hand = j[0]["people"][0]["hand_left_keypoints_2d"];
  for (int i = 0; i < 5; ++i) hand[3 * i] = -1.0 / 512, hand[3 * i + 1] = -1.0 / 576;
  nlohmann::json& face = j[1]["people"][0]["face_keypoints_2d"];
  face[0] = -1.0 / 1344, face[1] = -1.0 / 768;
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(j, "pk.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_TRUE(clip->normalized_input);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(clip->hand_left[i], 0.f) << i;
  EXPECT_NEAR(clip->hand_left[15], HandAt(Walker(0).l_wrist)[15], 1e-3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(clip->face[210 + i], 0.f) << i;
}

TEST(PoseKeypointTest, OneFrameObjectAndNullParts) {
  nlohmann::json person = PersonJson(Walker(0), false);
  person["face_keypoints_2d"] = nullptr;
  person["hand_right_keypoints_2d"] = nullptr;
  person.erase("hand_left_keypoints_2d");  // an absent key reads as null
  const nlohmann::json frame = FrameJson(nlohmann::json::array({person}));
  EXPECT_TRUE(LooksLikePoseKeypoint(frame));
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(frame, "one.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frames, 1);
  EXPECT_TRUE(clip->hand_left.empty());
  EXPECT_TRUE(clip->hand_right.empty());
  EXPECT_TRUE(clip->face.empty());
  EXPECT_EQ(clip->face_points, 0);
  ExpectNear(clip->data, 0, Coco18(Walker(0), 1.f), 1e-4, "body");

  // A 68-point face is read as 68 points.
  person["face_keypoints_2d"] = FaceAt(Walker(0).nose, 68, 1.f);
  clip = ParsePoseKeypoint(FrameJson(nlohmann::json::array({person})), "one.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->face_points, 68);
}

TEST(PoseKeypointTest, FollowsTheMainPersonWithItsParts) {
  nlohmann::json list = nlohmann::json::array();
  const testing::Body side = StandingBody(-150, 200, 0.5f);
  for (int f = 0; f < 5; ++f) {
    nlohmann::json main = PersonJson(Walker(f), false), other = PersonJson(side, false);
    list.push_back(FrameJson(f % 2 ? nlohmann::json::array({other, main})
                                   : nlohmann::json::array({main, other})));
  }
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(list, "pk.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->multi_person_frames, 5);
  for (int f = 0; f < 5; ++f) {
    ExpectNear(clip->hand_left, f * 63, HandAt(Walker(f).l_wrist, 1.f), 1e-4, "main's hand");
  }
  ReadOptions o;
  o.tracking.person = 1;
  clip = ParsePoseKeypoint(list, "pk.json", o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  for (int f = 0; f < 5; ++f) {
    ExpectNear(clip->face, f * 210, FaceAt(side.nose, 70, 1.f), 1e-4, "side's face");
  }
}

TEST(PoseKeypointTest, ASceneIsWrittenWithEveryPersonAndReadsBack) {
  nlohmann::json list = nlohmann::json::array();
  const testing::Body side = StandingBody(700, 200, 0.5f);
  for (int f = 0; f < 5; ++f) {
    nlohmann::json people = nlohmann::json::array({PersonJson(Walker(f), false)});
    if (f >= 2) people.push_back(PersonJson(side, false));  // enters in frame 2
    list.push_back(FrameJson(people));
  }
  ReadOptions o;
  o.every_person = true;
  absl::StatusOr<KeypointClip> scene = ParsePoseKeypoint(list, "pk.json", o);
  ASSERT_TRUE(scene.ok()) << scene.status();
  ASSERT_EQ(scene->everyone.size(), 2u);
  absl::StatusOr<nlohmann::json> written = PoseKeypointJson(*scene);
  ASSERT_TRUE(written.ok()) << written.status();
  EXPECT_EQ((*written)[0]["people"].size(), 1u);
  EXPECT_EQ((*written)[4]["people"].size(), 2u);
  absl::StatusOr<KeypointClip> back = ParsePoseKeypoint(*written, "back.json", o);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->everyone.size(), 2u);
  EXPECT_EQ(back->people[1].first_frame, 2);
  for (int k = 0; k < 2; ++k) {
    ExpectNear(back->everyone[k].data, 0, scene->everyone[k].data, 1e-3, "body");
    ExpectNear(back->everyone[k].face, 0, scene->everyone[k].face, 1e-3, "face");
  }
}

void ExpectError(const nlohmann::json& j, const std::string& expected,
                 const ReadOptions& options = {}) {
  absl::StatusOr<KeypointClip> clip = ParsePoseKeypoint(j, "pk.json", options);
  ASSERT_FALSE(clip.ok()) << expected;
  EXPECT_EQ(clip.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(clip.status().message().find(expected), std::string::npos) << clip.status();
}

TEST(PoseKeypointTest, Errors) {
  nlohmann::json j = WalkerFrames(3, false);
  j[1]["people"][0]["face_keypoints_2d"] = FaceAt(Walker(1).nose, 69, 1.f);
  ExpectError(j,
              "pk.json: frame 1: people[0].face_keypoints_2d has 207 numbers; expected 210 "
              "(70 points) or 204 (68 points)");

  j = WalkerFrames(3, false);
  j[2]["people"][0]["hand_right_keypoints_2d"].erase(0);
  ExpectError(j, "frame 2: people[0].hand_right_keypoints_2d has 62 numbers; expected 63");

  j = WalkerFrames(3, false);
  j[0]["people"][0]["pose_keypoints_2d"] = Body25(Walker(0));
  ExpectError(j, "frame 0: people[0].pose_keypoints_2d has 75 numbers; expected 54 (18 points)");

  j = WalkerFrames(3, false);
  j[2]["canvas_width"] = 640;
  ExpectError(j, "frame 2 has canvas 640x720, frame 0 1280x720");

  j = WalkerFrames(3, false);
  j[1].erase("canvas_height");
  ExpectError(j, "frame 1 has no canvas_height");

  j = WalkerFrames(1, false);
  j[0]["canvas_width"] = 12.5;
  ExpectError(j, "canvas_width must be a positive whole number");

  const nlohmann::json animals = {{"version", "ap10k"},
                                  {"animals", {{{10, 20, 0.9}}}},
                                  {"canvas_width", 512},
                                  {"canvas_height", 512}};
  EXPECT_TRUE(LooksLikePoseKeypoint(nlohmann::json::array({animals})));
  ExpectError(nlohmann::json::array({animals}), "frame 0 holds \"animals\" (an AnimalPose");

  ReadOptions body25;
  body25.layout = KeypointLayout::kBody25;
  ExpectError(WalkerFrames(1, false), "POSE_KEYPOINT bodies are coco18", body25);

  EXPECT_FALSE(LooksLikePoseKeypoint(nlohmann::json::array()));
  EXPECT_FALSE(LooksLikePoseKeypoint(nlohmann::json{{"people", nlohmann::json::array()}}));
}

// A BODY_25 clip of the walker with hands and a `face_points` face.
KeypointClip Body25Clip(int frames, int face_points) {
  KeypointClip c;
  c.layout = KeypointLayout::kBody25;
  c.width = kWidth, c.height = kHeight, c.fps = 30, c.frames = frames;
  c.face_points = face_points;
  for (int f = 0; f < frames; ++f) {
    const testing::Body b = Walker(f);
    for (const auto& [part, k] :
         {std::pair{&c.data, Body25(b, 0.6f)}, std::pair{&c.hand_left, HandAt(b.l_wrist, 0.4f)},
          std::pair{&c.hand_right, HandAt(b.r_wrist, 0.9f)},
          std::pair{&c.face, FaceAt(b.nose, face_points, 0.3f)}}) {
      part->insert(part->end(), k.begin(), k.end());
    }
  }
  return c;
}

TEST(PoseKeypointTest, WriterWritesCoco18HandsAndFaceAsDWPoseDoes) {
  KeypointClip clip = Body25Clip(3, 68);
  for (int i = 0; i < 63; ++i) clip.hand_right[63 + i] = 0;  // frame 1: no right hand
  clip.data[2 * 75 + 4 * 3 + 2] = 0.01f;                     // frame 2: right wrist missing
  absl::StatusOr<nlohmann::json> j = PoseKeypointJson(clip);
  ASSERT_TRUE(j.ok()) << j.status();
  ASSERT_TRUE(j->is_array());
  ASSERT_EQ(j->size(), 3u);
  const std::vector<float> coco18 = Body25ToCoco18(3, clip.data.data());
  for (int f = 0; f < 3; ++f) {
    const nlohmann::json& frame = (*j)[f];
    EXPECT_EQ(frame["canvas_width"], kWidth);
    EXPECT_EQ(frame["canvas_height"], kHeight);
    ASSERT_EQ(frame["people"].size(), 1u);
    const nlohmann::json& p = frame["people"][0];
    ASSERT_EQ(p["pose_keypoints_2d"].size(), 54u);
    for (int k = 0; k < 18; ++k) {
      const nlohmann::json& pose = p["pose_keypoints_2d"];
      if (f == 2 && k == 4) {
        EXPECT_EQ(pose[3 * k], 0);
        EXPECT_EQ(pose[3 * k + 1], 0);
        EXPECT_EQ(pose[3 * k + 2], 0);
        continue;
      }
      EXPECT_NEAR(pose[3 * k].get<double>(), coco18[(f * 18 + k) * 3], 1e-3) << k;
      EXPECT_NEAR(pose[3 * k + 1].get<double>(), coco18[(f * 18 + k) * 3 + 1], 1e-3) << k;
      EXPECT_EQ(pose[3 * k + 2].get<double>(), 1.0) << k;  // exactly 1 for present points
    }
    ASSERT_EQ(p["face_keypoints_2d"].size(), 210u);  // 68 points written as 70
    for (int i = 204; i < 210; ++i) EXPECT_EQ(p["face_keypoints_2d"][i], 0) << i;
    EXPECT_EQ(p["hand_left_keypoints_2d"].size(), 63u);
    if (f == 1) {
      EXPECT_TRUE(p["hand_right_keypoints_2d"].is_null());
    } else {
      EXPECT_EQ(p["hand_right_keypoints_2d"][2], 1.0);
    }
  }

  // Parts the clip has none of are null; a frame without any point has no people.
  clip = Body25Clip(2, 70);
  clip.hand_left.clear(), clip.face.clear(), clip.face_points = 0;
  for (int i = 0; i < 75; ++i) clip.data[75 + i] = 0;
  for (int i = 0; i < 63; ++i) clip.hand_right[63 + i] = 0;
  j = PoseKeypointJson(clip);
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_TRUE((*j)[0]["people"][0]["hand_left_keypoints_2d"].is_null());
  EXPECT_TRUE((*j)[0]["people"][0]["face_keypoints_2d"].is_null());
  EXPECT_EQ((*j)[1]["people"], nlohmann::json::array());

  KeypointClip bad = Body25Clip(2, 70);
  bad.face.pop_back();
  EXPECT_EQ(PoseKeypointJson(bad).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(PoseKeypointTest, WriterNormalizesWhenAskedOrAsRead) {
  KeypointClip clip = Body25Clip(1, 70);
  clip.hand_left[0] = 3 * kWidth;  // more than a canvas off it: written missing
  PoseKeypointWriteOptions normalized;
  normalized.normalized = true;
  absl::StatusOr<nlohmann::json> j = PoseKeypointJson(clip, normalized);
  ASSERT_TRUE(j.ok()) << j.status();
  const nlohmann::json& p = (*j)[0]["people"][0];
  EXPECT_NEAR(p["pose_keypoints_2d"][0].get<double>(), Walker(0).nose.x / kWidth, 1e-6);
  EXPECT_NEAR(p["pose_keypoints_2d"][1].get<double>(), Walker(0).nose.y / kHeight, 1e-6);
  EXPECT_EQ(p["hand_left_keypoints_2d"][0], 0);
  EXPECT_EQ(p["hand_left_keypoints_2d"][2], 0);
  clip.normalized_input = true;
  EXPECT_EQ(*PoseKeypointJson(clip), *j);  // the clip's own record, without asking
  PoseKeypointWriteOptions pixels;
  pixels.normalized = false;
  j = PoseKeypointJson(clip, pixels);
  ASSERT_TRUE(j.ok());
  EXPECT_NEAR((*j)[0]["people"][0]["pose_keypoints_2d"][0].get<double>(), Walker(0).nose.x, 1e-3);
}

TEST(PoseKeypointTest, WriterGivesOtherLayoutsCoco18) {
  KeypointClip clip;
  clip.layout = KeypointLayout::kTransmomo15;
  clip.width = kWidth, clip.height = kHeight, clip.fps = 30, clip.frames = 1;
  clip.data = testing::Ours(Walker(0));
  absl::StatusOr<nlohmann::json> j = PoseKeypointJson(clip);
  ASSERT_TRUE(j.ok()) << j.status();
  const nlohmann::json& pose = (*j)[0]["people"][0]["pose_keypoints_2d"];
  const std::vector<float> coco18 = Coco18(Walker(0), 1.f);
  for (int i = 0; i < 14 * 3; ++i) EXPECT_NEAR(pose[i].get<double>(), coco18[i], 1e-3) << i;
  for (int i = 14 * 3; i < 54; ++i) EXPECT_EQ(pose[i], 0) << i;  // no eyes or ears in ours
}

TEST(PoseKeypointTest, RoundTripKeepsPointsAndNormalization) {
  for (bool normalized : {false, true}) {
    absl::StatusOr<KeypointClip> first =
        ParsePoseKeypoint(WalkerFrames(4, normalized), "in.json", {});
    ASSERT_TRUE(first.ok()) << first.status();
    const std::string path = (testing::MakeTempDir() / "out.pose.json").string();
    ASSERT_TRUE(WritePoseKeypointFile(*first, path).ok());
    absl::StatusOr<nlohmann::json> written = ReadJsonFile(path);
    ASSERT_TRUE(written.ok()) << written.status();
    absl::StatusOr<KeypointClip> second = ParsePoseKeypoint(*written, path, {});
    ASSERT_TRUE(second.ok()) << second.status();
    EXPECT_EQ(second->normalized_input, normalized);
    ExpectWalker(*second, 4, normalized ? 2e-3 : 1e-3);
    for (auto [a, b] :
         {std::pair{&first->data, &second->data}, std::pair{&first->hand_left, &second->hand_left},
          std::pair{&first->hand_right, &second->hand_right},
          std::pair{&first->face, &second->face}}) {
      ASSERT_EQ(a->size(), b->size());
      for (size_t i = 0; i < a->size(); ++i) EXPECT_NEAR((*a)[i], (*b)[i], 2e-3) << i;
    }
  }
}

}  // namespace
}  // namespace transmomo::formats
