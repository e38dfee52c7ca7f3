// The conversion layer and the engine below the gRPC edge: joint layout conversion, the
// per-frame yaw projection against the model's own Decode(yaw), deadlines before inference.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "server/engine.h"
#include "server/joint_layouts.h"
#include "server/proto_conversion.h"
#include "server/slot_pool.h"
#include "server/status_util.h"
#include "server/yaw_projection.h"
#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"

namespace transmomo::server {
namespace {

TEST(JointLayoutTest, Coco17DerivesNeckAndMidHip) {
  std::vector<float> coco(17 * 3);
  for (int c = 0; c < 17; ++c) coco[3 * c] = 10.f * c, coco[3 * c + 1] = c, coco[3 * c + 2] = 0.5f;
  coco[5 * 3 + 2] = 0.2f;  // l_shoulder less confident
  std::vector<float> xy, conf;
  ConvertToOurJoints(Layout::kCoco17, 1, coco.data(), &xy, &conf);
  EXPECT_FLOAT_EQ(xy[2 * 1], 55.f);    // neck = mid(l_shoulder 5, r_shoulder 6)
  EXPECT_FLOAT_EQ(conf[1], 0.2f);      // the smaller confidence
  EXPECT_FLOAT_EQ(xy[2 * 8], 115.f);   // mid-hip = mid(11, 12)
  EXPECT_FLOAT_EQ(xy[2 * 2], 60.f);    // RShoulder = COCO 6
  EXPECT_FLOAT_EQ(xy[2 * 14], 150.f);  // LAnkle = COCO 15
}

TEST(JointLayoutTest, Body25KeepsTheFirst15) {
  std::vector<float> b25(25 * 3);
  for (int j = 0; j < 25; ++j) b25[3 * j] = j, b25[3 * j + 1] = -j, b25[3 * j + 2] = 1;
  std::vector<float> xy, conf;
  ConvertToOurJoints(Layout::kBody25, 1, b25.data(), &xy, &conf);
  ASSERT_EQ(xy.size(), 30u);
  EXPECT_EQ(xy[2 * 14], 14);
  EXPECT_EQ(xy[2 * 14 + 1], -14);
}

TEST(TurntableTest, YawIndexing) {
  const std::vector<double> yaws = {0, 1, 2};
  EXPECT_EQ(TurntableYaw(yaws, 0, 6), 0);
  EXPECT_EQ(TurntableYaw(yaws, 1, 6), 0);
  EXPECT_EQ(TurntableYaw(yaws, 2, 6), 1);
  EXPECT_EQ(TurntableYaw(yaws, 5, 6), 2);
  EXPECT_EQ(TurntableYaw({}, 5, 6), 0);
}

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto e = Engine::Load(testing::MakeTestModelFile(), {});
    ASSERT_TRUE(e.ok()) << e.status();
    engine_ = *std::move(e);
    auto clip = ClipFromProto(testing::MakeSequence(testing::Figure::kDancer, 45), "s", {});
    ASSERT_TRUE(clip.ok());
    auto p = engine_->Prepare(*clip, 0);
    ASSERT_TRUE(p.ok());
    clip_ = *p;
  }
  std::unique_ptr<Engine> engine_;
  PreparedClip clip_;
};

TEST_F(EngineTest, PerFrameProjectionMatchesDecodeAtYaw) {
  auto codes = engine_->Encode(clip_, false, CallContext());
  ASSERT_TRUE(codes.ok());
  auto flat = engine_->Decode(*codes, 0, CallContext());
  ASSERT_TRUE(flat.ok());
  for (double yaw : {0.7, -2.0}) {
    auto turned = engine_->Decode(*codes, yaw, CallContext());
    ASSERT_TRUE(turned.ok());
    const auto mine = ProjectAtYaws(flat->joints3d, flat->frames, codes->placement.start_x,
                                    std::vector<double>(flat->frames, yaw));
    ASSERT_EQ(mine.size(), turned->joints2d.size());
    for (size_t i = 0; i < mine.size(); ++i) {
      ASSERT_NEAR(mine[i], turned->joints2d[i], 1e-2) << "yaw " << yaw << " at " << i;
    }
  }
}

TEST_F(EngineTest, DeadlineCheckedBeforeInference) {
  auto codes = engine_->Encode(clip_, false, CallContext{absl::Now() - absl::Seconds(1), {}});
  EXPECT_EQ(codes.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(codes.status().message().find("before inference"), std::string::npos);
}

TEST_F(EngineTest, StructureOnlyHasNoMotion) {
  auto codes = engine_->Encode(clip_, true, CallContext());
  ASSERT_TRUE(codes.ok());
  EXPECT_TRUE(codes->motion.values.empty());
  EXPECT_EQ(codes->body.size(), 256u);
  EXPECT_EQ(codes->view.size(), 8u);
}

// Codes far outside anything the conversion layer lets through: the engine itself must not
// report the model's NaN / infinite output as a result.
TEST_F(EngineTest, NonFiniteModelOutputIsInternal) {
  auto codes = engine_->Encode(clip_, false, CallContext());
  ASSERT_TRUE(codes.ok());
  for (float& v : codes->body) v = 3e38f;
  auto decoded = engine_->Decode(*codes, 0, CallContext());
  ASSERT_EQ(decoded.status().code(), absl::StatusCode::kInternal) << decoded.status();
  EXPECT_NE(decoded.status().message().find("the model produced non-finite values"),
            std::string::npos);
  EXPECT_TRUE(IsClientVisible(decoded.status()));
  EXPECT_EQ(ToGrpcStatus(decoded.status()).error_message(), decoded.status().message());
}

TEST_F(EngineTest, CancelledBeforeInference) {
  auto codes =
      engine_->Encode(clip_, false, CallContext{absl::InfiniteFuture(), [] { return true; }});
  EXPECT_EQ(codes.status().code(), absl::StatusCode::kCancelled) << codes.status();
}

TEST(SlotPoolTest, WaitEndsAtTheDeadlineOrOnCancellation) {
  SlotPool pool(1);
  ASSERT_TRUE(pool.Acquire(absl::InfiniteFuture()).ok());
  const absl::Time start = absl::Now();
  auto s = pool.Acquire(absl::Now() + absl::Milliseconds(100));
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(90));

  std::atomic<bool> cancelled{false};
  std::thread canceller([&] {
    absl::SleepFor(absl::Milliseconds(100));
    cancelled = true;
  });
  const absl::Time wait_start = absl::Now();
  s = pool.Acquire(absl::InfiniteFuture(), [&] { return cancelled.load(); });
  canceller.join();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled);
  EXPECT_LT(absl::Now() - wait_start, absl::Seconds(2));  // promptly, not at "no deadline"
  pool.Release();
  EXPECT_TRUE(pool.Acquire(absl::Now() + absl::Milliseconds(100)).ok());
}

TEST(StatusUtilTest, InternalDetailsStayOnTheServer) {
  const auto s = ToGrpcStatus(
      absl::InternalError("profile store /srv/secret/p.db: get: database disk image is malformed"));
  EXPECT_EQ(s.error_code(), grpc::INTERNAL);
  EXPECT_EQ(s.error_message().find("/srv"), std::string::npos) << s.error_message();
  EXPECT_EQ(s.error_message(), kInternalErrorMessage);
  EXPECT_EQ(ToGrpcStatus(absl::UnknownError("c10::Error at foo.cpp:12")).error_message(),
            kInternalErrorMessage);
  // Other codes keep their messages; a client-visible INTERNAL keeps its own.
  EXPECT_EQ(ToGrpcStatus(absl::InvalidArgumentError("x: bad")).error_message(), "x: bad");
  EXPECT_EQ(ToGrpcStatus(ClientVisible(absl::InternalError("m: non-finite"))).error_message(),
            "m: non-finite");
}

}  // namespace
}  // namespace transmomo::server
