// RetargetScene over gRPC, against a random-weights model: a duet (OpenPose frames in a tar)
// retargeted onto one body for everyone, one per person, or named people only; each person
// stands where they stood at their size (the one further back stays smaller and higher);
// batching does not mix people; a sequence is a scene of one; every bad cast is
// INVALID_ARGUMENT naming the field, the tracks and what to do.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "render/label_map.h"
#include "tests/formats/keypoint_documents.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

constexpr int kFrames = 40;
constexpr float kBackScale = 0.6f;  // the second dancer's size (further back)

// Person `who` of the duet in frame f, BODY_25 [25, 3]: the dancer in front (as MakeBody25Sequence
// draws it), the walker smaller, to the right and higher, and (who 2) someone else.
std::vector<float> DuetPerson(const v1::KeypointSequence& dancer,
                              const v1::KeypointSequence& walker, int who, int f) {
  const v1::KeypointSequence& s = who == 0 ? dancer : walker;
  std::vector<float> p(s.data().begin() + f * 75, s.data().begin() + (f + 1) * 75);
  if (who == 0) return p;
  const float scale = who == 1 ? kBackScale : 0.5f, dx = who == 1 ? 700 : 1000, dy = 60;
  for (int j = 0; j < 25; ++j) {
    if (p[j * 3 + 2] <= 0) continue;
    p[j * 3] = p[j * 3] * scale + dx;
    p[j * 3 + 1] = p[j * 3 + 1] * scale + dy;
  }
  return p;
}

// The duet as OpenPose frame files in a tar (1280 x 720), the people listed in changing order;
// with `flicker`, a third person seen in frames 10-12 only.
v1::KeypointFile DuetFile(bool flicker = false) {
  const v1::KeypointSequence dancer = MakeBody25Sequence(Figure::kDancer, kFrames);
  const v1::KeypointSequence walker = MakeBody25Sequence(Figure::kWalker, kFrames);
  std::vector<std::pair<std::string, std::string>> files;
  for (int f = 0; f < kFrames; ++f) {
    nlohmann::json people = nlohmann::json::array();
    std::vector<int> order = f % 2 ? std::vector{1, 0} : std::vector{0, 1};
    if (flicker && f >= 10 && f <= 12) order.push_back(2);
    for (int who : order) {
      people.push_back({{"pose_keypoints_2d", DuetPerson(dancer, walker, who, f)}});
    }
    files.emplace_back("duet_" + std::to_string(1000 + f) + "_keypoints.json",
                       nlohmann::json{{"version", 1.3}, {"people", people}}.dump());
  }
  v1::KeypointFile file;
  file.set_content(formats::testing::TarArchive(files));
  file.set_name("duet.tar");
  file.set_width(1280);
  file.set_height(720);
  return file;
}

// Joint j of frame f of a sequence (x, y).
std::pair<float, float> At(const v1::KeypointSequence& s, int f, int j) {
  const int joints = s.joints();
  return {s.data((f * joints + j) * 3), s.data((f * joints + j) * 3 + 1)};
}

// The vertical extent of frame f (its tallest minus its lowest joint), pixels.
float Extent(const v1::KeypointSequence& s, int f) {
  float lo = 1e9f, hi = -1e9f;
  for (int j = 0; j < 15; ++j) {
    lo = std::min(lo, At(s, f, j).second);
    hi = std::max(hi, At(s, f, j).second);
  }
  return hi - lo;
}

class SceneTest : public SharedServerTest {
 protected:
  static grpc::Status Scene(const v1::RetargetSceneRequest& req,
                            v1::RetargetSceneResponse* resp = nullptr) {
    auto stub = server_->stub();
    return Call(stub.get(), &v1::Retargeter::Stub::RetargetScene, req, resp);
  }
  static void ExpectRefused(const v1::RetargetSceneRequest& req, const std::string& message) {
    const grpc::Status s = Scene(req);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    EXPECT_TRUE(absl::StrContains(s.error_message(), message)) << s.error_message();
  }
  static v1::SceneTarget InlineTarget(Figure figure = Figure::kWalker) {
    v1::SceneTarget t;
    *t.mutable_target_sequence() = MakeSequence(figure, 48);
    return t;
  }
};

TEST_F(SceneTest, OneBodyForEveryoneKeepsWhereAndHowBigEachPersonStood) {
  v1::RetargetSceneRequest req;
  *req.mutable_source_file() = DuetFile();
  *req.add_targets() = InlineTarget();
  v1::RetargetSceneResponse resp;
  const grpc::Status s = Scene(req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.frames(), kFrames);
  EXPECT_EQ(resp.width(), 1280);
  EXPECT_EQ(resp.method(), v1::RETARGET_METHOD_LIFTED_3D);
  ASSERT_EQ(resp.tracks_size(), 2);
  ASSERT_EQ(resp.people_size(), 2);
  EXPECT_EQ(resp.left_out_size(), 0);
  const v1::KeypointSequence dancer = MakeBody25Sequence(Figure::kDancer, kFrames);
  const v1::KeypointSequence walker = MakeBody25Sequence(Figure::kWalker, kFrames);
  float extent[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    const v1::ScenePerson& p = resp.people(k);
    EXPECT_EQ(p.track(), k);
    EXPECT_EQ(p.first_frame(), 0);
    ASSERT_EQ(p.joints2d().frames(), kFrames);
    EXPECT_EQ(p.joints2d().width(), 1280);
    EXPECT_TRUE(p.has_target_cleaning());
    // The mid-hip path is the source person's.
    for (int f : {0, kFrames / 2, kFrames - 1}) {
      const std::vector<float> source = DuetPerson(dancer, walker, k, f);
      const auto hip = At(p.joints2d(), f, 8);
      EXPECT_NEAR(hip.first, (source[9 * 3] + source[12 * 3]) / 2, 2.0) << f;
      EXPECT_NEAR(hip.second, (source[9 * 3 + 1] + source[12 * 3 + 1]) / 2, 2.0) << f;
    }
    extent[k] = Extent(p.joints2d(), 0);
    // About the source person's size (the untrained network's proportions move it a little).
    v1::KeypointSequence source;
    source.set_joints(25);
    for (float v : DuetPerson(dancer, walker, k, 0)) source.add_data(v);
    EXPECT_NEAR(extent[k] / Extent(source, 0), 1.0, 0.3);
  }
  // Both on one body, the one further back stays smaller.
  EXPECT_LT(extent[1], 0.85 * extent[0]);
}

// The person-by-person methods stand on the stage too: the first frame's mid-hip where the
// source person's was.
TEST_F(SceneTest, EveryMethodStandsOnTheStage) {
  const v1::KeypointSequence dancer = MakeBody25Sequence(Figure::kDancer, kFrames);
  const v1::KeypointSequence walker = MakeBody25Sequence(Figure::kWalker, kFrames);
  for (v1::RetargetMethod method :
       {v1::RETARGET_METHOD_DECODER, v1::RETARGET_METHOD_LIFTED_LIMBS}) {
    SCOPED_TRACE(v1::RetargetMethod_Name(method));
    v1::RetargetSceneRequest req;
    *req.mutable_source_file() = DuetFile();
    *req.add_targets() = InlineTarget();
    req.set_method(method);
    v1::RetargetSceneResponse resp;
    const grpc::Status s = Scene(req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.method(), method);
    ASSERT_EQ(resp.people_size(), 2);
    for (int k = 0; k < 2; ++k) {
      const std::vector<float> source = DuetPerson(dancer, walker, k, 0);
      const auto hip = At(resp.people(k).joints2d(), 0, 8);
      EXPECT_NEAR(hip.first, (source[9 * 3] + source[12 * 3]) / 2, 2.0) << k;
      EXPECT_NEAR(hip.second, (source[9 * 3 + 1] + source[12 * 3 + 1]) / 2, 2.0) << k;
    }
  }
}

TEST_F(SceneTest, EachPersonOntoTheirOwnBodyOrOnlyTheNamedOnes) {
  auto stub = server_->stub();
  ASSERT_TRUE(CreateActor(stub.get(), "scene-walker", MakeSequence(Figure::kWalker, 48)).ok());
  v1::RetargetSceneRequest req;
  *req.mutable_source_file() = DuetFile();
  req.add_targets()->set_actor_id("scene-walker");
  *req.add_targets() = InlineTarget(Figure::kDancer);
  v1::RetargetSceneResponse both;
  ASSERT_TRUE(Scene(req, &both).ok());
  ASSERT_EQ(both.people_size(), 2);
  EXPECT_EQ(both.people(0).actor_id(), "scene-walker");
  EXPECT_FALSE(both.people(0).has_target_cleaning());
  EXPECT_EQ(both.people(1).actor_id(), "");

  // Only track 1, onto the same inline body: the same answer as in the batch of two.
  v1::RetargetSceneRequest one;
  *one.mutable_source_file() = DuetFile();
  *one.add_targets() = InlineTarget(Figure::kDancer);
  one.mutable_targets(0)->add_tracks(1);
  v1::RetargetSceneResponse alone;
  ASSERT_TRUE(Scene(one, &alone).ok());
  ASSERT_EQ(alone.people_size(), 1);
  EXPECT_EQ(alone.people(0).track(), 1);
  ASSERT_EQ(alone.left_out_size(), 1);
  EXPECT_EQ(alone.left_out(0).track(), 0);
  EXPECT_EQ(alone.left_out(0).reason(), "no target names this track");
  const auto& a = alone.people(0).joints2d().data();
  const auto& b = both.people(1).joints2d().data();
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-2) << i;
}

// RenderView of a scene draws everyone: EDN person k in colour set k, OpenPose every body.
TEST_F(SceneTest, RenderViewDrawsEveryoneInTheirOwnColours) {
  v1::RenderViewRequest req;
  *req.mutable_scene()->mutable_source_file() = DuetFile();
  *req.mutable_scene()->add_targets() = InlineTarget();
  auto stub = server_->stub();
  std::vector<v1::RenderViewResponse> frames;
  const grpc::Status s = RenderAll(stub.get(), req, &frames);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(frames[0].width(), 1280);
  EXPECT_EQ(frames[0].method(), v1::RETARGET_METHOD_LIFTED_3D);
  const std::string& png = frames[0].png();
  const cv::Mat image = cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  // The neck's disc of each person in its own colour set (imdecode gives BGR, as drawn).
  auto has = [&](const cv::Vec3b& colour) {
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        if (image.at<cv::Vec3b>(y, x) == colour) return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(has(render::EdnColourSet(0)[1]));
  EXPECT_TRUE(has(render::EdnColourSet(1)[1]));
  EXPECT_NE(render::EdnColourSet(0)[1], render::EdnColourSet(1)[1]);

  req.mutable_scene()->set_method(v1::RETARGET_METHOD_DECODER);
  req.add_yaws(0.5);
  const grpc::Status turned = RenderAll(stub.get(), req, nullptr);
  EXPECT_EQ(turned.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StrContains(turned.error_message(), "yaws: a scene is drawn"))
      << turned.error_message();
  req.clear_yaws();
  req.mutable_scene()->mutable_targets(0)->add_tracks(7);
  const grpc::Status bad = RenderAll(stub.get(), req, nullptr);
  EXPECT_TRUE(absl::StrContains(bad.error_message(), "scene.targets[0].tracks[0]: track 7"))
      << bad.error_message();
}

TEST_F(SceneTest, ASequenceIsASceneOfOne) {
  v1::RetargetSceneRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 32);
  *req.add_targets() = InlineTarget();
  v1::RetargetSceneResponse resp;
  ASSERT_TRUE(Scene(req, &resp).ok());
  ASSERT_EQ(resp.tracks_size(), 1);
  ASSERT_EQ(resp.people_size(), 1);
  EXPECT_EQ(resp.people(0).joints2d().frames(), 32);
  EXPECT_EQ(resp.width(), 640);
}

TEST_F(SceneTest, PeopleSeenInTooFewFramesAreNamedOrLeftOut) {
  v1::RetargetSceneRequest everyone;
  *everyone.mutable_source_file() = DuetFile(/*flicker=*/true);
  *everyone.add_targets() = InlineTarget();
  v1::RetargetSceneResponse resp;
  ASSERT_TRUE(Scene(everyone, &resp).ok());
  EXPECT_EQ(resp.tracks_size(), 3);
  EXPECT_EQ(resp.people_size(), 2);
  ASSERT_EQ(resp.left_out_size(), 1);
  EXPECT_EQ(resp.left_out(0).track(), 2);
  EXPECT_TRUE(absl::StrContains(resp.left_out(0).reason(), "seen in 3 frames (10-12)"))
      << resp.left_out(0).reason();

  v1::RetargetSceneRequest each = everyone;
  *each.add_targets() = InlineTarget();
  *each.add_targets() = InlineTarget();
  ExpectRefused(each, "targets[2]: track 2 is seen in 3 frames (10-12); a person needs at least 8");
  v1::RetargetSceneRequest named = everyone;
  named.mutable_targets(0)->add_tracks(2);
  ExpectRefused(named, "targets[0].tracks[0]: track 2 is seen in 3 frames");
}

TEST_F(SceneTest, BadCastsSayWhatWasWrong) {
  v1::RetargetSceneRequest base;
  *base.mutable_source_file() = DuetFile();
  ExpectRefused(base,
                "targets: required: one target for everyone, one per person in track "
                "order, or targets naming their tracks (the source shows 2 people "
                "(tracks 0-1)");
  v1::RetargetSceneRequest three = base;
  for (int i = 0; i < 3; ++i) *three.add_targets() = InlineTarget();
  ExpectRefused(three, "targets: 3 targets for 2 people (tracks 0-1)");
  v1::RetargetSceneRequest unknown = base;
  *unknown.add_targets() = InlineTarget();
  unknown.mutable_targets(0)->add_tracks(5);
  ExpectRefused(unknown, "targets[0].tracks[0]: track 5 does not exist; the source shows 2 people");
  v1::RetargetSceneRequest twice = unknown;
  twice.mutable_targets(0)->set_tracks(0, 1);
  *twice.add_targets() = InlineTarget();
  twice.mutable_targets(1)->add_tracks(1);
  ExpectRefused(twice, "targets[1].tracks[0]: track 1 is already given to targets[0]");
  v1::RetargetSceneRequest mixed = twice;
  mixed.mutable_targets(1)->clear_tracks();
  ExpectRefused(mixed, "targets[1].tracks: name the tracks of every target or of none");
  v1::RetargetSceneRequest unset = base;
  unset.add_targets();
  ExpectRefused(unset, "targets[0]: set actor_id, target_sequence or target_file");
  v1::RetargetSceneRequest person = base;
  *person.add_targets() = InlineTarget();
  person.mutable_source_file()->set_person(1);
  ExpectRefused(person, "source_file.person: a scene takes everyone the file shows");
  v1::RetargetSceneRequest no_source;
  *no_source.add_targets() = InlineTarget();
  ExpectRefused(no_source, "source: required");
  v1::RetargetSceneRequest actor = base;
  actor.add_targets()->set_actor_id("nobody-here");
  const grpc::Status s = Scene(actor);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
