// network_rate_test.cc: the frame-rate conversion around the network (model/network_rate.h):
// which clips are converted, how many frames the network sees, exact round trips.
#include "model/network_rate.h"

#include <gtest/gtest.h>

namespace transmomo {
namespace {

TEST(NetworkRateTest, OnlyClipsSlowerThanTheMinimumAreConverted) {
  EXPECT_TRUE(NetworkRate(10, 15).converted());
  EXPECT_TRUE(NetworkRate(10, 25).converted());
  EXPECT_FALSE(NetworkRate(10, 29.97).converted());
  EXPECT_FALSE(NetworkRate(10, 30).converted());
  EXPECT_FALSE(NetworkRate(10, 60).converted());
  EXPECT_FALSE(NetworkRate(1, 15).converted());       // one frame has no time axis
  EXPECT_FALSE(NetworkRate(10, 15, 0).converted());   // the experiments' "never"
  EXPECT_TRUE(NetworkRate(10, 60, 500).converted());  // and "always"
  // The network's frames cover the clip: 10 frames at 15 fps span 0.6 s = 18 intervals at 30.
  EXPECT_EQ(NetworkRate(10, 15).network_frames(), 19);
  EXPECT_DOUBLE_EQ(NetworkRate(10, 15).network_fps(), 30);
  // 10 frames at 24 fps span 0.375 s = 11.25 intervals at 30: 12 frames at 29.33 fps.
  EXPECT_EQ(NetworkRate(10, 24).network_frames(), 12);
  EXPECT_NEAR(NetworkRate(10, 24).network_fps(), 11 * 24.0 / 9, 1e-12);
  EXPECT_EQ(NetworkRate(10, 30).network_frames(), 10);
  EXPECT_EQ(NetworkRate(10, 60, 500).network_frames(), 6);  // 0.15 s = 4.5 intervals at 30
}

TEST(NetworkRateTest, NetworkFramesInterpolateTheClipLinearly) {
  // One joint, D = 1: values f^2 at 24 fps. 10 frames -> 12 network frames, frame m at clip
  // position 9m/11; network frame 1 lies between 0 and 1 (weight 9/11), frame 11 on the last.
  auto x = (torch::arange(10, torch::kFloat32).pow(2)).view({10, 1, 1});
  const NetworkRate film(10, 24);
  auto y = film.ToNetwork(x);
  ASSERT_EQ(y.sizes(), (std::vector<int64_t>{12, 1, 1}));
  EXPECT_NEAR(y[0][0][0].item<float>(), 0, 1e-5);
  EXPECT_NEAR(y[1][0][0].item<float>(), 9.f / 11, 1e-5);
  const float p = 9.f * 6 / 11;  // network frame 6: between clip frames 4 and 5
  EXPECT_NEAR(y[6][0][0].item<float>(), 16 + (p - 4) * 9, 1e-4);
  EXPECT_NEAR(y[11][0][0].item<float>(), 81, 1e-4);
}

TEST(NetworkRateTest, RoundTripsAreExactWhereTheyCanBe) {
  // Any clip at 15 fps: the network's even frames are the clip's frames.
  auto clip = torch::randn({9, 15, 2});
  const NetworkRate half(9, 15);
  auto network = half.ToNetwork(clip);
  ASSERT_EQ(network.size(0), 17);
  EXPECT_TRUE(torch::equal(network.index({torch::indexing::Slice(0, 17, 2)}), clip));
  EXPECT_TRUE(torch::allclose(network[1], 0.5 * (clip[0] + clip[1]), 1e-6, 1e-6));
  EXPECT_TRUE(torch::allclose(half.FromNetwork(network), clip, 1e-6, 1e-6));
  // Motion linear in time at 24 fps comes back exactly.
  auto t = torch::arange(10, torch::kFloat32).view({10, 1, 1}) * 0.5 + torch::randn({1, 15, 3});
  const NetworkRate film(10, 24);
  auto back = film.FromNetwork(film.ToNetwork(t));
  ASSERT_EQ(back.sizes(), t.sizes());
  EXPECT_TRUE(torch::allclose(back, t, 1e-5, 1e-5));
  // Unconverted clips are passed through as they are.
  const NetworkRate native(10, 30);
  EXPECT_TRUE(native.ToNetwork(t).is_same(t));
  EXPECT_TRUE(native.FromNetwork(t).is_same(t));
}

}  // namespace
}  // namespace transmomo
