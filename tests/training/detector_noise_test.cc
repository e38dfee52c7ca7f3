// The detector fault model (training/detector_noise.h), the rules' temporal filters
// (evaluation/temporal_filters.h) and the jitter metrics (evaluation/metrics.h).
#include "training/detector_noise.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <vector>

#include "evaluation/metrics.h"
#include "evaluation/temporal_filters.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

// A walking figure seen from the side (metres, y down): [frames, 15, 2].
std::vector<float> SideOnWalker(int64_t frames) {
  SyntheticOptions o;
  o.frames = frames;
  o.heading = 1.5707963;  // facing +X: seen side-on from the camera on +Z
  const auto p3 = SynthesizeMotion(BodyShape{}, o);
  std::vector<float> xy(frames * kNumJoints * 2);
  for (int64_t i = 0; i < frames * kNumJoints; ++i) {
    xy[i * 2] = p3[i * 3];
    xy[i * 2 + 1] = 2.0f - p3[i * 3 + 1];
  }
  return xy;
}

TEST(DetectorNoiseTest, SeededAndScaledByItsStrength) {
  const int64_t t = 600;
  const auto clean = SideOnWalker(t);
  auto a = AddDetectorNoise(clean, t, 1.7, 5);
  auto b = AddDetectorNoise(clean, t, 1.7, 5);
  auto c = AddDetectorNoise(clean, t, 1.7, 6);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->xy, b->xy);
  EXPECT_EQ(a->confidence, b->confidence);
  EXPECT_NE(a->xy, c->xy);
  // Every kind of fault shows in a 20 s clip; missing points are (0, 0) with confidence 0.
  EXPECT_GT(a->report.missing_points, 0.02 * t * kNumJoints);
  EXPECT_GT(a->report.outlier_points, 0);
  EXPECT_GT(a->report.swapped_frames, 0);
  int64_t zero = 0;
  for (int64_t i = 0; i < t * kNumJoints; ++i) {
    EXPECT_GE(a->confidence[i], 0.0f);
    EXPECT_LE(a->confidence[i], 1.0f);
    if (a->confidence[i] == 0) {
      ++zero;
      EXPECT_EQ(a->xy[i * 2], 0.0f);
      EXPECT_EQ(a->xy[i * 2 + 1], 0.0f);
    }
  }
  EXPECT_EQ(zero, a->report.missing_points);
  // Strength 0: the clean clip, with confidences.
  DetectorNoiseOptions none;
  none.strength = 0;
  auto d = AddDetectorNoise(clean, t, 1.7, 5, none);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->xy, clean);
  EXPECT_EQ(d->report.missing_points + d->report.outlier_points + d->report.swapped_frames, 0);
  // Twice the strength shakes a still point about twice as much (frame-to-frame motion of the
  // nose, which the walk barely moves, against a clean clip).
  auto shake = [&](double strength) {
    DetectorNoiseOptions o;
    o.strength = strength;
    auto n = AddDetectorNoise(clean, t, 1.7, 9, o);
    double sum = 0;
    int64_t count = 0;
    for (int64_t f = 1; f < t; ++f) {
      const int64_t i = f * kNumJoints + kNose, k = (f - 1) * kNumJoints + kNose;
      if (n->confidence[i] < 0.5f || n->confidence[k] < 0.5f) continue;
      const double dx = (n->xy[i * 2] - clean[i * 2]) - (n->xy[k * 2] - clean[k * 2]);
      sum += std::abs(dx);
      ++count;
    }
    return sum / static_cast<double>(count);
  };
  EXPECT_NEAR(shake(2.0) / shake(1.0), 2.0, 0.3);
}

TEST(DetectorNoiseTest, RefusesBadArguments) {
  const auto clean = SideOnWalker(10);
  EXPECT_FALSE(AddDetectorNoise(clean, 11, 1.7, 1).ok());
  EXPECT_FALSE(AddDetectorNoise(clean, 10, 0, 1).ok());
  DetectorNoiseOptions o;
  o.strength = -1;
  EXPECT_FALSE(AddDetectorNoise(clean, 10, 1.7, 1, o).ok());
}

TEST(TemporalFiltersTest, SavitzkyGolayKeepsAParabolaToTheEndsAndCalmsNoise) {
  const int64_t t = 30;
  auto time = torch::arange(t, torch::kFloat64).view({t, 1, 1});
  auto parabola = (0.5 * time * time - 3 * time + 2).expand({t, kNumJoints, 2}).to(torch::kFloat32);
  auto kept = SavitzkyGolay(parabola);
  EXPECT_LT((kept - parabola).abs().max().item<double>(), 1e-3);
  torch::manual_seed(1);
  auto noise = torch::randn({400, kNumJoints, 2});
  EXPECT_LT(SavitzkyGolay(noise).std().item<double>(), 0.75 * noise.std().item<double>());
  // Shorter than the window: the longest odd window that fits.
  auto four = parabola.narrow(0, 0, 4);
  EXPECT_EQ(SavitzkyGolay(four).sizes(), four.sizes());
}

TEST(TemporalFiltersTest, OneEuroKeepsAStillPointAndFollowsAStep) {
  auto still = torch::full({60, kNumJoints, 2}, 3.0f);
  EXPECT_LT((OneEuro(still, 1.7) - still).abs().max().item<double>(), 1e-6);
  // A small step (1.7 px on a 500 px body) is followed slowly, a large one (150 px) at once.
  for (float size : {0.00578f, 0.51f}) {
    auto step = torch::zeros({60, kNumJoints, 2});
    step.narrow(0, 20, 40).fill_(size);
    auto out = OneEuro(step, 1.7) / size;
    if (size < 0.1f) {
      EXPECT_LT(out[20][0][0].item<float>(), 0.5f);
    } else {
      EXPECT_GT(out[20][0][0].item<float>(), 0.9f);
    }
    EXPECT_GT(out[59][0][0].item<float>(), 0.99f);
  }
}

TEST(JitterMetricsTest, AccelerationAndLimbVariation) {
  const int64_t t = 10;
  auto time = torch::arange(t, torch::kFloat32).view({t, 1, 1});
  auto parabola = (time * time).expand({t, kNumJoints, 2}).contiguous();  // a = (2, 2) a frame
  EXPECT_NEAR(MeanAcceleration(parabola, 2.0), std::sqrt(8.0) / 2.0, 1e-9);
  auto e = HipAlignedErrors(parabola, parabola, 1.0);
  EXPECT_EQ(e.acceleration, 0);
  EXPECT_EQ(e.acceleration_count, (t - 2) * kNumJoints);
  auto still = torch::zeros({t, kNumJoints, 2});
  auto moved = HipAlignedErrors(still, parabola, 2.0);
  EXPECT_NEAR(moved.acceleration_error(), std::sqrt(8.0) / 2.0, 1e-9);
  // A body whose limbs never change length varies by 0; one whose limbs breathe, by more.
  auto pose = torch::rand({1, kNumJoints, 2});
  EXPECT_NEAR(LimbLengthVariation(pose.expand({t, kNumJoints, 2})), 0.0, 1e-6);
  auto breathing = pose.expand({t, kNumJoints, 2}) * (1 + 0.1 * torch::sin(time));
  EXPECT_GT(LimbLengthVariation(breathing), 0.03);
}

}  // namespace
}  // namespace transmomo
