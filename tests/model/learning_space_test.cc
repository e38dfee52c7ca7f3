// Pre/post-processing: the round trip back to pixels, the robust height, the localized layout.
#include "model/learning_space.h"

#include <gtest/gtest.h>

#include "model/skeleton.h"

namespace transmomo {
namespace {

// A walking-ish stick figure in pixels, 180 px tall, moving right by 2 px per frame.
torch::Tensor StickFigure(int64_t t) {
  const float base[kNumJoints][2] = {{0, -170},  {0, -150},  {-20, -150}, {-25, -120}, {-28, -90},
                                     {20, -150}, {25, -120}, {28, -90},   {0, -90},    {-10, -90},
                                     {-12, -45}, {-12, 0},   {10, -90},   {12, -45},   {12, 0}};
  auto j = torch::empty({1, t, kNumJoints, 2});
  auto a = j.accessor<float, 4>();
  for (int64_t f = 0; f < t; ++f) {
    for (int k = 0; k < kNumJoints; ++k) {
      a[0][f][k][0] = 300 + base[k][0] + 2.0f * f + 3.0f * std::sin(0.3f * f + k);
      a[0][f][k][1] = 400 + base[k][1] + 2.0f * std::cos(0.2f * f * k);
    }
  }
  return j;
}

TEST(LearningSpaceTest, RoundTripBackToPixels) {
  torch::manual_seed(0);
  NormStats stats{torch::randn({15, 2}) * 0.1, torch::rand({15, 2}) + 0.1};
  for (int64_t t : {1, 2, 64, 1000}) {
    auto joints = StickFigure(t);
    PlacementTensors placement;
    auto x = ToLearningSpace(joints, stats, &placement);
    ASSERT_EQ(x.sizes(), torch::IntArrayRef({1, 30, t}));
    auto back = FromLearningSpace2d(x, stats, placement);
    EXPECT_LT((back - joints).abs().max().item<float>(), 1e-3) << "T=" << t;
  }
}

TEST(LearningSpaceTest, RobustHeightIsTheLimbChainLength) {
  auto joints = StickFigure(30);
  joints.select(2, kNeck).copy_(0.5 *
                                (joints.select(2, kRShoulder) + joints.select(2, kLShoulder)));
  joints.select(2, kMidHip).copy_(0.5 * (joints.select(2, kRHip) + joints.select(2, kLHip)));
  const float h = RobustBodyHeight(joints).item<float>();
  EXPECT_GT(h, 150);
  EXPECT_LT(h, 200);
  // Scaling the picture scales the height; moving it does not change it.
  EXPECT_NEAR(RobustBodyHeight(joints * 0.5).item<float>(), 0.5f * h, 1e-3);
  EXPECT_NEAR(RobustBodyHeight(joints + 1000).item<float>(), h, 1e-2);
}

TEST(LearningSpaceTest, LocalizeLayoutAndVelocity) {
  auto joints = StickFigure(3);
  auto local = Localize(joints);
  ASSERT_EQ(local.sizes(), torch::IntArrayRef({1, 3, 15, 2}));
  // Slot 8 holds R_hip (joint 9) relative to the mid-hip; slot 14 the root velocity.
  EXPECT_TRUE(torch::allclose(local[0][1][8], joints[0][1][9] - joints[0][1][8]));
  EXPECT_TRUE(torch::allclose(local[0][0][14], torch::zeros({2})));
  EXPECT_TRUE(torch::allclose(local[0][2][14], joints[0][2][8] - joints[0][1][8]));
  // The learning space is invariant to where the person stands and how big the picture is.
  NormStats stats = NormStats::Identity();
  auto a = ToLearningSpace(joints, stats);
  auto b = ToLearningSpace(joints * 3 + 50, stats);
  EXPECT_TRUE(torch::allclose(a, b, 1e-4, 1e-4));
}

TEST(LearningSpaceTest, ThreeDimensionalInverseUsesHorizontalStatsForDepth) {
  NormStats stats{torch::ones({15, 2}), torch::full({15, 2}, 2.0)};
  auto x = torch::zeros({1, 45, 8});
  auto local = Destandardize3d(x, stats);
  EXPECT_TRUE(torch::allclose(local, torch::ones({1, 8, 15, 3})));
}

}  // namespace
}  // namespace transmomo
