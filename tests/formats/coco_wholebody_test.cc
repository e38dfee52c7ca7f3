// formats/coco_wholebody.h: 133-point COCO-WholeBody results (one 399-number keypoints array,
// or MMPose's split body / foot / face / hand arrays) as BODY_25 with hands and the 68-point
// face: the joint mapping, tracking with the parts of the person followed, visibility flags,
// and the errors.
#include "formats/coco_wholebody.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/body_parts.h"
#include "formats/coco_results.h"
#include "tests/formats/body_poses.h"
#include "tests/formats/test_util.h"
#include "tests/formats/whole_body_poses.h"

namespace transmomo::formats {
namespace {

using testing::Body25;
using testing::Coco17;
using testing::FaceAt;
using testing::Feet;
using testing::HandAt;
using testing::ReadAs;
using testing::StandingBody;

// The 133 points of `b` in WholeBody order: body 17, feet 6, face 68, left hand, right hand.
std::vector<float> WholeBody(const testing::Body& b, float c = 0.8f) {
  std::vector<float> k = Coco17(b, c);
  for (const std::vector<float>& part :
       {Feet(b, c), FaceAt(b.nose, 68, c), HandAt(b.l_wrist, c), HandAt(b.r_wrist, c)}) {
    k.insert(k.end(), part.begin(), part.end());
  }
  return k;
}

nlohmann::json Entry(const nlohmann::json& image_id, const std::vector<float>& k, float score) {
  return {{"image_id", image_id}, {"category_id", 1}, {"keypoints", k}, {"score", score}};
}

// The entry as MMPose's CocoWholeBodyMetric writes it: the body, then one array per part.
nlohmann::json SplitEntry(const nlohmann::json& image_id, const std::vector<float>& k,
                          float score) {
  auto range = [&](int first, int points) {
    return std::vector<float>(k.begin() + first * 3, k.begin() + (first + points) * 3);
  };
  return {{"image_id", image_id},
          {"category_id", 1},
          {"keypoints", range(0, 17)},
          {"foot_kpts", range(17, 6)},
          {"face_kpts", range(23, 68)},
          {"lefthand_kpts", range(91, 21)},
          {"righthand_kpts", range(112, 21)},
          {"score", score}};
}

void ExpectWholeBodyFrame(const KeypointClip& clip, int64_t f, const testing::Body& b) {
  const std::vector<float> body25 = Body25(b);
  for (int i = 0; i < 75; ++i) {
    EXPECT_NEAR(clip.data[f * 75 + i], body25[i], 1e-4) << "frame " << f << " number " << i;
  }
  const std::vector<float> left = HandAt(b.l_wrist, 0.8f), right = HandAt(b.r_wrist, 0.8f),
                           face = FaceAt(b.nose, 68, 0.8f);
  for (int i = 0; i < 63; ++i) {
    EXPECT_FLOAT_EQ(clip.hand_left[f * 63 + i], left[i]) << i;
    EXPECT_FLOAT_EQ(clip.hand_right[f * 63 + i], right[i]) << i;
  }
  for (int i = 0; i < 204; ++i) EXPECT_FLOAT_EQ(clip.face[f * 204 + i], face[i]) << i;
}

TEST(CocoWholeBodyTest, ReadsTheWholeBodyAsBody25WithHandsAndFace) {
  nlohmann::json j = nlohmann::json::array();
  for (int f = 0; f < 3; ++f) j.push_back(Entry(f, WholeBody(StandingBody(10.f * f, 0)), 0.9f));
  const std::optional<KeypointClip> clip = ReadAs(
      LooksLikeCocoWholeBody(j), ParseCocoWholeBody(j, "wb.json", {}), KeypointLayout::kBody25);
  ASSERT_TRUE(clip.has_value());
  EXPECT_EQ(clip->frames, 3);
  EXPECT_EQ(clip->face_points, 68);
  ASSERT_TRUE(ValidateClip(*clip).ok()) << ValidateClip(*clip);
  // Neck (mid-shoulders) and mid-hip (mid-hips) derived, eyes and ears from COCO-17, the feet
  // in BODY_25's order: StandingBody is built so that BODY_25 of it is all of that.
  for (int f = 0; f < 3; ++f) ExpectWholeBodyFrame(*clip, f, StandingBody(10.f * f, 0));
  EXPECT_EQ(clip->width, 640);
  EXPECT_EQ(clip->height, 480);
}

TEST(CocoWholeBodyTest, SplitArraysGiveTheSameClip) {
  nlohmann::json whole = nlohmann::json::array(), split = nlohmann::json::array();
  for (int f = 0; f < 3; ++f) {
    whole.push_back(Entry(f, WholeBody(StandingBody(10.f * f, 0)), 0.9f));
    split.push_back(SplitEntry(f, WholeBody(StandingBody(10.f * f, 0)), 0.9f));
  }
  EXPECT_TRUE(LooksLikeCocoWholeBody(split));
  absl::StatusOr<KeypointClip> a = ParseCocoWholeBody(whole, "a.json", {});
  absl::StatusOr<KeypointClip> b = ParseCocoWholeBody(split, "b.json", {});
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->data, b->data);
  EXPECT_EQ(a->hand_left, b->hand_left);
  EXPECT_EQ(a->hand_right, b->hand_right);
  EXPECT_EQ(a->face, b->face);
}

TEST(CocoWholeBodyTest, PartsGoWithThePersonFollowed) {
  nlohmann::json j = nlohmann::json::array();
  for (int f = 0; f < 4; ++f) {
    const nlohmann::json main = Entry(f, WholeBody(StandingBody(5.f * f, 0)), 0.9f);
    const nlohmann::json side = Entry(f, WholeBody(StandingBody(-200, 50, 0.5f)), 0.9f);
    if (f % 2) {
      j.push_back(side), j.push_back(main);
    } else {
      j.push_back(main), j.push_back(side);
    }
  }
  ReadOptions o;
  o.width = 1280, o.height = 720;
  absl::StatusOr<KeypointClip> clip = ParseCocoWholeBody(j, "wb.json", o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->multi_person_frames, 4);
  for (int f = 0; f < 4; ++f) ExpectWholeBodyFrame(*clip, f, StandingBody(5.f * f, 0));
  o.tracking.person = 1;
  clip = ParseCocoWholeBody(j, "wb.json", o);
  ASSERT_TRUE(clip.ok()) << clip.status();
  for (int f = 0; f < 4; ++f) ExpectWholeBodyFrame(*clip, f, StandingBody(-200, 50, 0.5f));
}

TEST(CocoWholeBodyTest, VisibilityFlagsAndAbsentParts) {
  // COCO-WholeBody annotations: flags 0/1/2; every hand point 0 (not annotated).
  std::vector<float> k = WholeBody(StandingBody(), 2.f);
  for (int i = 91 * 3; i < 133 * 3; ++i) k[i] = 0;
  k[23 * 3 + 2] = 0;  // face point 0 not visible
  absl::StatusOr<KeypointClip> clip =
      ParseCocoWholeBody(nlohmann::json::array({Entry(0, k, 0.6f)}), "gt.json", {});
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_TRUE(clip->hand_left.empty());
  EXPECT_TRUE(clip->hand_right.empty());
  ASSERT_EQ(clip->face.size(), 204u);
  EXPECT_FLOAT_EQ(clip->data[2], 0.6f);  // nose: flag 2 -> the entry's score
  EXPECT_FLOAT_EQ(clip->face[2], 0.f);
  EXPECT_FLOAT_EQ(clip->face[5], 0.6f);
}

// The reader refuses `j` with a message that contains `message`.
void ExpectRefused(const nlohmann::json& j, const std::string& message) {
  const absl::StatusOr<KeypointClip> clip = ParseCocoWholeBody(j, "wb.json", {});
  ASSERT_FALSE(clip.ok()) << "accepted; expected: " << message;
  EXPECT_NE(clip.status().message().find(message), std::string::npos) << clip.status();
}

TEST(CocoWholeBodyTest, Errors) {
  std::vector<float> k = WholeBody(StandingBody());
  k.pop_back();
  ExpectRefused(nlohmann::json::array({Entry(0, k, 1)}),
                "wb.json: entry 0 has 398 keypoint numbers; COCO-WholeBody needs 399");

  nlohmann::json split = nlohmann::json::array({SplitEntry(0, WholeBody(StandingBody()), 1)});
  split[0].erase("lefthand_kpts");
  ExpectRefused(split, "entry 0 has 51 keypoint numbers (the body) but no lefthand_kpts array");

  split = nlohmann::json::array({SplitEntry(0, WholeBody(StandingBody()), 1)});
  split[0]["face_kpts"].erase(0);
  ExpectRefused(split, "entry 0: face_kpts has 203 numbers; expected 204");

  ExpectRefused(nlohmann::json::array(
                    {Entry(0, WholeBody(StandingBody()), 1), Entry(1, Coco17(StandingBody()), 1)}),
                "entry 1 has 51 keypoint numbers (the body) but no foot_kpts");

  ReadOptions coco17;
  coco17.layout = KeypointLayout::kCoco17;
  EXPECT_FALSE(ParseCocoWholeBody(nlohmann::json::array({Entry(0, WholeBody(StandingBody()), 1)}),
                                  "wb.json", coco17)
                   .ok());

  // The 17-point reader refuses 133 points, saying what they are.
  const absl::StatusOr<KeypointClip> clip = ParseCocoResults(
      nlohmann::json::array({Entry(0, WholeBody(StandingBody()), 1)}), "r.json", {});
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("COCO-WholeBody"), std::string::npos) << clip.status();
}

TEST(CocoWholeBodyTest, LooksLike) {
  EXPECT_FALSE(
      LooksLikeCocoWholeBody(nlohmann::json::array({Entry(0, Coco17(StandingBody()), 1)})));
  EXPECT_FALSE(LooksLikeCocoWholeBody(nlohmann::json::array()));
  EXPECT_FALSE(LooksLikeCocoWholeBody(nlohmann::json::object({{"keypoints", {1, 2, 3}}})));
}

}  // namespace
}  // namespace transmomo::formats
