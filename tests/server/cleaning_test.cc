// The cleaning through the service (random-weights model): what each Smoothing mode does to a
// detection with an outlier, a missing point and a swap of the legs, what every response
// reports of it (Cleaning), the Gaussian of older clients (smoothing_sigma alone), and the
// hands and feet beside the body following a swap the cleaning undid. The validation of the
// fields is rows of validation_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "formats/body_parts.h"
#include "formats/keypoint_clip.h"
#include "server/engine/engine.h"
#include "server/types/clip.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"

namespace transmomo::testing {
namespace {

using Stub = v1::Retargeter::Stub;
constexpr int kFrames = 64;
constexpr int kOutlierFrame = 40, kMissingFrame = 10;
constexpr int kLWrist = 7, kRKnee = 10;

// The dancer with a detector's faults: the left wrist thrown 90 px away (about 30 % of the
// body's height) with a low confidence in one frame, the right knee missing in another, and
// the legs swapped left for right in frames 20-22.
v1::KeypointSequence Faulty() {
  v1::KeypointSequence s = MakeSequence(Figure::kDancer, kFrames);
  auto at = [&](int f, int j, int d) { return (f * 15 + j) * 3 + d; };
  s.set_data(at(kOutlierFrame, kLWrist, 0), s.data(at(kOutlierFrame, kLWrist, 0)) + 90);
  s.set_data(at(kOutlierFrame, kLWrist, 2), 0.2f);
  for (int d = 0; d < 3; ++d) s.set_data(at(kMissingFrame, kRKnee, d), 0);
  for (int f = 20; f < 23; ++f) {
    for (auto [r, l] : {std::pair{9, 12}, std::pair{10, 13}, std::pair{11, 14}}) {
      for (int d = 0; d < 3; ++d) {
        const float v = s.data(at(f, r, d));
        s.set_data(at(f, r, d), s.data(at(f, l, d)));
        s.set_data(at(f, l, d), v);
      }
    }
  }
  return s;
}

class CleaningTest : public FreshServerTest {
 protected:
  // The lifted 3D retarget of `source` onto itself in the source's view: every length ratio 1,
  // so joints2d is the source as the server cleaned it.
  v1::RetargetResponse OntoItself(const v1::KeypointSequence& source, v1::Smoothing smoothing,
                                  double sigma = 0) {
    v1::RetargetRequest req;
    *req.mutable_source() = source;
    *req.mutable_target_sequence() = source;
    req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
    req.set_view(v1::VIEW_MODE_SOURCE);
    req.set_smoothing(smoothing);
    req.set_smoothing_sigma(sigma);
    v1::RetargetResponse resp;
    grpc::ClientContext ctx;
    const grpc::Status s = stub_->Retarget(&ctx, req, &resp);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return resp;
  }
  // What `c` reports: the mode it ran, and the points filled, outliers dropped and swaps undone.
  static void ExpectCleaning(const v1::Cleaning& c, v1::Smoothing smoothing, int filled,
                             int outliers, int swaps) {
    EXPECT_EQ(c.smoothing(), smoothing);
    EXPECT_EQ(c.filled_points(), filled);
    EXPECT_EQ(c.outliers_dropped(), outliers);
    EXPECT_EQ(c.swaps_undone(), swaps);
  }
  // Distance of the result's left wrist in the outlier's frame from the clean dancer's.
  static double OutlierError(const v1::RetargetResponse& resp) {
    const v1::KeypointSequence clean = MakeSequence(Figure::kDancer, kFrames);
    const int i = (kOutlierFrame * 15 + kLWrist) * 3;
    return std::hypot(resp.joints2d().data(i) - clean.data(i),
                      resp.joints2d().data(i + 1) - clean.data(i + 1));
  }
};

TEST_F(CleaningTest, TheRobustDefaultRepairsAndReportsWhatItDid) {
  const v1::RetargetResponse robust = OntoItself(Faulty(), v1::SMOOTHING_UNSPECIFIED);
  ExpectCleaning(robust.source_cleaning(), v1::SMOOTHING_ROBUST, 1, 1, 3);
  EXPECT_EQ(robust.source_filled_points(), 1);
  ASSERT_TRUE(robust.has_target_cleaning());  // an inline target is cleaned the same way
  EXPECT_EQ(robust.target_cleaning().swaps_undone(), 3);
  EXPECT_LT(OutlierError(robust), 5.0);

  // Off: the points as detected, the outlier kept.
  const v1::RetargetResponse off = OntoItself(Faulty(), v1::SMOOTHING_OFF);
  ExpectCleaning(off.source_cleaning(), v1::SMOOTHING_OFF, 1, 0, 0);
  EXPECT_GT(OutlierError(off), 80.0);
}

TEST_F(CleaningTest, AGaussianByNameOrBySigmaAloneRepairsThenSmooths) {
  for (v1::Smoothing mode : {v1::SMOOTHING_GAUSSIAN, v1::SMOOTHING_UNSPECIFIED}) {
    const v1::RetargetResponse r = OntoItself(Faulty(), mode, 2.0);
    ExpectCleaning(r.source_cleaning(), v1::SMOOTHING_GAUSSIAN, 1, 1, 3);
    EXPECT_EQ(r.source_cleaning().smoothing_sigma(), 2.0);
    EXPECT_LT(OutlierError(r), 10.0);
  }
}

TEST_F(CleaningTest, EncodeCreateActorAndRenderViewReportTheirCleaning) {
  {
    v1::EncodeRequest req;
    *req.mutable_sequence() = Faulty();
    v1::EncodeResponse resp;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->Encode(&ctx, req, &resp).ok());
    ExpectCleaning(resp.cleaning(), v1::SMOOTHING_ROBUST, 1, 1, 3);
    EXPECT_EQ(resp.filled_points(), resp.cleaning().filled_points());
  }
  {
    v1::CreateActorRequest req;
    req.set_actor_id("faulty");
    *req.mutable_sequence() = Faulty();
    req.set_smoothing(v1::SMOOTHING_OFF);
    v1::CreateActorResponse resp;
    grpc::ClientContext ctx;
    ASSERT_TRUE(stub_->CreateActor(&ctx, req, &resp).ok());
    ExpectCleaning(resp.cleaning(), v1::SMOOTHING_OFF, 1, 0, 0);
  }
  {
    v1::RenderViewRequest req;
    *req.mutable_sequence() = Faulty();
    req.set_width(64);
    req.set_height(48);
    std::vector<v1::RenderViewResponse> frames;
    ASSERT_TRUE(RenderAll(stub_.get(), req, &frames).ok());
    ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
    EXPECT_EQ(frames[0].cleaning().swaps_undone(), 3);
  }
}

// Engine::Prepare: where the cleaning exchanged the legs (or arms) back, the feet (or hands)
// beside the body are exchanged with them.
TEST(EngineCleaningTest, HandsAndFeetFollowAnUndoneSwap) {
  auto engine = server::Engine::Load(MakeTestModelFile(), {});
  ASSERT_TRUE(engine.ok()) << engine.status();
  const v1::KeypointSequence seq = Faulty();
  // BODY_25: our 15 joints, the head missing, the feet marked by side: x = 1 on the left
  // foot's points (19-21), 2 on the right's (22-24).
  formats::KeypointClip clip;
  clip.layout = formats::KeypointLayout::kBody25;
  clip.frames = kFrames;
  clip.width = 640, clip.height = 480, clip.fps = 30;
  for (int f = 0; f < kFrames; ++f) {
    clip.data.insert(clip.data.end(), seq.data().begin() + f * 45,
                     seq.data().begin() + (f + 1) * 45);
    clip.data.insert(clip.data.end(), 4 * 3, 0.f);
    for (int p = 0; p < 6; ++p)
      clip.data.insert(clip.data.end(), {p < 3 ? 1.0f : 2.0f, 1.0f, 0.9f});
  }
  auto prepared = (*engine)->Prepare(clip, {});
  ASSERT_TRUE(prepared.ok()) << prepared.status();
  EXPECT_EQ(prepared->cleaning.swaps_undone, 3);
  const formats::BodyParts parts = prepared->parts();
  for (int f : {19, 20, 22, 23}) {
    const float left = parts.feet[f * 18];
    EXPECT_EQ(left, f >= 20 && f < 23 ? 2.0f : 1.0f) << "frame " << f;
  }
}

}  // namespace
}  // namespace transmomo::testing
