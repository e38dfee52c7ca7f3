// The robust front end (model/track_repair.h) and its place in the keypoint preparation
// (model/keypoint_preparation.h): the Whittaker smoother against a dense solve, swaps undone,
// outliers dropped, gaps filled, shake calmed, a clean clip kept, a mostly missing clip refused.
#include "model/track_repair.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <random>
#include <vector>

#include "model/keypoint_preparation.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

// A dancing (or walking) figure seen from the front: [frames, 15, 2] pixels (300 px per metre,
// y down; the body about 500 px tall).
std::vector<float> DancerPixels(int64_t frames, SyntheticStyle style = SyntheticStyle::kDance) {
  SyntheticOptions o;
  o.style = style;
  o.frames = frames;
  const auto p3 = SynthesizeMotion(BodyShape{}, o);
  std::vector<float> xy(frames * kNumJoints * 2);
  for (int64_t i = 0; i < frames * kNumJoints; ++i) {
    xy[i * 2] = 500.0f + 300.0f * p3[i * 3];
    xy[i * 2 + 1] = 600.0f - 300.0f * p3[i * 3 + 1];
  }
  return xy;
}

double RmsDistance(const std::vector<float>& a, const std::vector<float>& b, int64_t frames) {
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      if (j == kNeck || j == kMidHip) continue;
      const int64_t i = (f * kNumJoints + j) * 2;
      sum += std::pow(a[i] - b[i], 2) + std::pow(a[i + 1] - b[i + 1], 2);
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

double MeanAcceleration(const std::vector<float>& xy, int64_t frames) {
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 1; f + 1 < frames; ++f) {
    for (int j = 0; j < kNumJoints; ++j) {
      double a2 = 0;
      for (int d = 0; d < 2; ++d) {
        auto at = [&](int64_t g) { return xy[(g * kNumJoints + j) * 2 + d]; };
        a2 += std::pow(at(f + 1) - 2 * at(f) + at(f - 1), 2);
      }
      sum += std::sqrt(a2);
      ++n;
    }
  }
  return sum / static_cast<double>(n);
}

TEST(WhittakerSmoothTest, SolvesTheNormalEquationsOfEveryOrder) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 1);
  for (int order : {1, 2, 3}) {
    const int n = 17;
    std::vector<double> y(n), w(n), lambda(n);
    for (int i = 0; i < n; ++i) {
      y[i] = normal(rng);
      w[i] = i % 5 == 2 ? 0.0 : uniform(rng);  // some points missing
      lambda[i] = 0.5 + 3 * uniform(rng);
    }
    // Dense: (W + D' diag(lambda at each row's centre) D) z = W y.
    auto d = torch::zeros({n - order, n}, torch::kFloat64);
    for (int r = 0; r < n - order; ++r) {
      for (int k = 0; k <= order; ++k) {
        double c = 1;
        for (int i = 0; i < k; ++i) c = c * (order - i) / (i + 1);
        d[r][r + k] = ((order - k) % 2 ? -1.0 : 1.0) * c * std::sqrt(lambda[r + order / 2]);
      }
    }
    auto wt = torch::from_blob(w.data(), {n}, torch::kFloat64).clone();
    auto yt = torch::from_blob(y.data(), {n, 1}, torch::kFloat64).clone();
    auto a = torch::diag(wt) + torch::matmul(d.t(), d);
    auto want = torch::linalg_solve(a, wt.unsqueeze(1) * yt).squeeze(1);
    const auto got = WhittakerSmooth(y, w, lambda, order);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(got[i], want[i].item<double>(), 1e-8) << order << " " << i;
  }
}

TEST(WhittakerSmoothTest, TheFactoredSmootherEqualsTheReference) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 1);
  const int n = 64;
  std::vector<double> y(n), w(n), lambda(n), z(n);
  for (int i = 0; i < n; ++i) {
    y[i] = normal(rng);
    w[i] = i % 7 == 3 ? 0.0 : uniform(rng);
    lambda[i] = 20 * uniform(rng);
  }
  WhittakerSmoother(w.data(), n, lambda.data(), 0).Smooth(y.data(), z.data());
  const auto want = WhittakerSmooth(y, w, lambda);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(z[i], want[i], 1e-9) << i;
  WhittakerSmoother(w.data(), n, nullptr, 7.5).Smooth(y.data(), z.data());
  const auto one = WhittakerSmooth(y, w, 7.5);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(z[i], one[i], 1e-9) << i;
  // Two tracks at once: each as alone.
  std::vector<double> y2(n), z1(n), z2(n);
  for (int i = 0; i < n; ++i) y2[i] = normal(rng);
  const WhittakerSmoother both(w.data(), n, lambda.data(), 0);
  both.Smooth(y.data(), y2.data(), z1.data(), z2.data());
  const auto second = WhittakerSmooth(y2, w, lambda);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(z1[i], want[i], 1e-9) << i;
    EXPECT_NEAR(z2[i], second[i], 1e-9) << i;
  }
}

TEST(WhittakerSmoothTest, KeepsALineAndFillsItsGaps) {
  std::vector<double> y(20), w(20, 1.0);
  for (int i = 0; i < 20; ++i) y[i] = 3.0 + 0.5 * i;
  for (int i = 6; i < 12; ++i) w[i] = 0, y[i] = -100;  // a gap, its values meaningless
  const auto z = WhittakerSmooth(y, w, 50.0);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(z[i], 3.0 + 0.5 * i, 1e-6) << i;
}

TEST(TrackRepairTest, ACleanClipStaysAsItIs) {
  const int64_t t = 120;
  const auto clean = DancerPixels(t);
  auto xy = clean;
  const auto report = RepairTracks(&xy, std::vector<char>(t * kNumJoints, 1), {}, t);
  EXPECT_EQ(report.swaps_undone, 0);
  EXPECT_EQ(report.outliers_dropped, 0);
  EXPECT_EQ(report.filled_points, 0);
  // Under a tenth of a pixel on a body of about 500 px.
  EXPECT_LT(RmsDistance(xy, clean, t), 0.1);
}

TEST(TrackRepairTest, UndoesASwapOfTheLegsAndOfTheArms) {
  const int64_t t = 90;
  const auto clean = DancerPixels(t);
  auto xy = clean;
  auto exchange = [&](int64_t f, int a, int b) {
    std::swap(xy[(f * kNumJoints + a) * 2], xy[(f * kNumJoints + b) * 2]);
    std::swap(xy[(f * kNumJoints + a) * 2 + 1], xy[(f * kNumJoints + b) * 2 + 1]);
  };
  for (int64_t f = 30; f < 34; ++f) {
    exchange(f, kRHip, kLHip), exchange(f, kRKnee, kLKnee), exchange(f, kRAnkle, kLAnkle);
  }
  for (int64_t f = 60; f < 62; ++f) {
    exchange(f, kRShoulder, kLShoulder), exchange(f, kRElbow, kLElbow);
    exchange(f, kRWrist, kLWrist);
  }
  const auto report = RepairTracks(&xy, std::vector<char>(t * kNumJoints, 1), {}, t);
  EXPECT_EQ(report.swaps_undone, 6);
  ASSERT_EQ(report.exchanged.size(), static_cast<size_t>(t));
  EXPECT_EQ(report.exchanged[31], kLegsExchanged);
  EXPECT_EQ(report.exchanged[60], kArmsExchanged);
  EXPECT_EQ(report.exchanged[40], 0);
  EXPECT_LT(RmsDistance(xy, clean, t), 0.5);
}

TEST(TrackRepairTest, DropsAPointThatJumpsAwayAndComesBack) {
  const int64_t t = 90;
  const auto clean = DancerPixels(t);
  auto xy = clean;
  std::vector<float> confidence(t * kNumJoints, 0.9f);
  xy[(40 * kNumJoints + kLWrist) * 2] += 120;  // about a quarter of the body height
  confidence[40 * kNumJoints + kLWrist] = 0.2f;
  const auto report = RepairTracks(&xy, std::vector<char>(t * kNumJoints, 1), confidence, t);
  EXPECT_EQ(report.outliers_dropped, 1);
  const float* p = &xy[(40 * kNumJoints + kLWrist) * 2];
  const float* q = &clean[(40 * kNumJoints + kLWrist) * 2];
  EXPECT_LT(std::hypot(p[0] - q[0], p[1] - q[1]), 3.0);
}

TEST(TrackRepairTest, FillsAGapAlongTheMotion) {
  const int64_t t = 90;
  const auto clean = DancerPixels(t);
  auto xy = clean;
  std::vector<char> valid(t * kNumJoints, 1);
  for (int64_t f = 20; f < 28; ++f) {
    valid[f * kNumJoints + kRWrist] = 0;
    xy[(f * kNumJoints + kRWrist) * 2] = xy[(f * kNumJoints + kRWrist) * 2 + 1] = 0;
  }
  const auto report = RepairTracks(&xy, valid, {}, t);
  EXPECT_EQ(report.filled_points, 8);
  // The wrist makes most of a loop in the gap: the fill follows the track's curve, where a
  // straight line between the gap's ends (the fill-only preparation) cuts across.
  double fill = 0, line = 0;
  const float* a = &clean[(19 * kNumJoints + kRWrist) * 2];
  const float* b = &clean[(28 * kNumJoints + kRWrist) * 2];
  for (int64_t f = 20; f < 28; ++f) {
    const float* p = &xy[(f * kNumJoints + kRWrist) * 2];
    const float* q = &clean[(f * kNumJoints + kRWrist) * 2];
    const float w = static_cast<float>(f - 19) / 9.0f;
    fill += std::pow(p[0] - q[0], 2) + std::pow(p[1] - q[1], 2);
    line += std::pow((1 - w) * a[0] + w * b[0] - q[0], 2) +
            std::pow((1 - w) * a[1] + w * b[1] - q[1], 2);
  }
  EXPECT_LT(fill, 0.3 * line);
}

TEST(TrackRepairTest, CalmsShakeAndComesCloserToTheTruth) {
  const int64_t t = 150;
  const auto clean = DancerPixels(t, SyntheticStyle::kWalk);
  auto xy = clean;
  std::mt19937 rng(11);
  std::normal_distribution<float> jitter(0.0f, 4.0f);  // about 1 % of the body height
  for (auto& v : xy) v += jitter(rng);
  const auto noisy = xy;
  RepairTracks(&xy, std::vector<char>(t * kNumJoints, 1), {}, t);
  EXPECT_LT(RmsDistance(xy, clean, t), 0.65 * RmsDistance(noisy, clean, t));
  EXPECT_LT(MeanAcceleration(xy, t), 0.35 * MeanAcceleration(noisy, t));
}

TEST(KeypointPreparationTest, RobustCleanupReportsItsRepairs) {
  const int64_t t = 90;
  Keypoints2d in;
  in.frames = t;
  in.xy = DancerPixels(t);
  in.xy[(40 * kNumJoints + kLWrist) * 2] += 150;
  in.xy[(10 * kNumJoints + kRKnee) * 2] = in.xy[(10 * kNumJoints + kRKnee) * 2 + 1] = 0;
  auto rows = PrepareKeypointRows(in, ServingPrepareOptions());
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_EQ(rows->filled_points, 1);
  EXPECT_EQ(rows->outliers_dropped, 1);
  EXPECT_EQ(rows->swaps_undone, 0);
  // Neck and mid-hip are the midpoints of the repaired shoulders and hips.
  const float* p = &rows->xy[(40 * kNumJoints) * 2];
  EXPECT_FLOAT_EQ(p[kNeck * 2], 0.5f * (p[kRShoulder * 2] + p[kLShoulder * 2]));
  // Fill-only preparation keeps the outlier where it was.
  PrepareOptions fill;
  auto raw = PrepareKeypointRows(in, fill);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw->outliers_dropped, 0);
  EXPECT_FLOAT_EQ(raw->xy[(40 * kNumJoints + kLWrist) * 2], in.xy[(40 * kNumJoints + kLWrist) * 2]);
}

TEST(KeypointPreparationTest, AMostlyMissingClipIsRefusedWithWhatIsMissing) {
  const int64_t t = 40;
  Keypoints2d in;
  in.frames = t;
  in.xy = DancerPixels(t);
  in.confidence.assign(t * kNumJoints, 0.9f);
  // The legs, the forearms and the head are lost in 30 of the 40 frames: 48 % detected.
  for (int64_t f = 5; f < 35; ++f) {
    for (int j : {kRKnee, kRAnkle, kLKnee, kLAnkle, kLElbow, kLWrist, kRElbow, kRWrist, kNose}) {
      in.confidence[f * kNumJoints + j] = 0;
    }
  }
  auto rows = PrepareKeypointRows(in, ServingPrepareOptions());
  ASSERT_FALSE(rows.ok());
  EXPECT_EQ(rows.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(rows.status().message().find("of the keypoints were detected"), std::string::npos)
      << rows.status();
  EXPECT_NE(rows.status().message().find("in 30 of 40 frames"), std::string::npos) << rows.status();
  // Without the check (fill only, as training prepares) it is filled in.
  EXPECT_TRUE(PrepareKeypointRows(in, PrepareOptions{}).ok());
}

}  // namespace
}  // namespace transmomo
