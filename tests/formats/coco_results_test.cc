// formats/coco_results.h: frame order of image ids, several people per image, visibility
// flags vs scores, skipped categories, errors.
#include "formats/coco_results.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "tests/formats/body_poses.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

using testing::Coco17;
using testing::Ours;
using testing::ReadAs;
using testing::StandingBody;

nlohmann::json Entry(nlohmann::json image_id, const std::vector<float>& keypoints, double score) {
  return {{"image_id", image_id}, {"category_id", 1}, {"keypoints", keypoints}, {"score", score}};
}

TEST(CocoResultsTest, NumericIdsInValueOrderWithTracking) {
  nlohmann::json j = nlohmann::json::array();
  // Listed out of order; image 10 comes after image 9; a small second person in images 2, 9.
  for (int id : {10, 2, 9, 1}) {
    j.push_back(Entry(id, Coco17(StandingBody(5.f * id, 0), 0.9f), 0.95));
  }
  j.push_back(Entry(2, Coco17(StandingBody(500, 10, 0.4f), 0.9f), 0.9));
  j.push_back(Entry(9, Coco17(StandingBody(500, 10, 0.4f), 0.9f), 0.9));
  j.push_back({{"image_id", 9}, {"category_id", 2}, {"keypoints", std::vector<float>(51, 1.f)}});
  const std::optional<KeypointClip> clip = ReadAs(
      LooksLikeCocoResults(j), ParseCocoResults(j, "results.json", {}), KeypointLayout::kCoco17);
  ASSERT_TRUE(clip.has_value());
  EXPECT_EQ(clip->frames, 4);
  EXPECT_EQ(clip->multi_person_frames, 2);
  EXPECT_EQ(clip->untracked_frames, 0);
  const int ids[] = {1, 2, 9, 10};
  for (int f = 0; f < 4; ++f) {
    EXPECT_FLOAT_EQ(clip->data[f * 51], 5.f * ids[f] + 320.f) << f;  // nose x
    EXPECT_FLOAT_EQ(clip->data[f * 51 + 2], 0.9f) << f;              // per-keypoint scores
  }
  const std::vector<float> ours = ToOurJoints(*clip).data;
  const std::vector<float> expected = Ours(StandingBody(5.f, 0), 0.9f);
  for (int i = 0; i < 45; ++i) EXPECT_NEAR(ours[i], expected[i], 1e-4) << i;
}

TEST(CocoResultsTest, StringIdsInNaturalOrder) {
  nlohmann::json j = nlohmann::json::array();
  for (const char* id : {"frame_10", "frame_9", "frame_100"}) {
    j.push_back(Entry(id, Coco17(StandingBody(std::stof(std::string(id).substr(6)), 0)), 1));
  }
  absl::StatusOr<KeypointClip> clip = ParseCocoResults(j, "r.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  ASSERT_EQ(clip->frames, 3);
  EXPECT_FLOAT_EQ(clip->data[0], 9.f + 320.f);
  EXPECT_FLOAT_EQ(clip->data[51], 10.f + 320.f);
  EXPECT_FLOAT_EQ(clip->data[102], 100.f + 320.f);
}

TEST(CocoResultsTest, VisibilityFlagsTakeTheScore) {
  std::vector<float> k = Coco17(StandingBody(), 2.f);
  k[3 * 9 + 2] = 0;  // left wrist not labelled
  k[3 * 4 + 2] = 1;  // right ear labelled but occluded
  nlohmann::json j = nlohmann::json::array({Entry(0, k, 0.8), Entry(1, k, 1.7)});
  absl::StatusOr<KeypointClip> clip = ParseCocoResults(j, "r.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FLOAT_EQ(clip->data[3 * 0 + 2], 0.8f);
  EXPECT_FLOAT_EQ(clip->data[3 * 4 + 2], 0.8f);
  EXPECT_FLOAT_EQ(clip->data[3 * 9 + 2], 0.f);
  EXPECT_FLOAT_EQ(clip->data[51 + 2], 1.f);  // score 1.7 clipped

  // Not only flags: per-keypoint values, clipped to [0, 1] (Detectron2 logits).
  k[3 * 0 + 2] = 3.5f;
  k[3 * 1 + 2] = -1.f;
  k[3 * 2 + 2] = 0.42f;
  clip = ParseCocoResults(nlohmann::json::array({Entry(0, k, 0.8)}), "r.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_FLOAT_EQ(clip->data[2], 1.f);
  EXPECT_FLOAT_EQ(clip->data[5], 0.f);
  EXPECT_FLOAT_EQ(clip->data[8], 0.42f);
  EXPECT_FLOAT_EQ(clip->data[3 * 5 + 2], 1.f);  // a former flag 2 is now a score: clipped
}

TEST(CocoResultsTest, Errors) {
  const std::vector<float> k = Coco17(StandingBody());
  nlohmann::json short_list = nlohmann::json::array({Entry(0, k, 1)});
  short_list[0]["keypoints"].erase(0);
  absl::StatusOr<KeypointClip> clip = ParseCocoResults(short_list, "r.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("entry 0 has 50 keypoint numbers"), std::string::npos)
      << clip.status();

  nlohmann::json no_id = nlohmann::json::array({Entry(0, k, 1)});
  no_id[0].erase("image_id");
  EXPECT_FALSE(ParseCocoResults(no_id, "r.json", {}).ok());

  nlohmann::json cars = nlohmann::json::array({Entry(0, k, 1)});
  cars[0]["category_id"] = 3;
  EXPECT_FALSE(ParseCocoResults(cars, "r.json", {}).ok());

  ReadOptions body25;
  body25.layout = KeypointLayout::kBody25;
  EXPECT_FALSE(ParseCocoResults(nlohmann::json::array({Entry(0, k, 1)}), "r.json", body25).ok());

  EXPECT_FALSE(LooksLikeCocoResults(nlohmann::json::array()));
  EXPECT_FALSE(LooksLikeCocoResults(nlohmann::json::object({{"keypoints", k}})));
}

}  // namespace
}  // namespace transmomo::formats
