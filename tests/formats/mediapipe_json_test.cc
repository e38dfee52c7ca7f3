// formats/mediapipe_json.h: the accepted shapes (object with frames, bare arrays, the
// pose_landmarks / landmarks / landmark wrappers, several poses), scaling by the frame size,
// confidence from visibility, empty frames, errors.
#include "formats/mediapipe_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

using testing::ReadAs;

// 33 landmarks; landmark k at (0.01 k + dx, 0.02 k + 0.1), visibility 0.9 (none when < 0).
nlohmann::json Pose(double dx, double visibility = 0.9) {
  nlohmann::json pose = nlohmann::json::array();
  for (int k = 0; k < 33; ++k) {
    nlohmann::json m = {{"x", 0.01 * k + dx}, {"y", 0.02 * k + 0.1}, {"z", -0.3}};
    if (visibility >= 0) m["visibility"] = visibility;
    pose.push_back(m);
  }
  return pose;
}

TEST(MediaPipeJsonTest, ObjectWithFramesAndTheFrameShapes) {
  nlohmann::json big = Pose(0.2);
  nlohmann::json small = Pose(0.6);
  for (auto& m : small) m["y"] = m["y"].get<double>() * 0.2 + 0.7;  // a short, far figure
  nlohmann::json frames = nlohmann::json::array({
      Pose(0.2),                                                                // 33 landmarks
      nlohmann::json::array({small, Pose(0.21)}),                               // a list of poses
      nlohmann::json{{"pose_landmarks", nlohmann::json::array({Pose(0.22)})}},  // Tasks
      nlohmann::json{{"pose_landmarks", {{"landmark", Pose(0.23)}}}},  // legacy MessageToDict
      nlohmann::json{{"landmarks", Pose(0.24)}},
      nlohmann::json::array(),                      // nobody
      nlohmann::json{{"pose_landmarks", nullptr}},  // nobody
      Pose(0.25, -1),                               // no visibility: 1
  });
  const nlohmann::json j = {{"width", 1000}, {"height", 500}, {"fps", 60}, {"frames", frames}};
  const std::optional<KeypointClip> clip = ReadAs(
      LooksLikeMediaPipe(j), ParseMediaPipeJson(j, "mp.json", {}), KeypointLayout::kMediaPipe33);
  ASSERT_TRUE(clip.has_value());
  EXPECT_EQ(clip->width, 1000);
  EXPECT_EQ(clip->height, 500);
  EXPECT_EQ(clip->fps, 60);
  ASSERT_EQ(clip->frames, 8);
  EXPECT_EQ(clip->untracked_frames, 2);
  EXPECT_EQ(clip->multi_person_frames, 1);
  const double dx[] = {0.2, 0.21, 0.22, 0.23, 0.24, 0, 0, 0.25};
  for (int f : {0, 1, 2, 3, 4, 7}) {
    SCOPED_TRACE(f);
    const float* p = &clip->data[(f * 33 + 11) * 3];  // left shoulder
    EXPECT_NEAR(p[0], (0.11 + dx[f]) * 1000, 1e-3);
    EXPECT_NEAR(p[1], (0.22 + 0.1) * 500, 1e-3);
    EXPECT_FLOAT_EQ(p[2], f == 7 ? 1.f : 0.9f);
  }
  for (int i = 0; i < 99; ++i) EXPECT_EQ(clip->data[5 * 99 + i], 0.f);
}

TEST(MediaPipeJsonTest, BareArrayNeedsAFrameSize) {
  const nlohmann::json j = nlohmann::json::array({Pose(0.3), Pose(0.31)});
  ASSERT_TRUE(LooksLikeMediaPipe(j));
  absl::StatusOr<KeypointClip> clip = ParseMediaPipeJson(j, "mp.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("\"width\" and \"height\""), std::string::npos)
      << clip.status();
  ReadOptions o;
  o.width = 640, o.height = 480, o.fps = 25;
  clip = ParseMediaPipeJson(j, "mp.json", o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->fps, 25);
  EXPECT_NEAR(clip->data[0], 0.3 * 640, 1e-3);
  EXPECT_NEAR(clip->data[99 + 1], 0.1 * 480, 1e-3);
  // ToOurJoints: the neck is the midpoint of landmarks 11 and 12.
  const std::vector<float> ours = ToOurJoints(*clip).data;
  EXPECT_NEAR(ours[3 * 1], (0.115 + 0.3) * 640, 1e-3);
  EXPECT_NEAR(ours[3 * 1 + 1], (0.23 + 0.1) * 480, 1e-3);
}

TEST(MediaPipeJsonTest, VisibilityAndPresence) {
  nlohmann::json pose = Pose(0.3, -1);
  pose[0]["presence"] = 0.4;
  pose[1]["presence"] = 0.4;
  pose[1]["visibility"] = 0.7;
  pose[2]["visibility"] = 1.5;
  const nlohmann::json j = {
      {"width", 100}, {"height", 100}, {"frames", nlohmann::json::array({pose})}};
  absl::StatusOr<KeypointClip> clip = ParseMediaPipeJson(j, "mp.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FLOAT_EQ(clip->data[2], 0.4f);
  EXPECT_FLOAT_EQ(clip->data[5], 0.7f);
  EXPECT_FLOAT_EQ(clip->data[8], 1.f);
  EXPECT_FLOAT_EQ(clip->data[11], 1.f);
}

TEST(MediaPipeJsonTest, Errors) {
  nlohmann::json pose = Pose(0.3);
  pose.erase(pose.size() - 1);
  nlohmann::json j = {
      {"width", 100}, {"height", 100}, {"frames", nlohmann::json::array({Pose(0.3), pose})}};
  absl::StatusOr<KeypointClip> clip = ParseMediaPipeJson(j, "mp.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("frame 1 pose 0 has 32 landmarks"), std::string::npos)
      << clip.status();

  j["frames"] = nlohmann::json::array({nlohmann::json{{"something", 1}}});
  EXPECT_FALSE(ParseMediaPipeJson(j, "mp.json", {}).ok());
  nlohmann::json no_y = Pose(0.3);
  no_y[4].erase("y");
  j["frames"] = nlohmann::json::array({no_y});
  clip = ParseMediaPipeJson(j, "mp.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("landmark 4"), std::string::npos) << clip.status();

  EXPECT_FALSE(LooksLikeMediaPipe(nlohmann::json::array()));
  EXPECT_FALSE(LooksLikeMediaPipe({{"format", "x"}, {"frames", nlohmann::json::array()}}));
  EXPECT_FALSE(LooksLikeMediaPipe(nlohmann::json::array({nlohmann::json{{"keypoints", {1}}}})));
}

}  // namespace
}  // namespace transmomo::formats
