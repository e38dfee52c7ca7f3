// The conversion layer and the engine below the gRPC edge: joint layout conversion, the
// per-frame yaw projection against the model's own Decode(yaw), deadlines before inference.
#include <gtest/gtest.h>

#include <cmath>

#include "server/engine.h"
#include "server/joint_layouts.h"
#include "server/proto_conversion.h"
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
  auto codes = engine_->Encode(clip_, false, absl::InfiniteFuture());
  ASSERT_TRUE(codes.ok());
  auto flat = engine_->Decode(*codes, 0, absl::InfiniteFuture());
  ASSERT_TRUE(flat.ok());
  for (double yaw : {0.7, -2.0}) {
    auto turned = engine_->Decode(*codes, yaw, absl::InfiniteFuture());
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
  auto codes = engine_->Encode(clip_, false, absl::Now() - absl::Seconds(1));
  EXPECT_EQ(codes.status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(codes.status().message().find("before inference"), std::string::npos);
}

TEST_F(EngineTest, StructureOnlyHasNoMotion) {
  auto codes = engine_->Encode(clip_, true, absl::InfiniteFuture());
  ASSERT_TRUE(codes.ok());
  EXPECT_TRUE(codes->motion.values.empty());
  EXPECT_EQ(codes->body.size(), 256u);
  EXPECT_EQ(codes->view.size(), 8u);
}

}  // namespace
}  // namespace transmomo::server
