// Loss functions against literal computations (model-reference.md §3.3).
#include "training/losses.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace transmomo {
namespace {

// The triplet loss written out per row and per pair of steps, as the reference's bmm form.
double LiteralTripletLoss(const torch::Tensor& a, const torch::Tensor& b, double neg_fraction,
                          double margin) {
  auto na = a / a.norm(2, 1, true).clamp_min(1e-8);
  auto nb = b / b.norm(2, 1, true).clamp_min(1e-8);
  const int64_t rows = a.size(0), steps = a.size(2);
  const int64_t keep = std::max<int64_t>(1, std::llround(neg_fraction * steps * steps));
  double total = 0;
  for (int64_t r = 0; r < rows; ++r) {
    auto s_aa = torch::mm(na[r].t(), na[r]), s_bb = torch::mm(nb[r].t(), nb[r]);
    auto s_ab = torch::mm(na[r].t(), nb[r]);
    for (const auto& diff : {(s_ab - s_aa).flatten(), (s_ab.t() - s_bb).flatten()}) {
      std::vector<float> v(diff.data_ptr<float>(), diff.data_ptr<float>() + diff.numel());
      std::sort(v.begin(), v.end(), std::greater<float>());
      for (int64_t i = 0; i < keep; ++i) total += std::max(0.0, v[i] + margin);
    }
  }
  return total / static_cast<double>(2 * rows * keep);
}

TEST(LossesTest, TemporalTripletLossIsTheLiteralPerRowComputation) {
  torch::manual_seed(3);
  for (int64_t steps : {1, 6, 9}) {
    auto a = torch::randn({5, 16, steps}), b = torch::randn({5, 16, steps});
    const double literal = LiteralTripletLoss(a, b, 0.5, 0.2);
    EXPECT_NEAR(TemporalTripletLoss(a, b).item<double>(), literal, 1e-5 * (1 + literal))
        << "T'=" << steps;
  }
  // Identical sequences: every difference is 0, so the loss is the margin.
  auto a = torch::randn({3, 8, 6});
  EXPECT_NEAR(TemporalTripletLoss(a, a).item<double>(), 0.2, 1e-6);
}

TEST(LossesTest, DiscriminatorLossOfRealsRepeatedIsThatOfTheRealsOnce) {
  // The trainer feeds the discriminator x once instead of repeated K times (trainer.cc).
  torch::manual_seed(4);
  auto fake = torch::randn({12, 8});
  auto real = torch::randn({4, 8}).requires_grad_(true);
  auto once = LsganDiscriminator(fake, real);
  auto grad_once = torch::autograd::grad({once}, {real})[0];
  auto repeated = LsganDiscriminator(fake, real.repeat_interleave(3, 0));
  auto grad_repeated = torch::autograd::grad({repeated}, {real})[0];
  EXPECT_NEAR(once.item<double>(), repeated.item<double>(), 1e-6);
  EXPECT_TRUE(torch::allclose(grad_once, grad_repeated, 1e-5, 1e-7));
}

}  // namespace
}  // namespace transmomo
