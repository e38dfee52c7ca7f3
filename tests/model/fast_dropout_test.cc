// FastDropout (model/fast_dropout.h): torch::nn::Dropout's semantics (keep with probability
// 1 - p, scale kept values by 1 / (1 - p)), reproducible from the global seed at any thread
// count, a constant mask for autograd, p == 0 as the identity.
#include "model/fast_dropout.h"

#include <gtest/gtest.h>

namespace transmomo {
namespace {

TEST(FastDropoutTest, KeepsOneMinusPOfTheValuesScaledByItsInverse) {
  torch::manual_seed(3);
  const double p = 0.2;
  auto x = torch::rand({1000, 1000}) + 1.0f;  // no zeros of its own
  auto y = FastDropout(x, p);
  ASSERT_EQ(y.sizes(), x.sizes());
  auto kept = y != 0;
  const double kept_fraction = kept.to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(kept_fraction, 1 - p, 0.002);  // 1 M draws: 6 standard deviations
  // Kept values are x / (1 - p), exactly as LibTorch's dropout scales them.
  auto expected = x * static_cast<float>(1.0 / (1.0 - p));
  EXPECT_TRUE(torch::equal(y.masked_select(kept), expected.masked_select(kept)));
  // No structure in the mask: every quarter of a 64-bit word drops at the same rate.
  auto flat = kept.flatten().to(torch::kFloat64);
  for (int k = 0; k < 4; ++k) {
    const double f = flat.slice(0, k, flat.numel(), 4).mean().item<double>();
    EXPECT_NEAR(f, 1 - p, 0.004) << "lane " << k;
  }
}

TEST(FastDropoutTest, TheSeedDecidesTheMaskWhateverTheThreadCount) {
  const int threads = at::get_num_threads();
  auto x = torch::ones({300, 700});  // several 64 K-element chunks
  torch::manual_seed(11);
  at::set_num_threads(1);
  auto a = FastDropout(x, 0.3);
  torch::manual_seed(11);
  at::set_num_threads(2);
  auto b = FastDropout(x, 0.3);
  at::set_num_threads(threads);
  EXPECT_TRUE(torch::equal(a, b));
  EXPECT_FALSE(torch::equal(a, FastDropout(x, 0.3)));  // the next draw differs
}

TEST(FastDropoutTest, GradientIsTheMask) {
  torch::manual_seed(5);
  auto x = torch::randn({64, 128}).requires_grad_(true);
  auto y = FastDropout(x, 0.5);
  y.sum().backward();
  // d(sum y)/dx is the mask itself: 0 where dropped, 2 where kept.
  auto g = x.grad();
  EXPECT_TRUE(torch::equal(g, (y != 0).to(torch::kFloat32) * 2.0f));
}

TEST(FastDropoutTest, ZeroProbabilityIsTheIdentityAndBadProbabilitiesAreRefused) {
  auto x = torch::randn({10});
  EXPECT_TRUE(FastDropout(x, 0.0).is_same(x));
  EXPECT_THROW(FastDropout(x, 1.0), c10::Error);
  EXPECT_THROW(FastDropout(x, -0.1), c10::Error);
  EXPECT_THROW(FastDropout(x.to(torch::kFloat64), 0.2), c10::Error);
}

}  // namespace
}  // namespace transmomo
