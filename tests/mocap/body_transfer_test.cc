// body_transfer_test.cc: a motion moved onto another body keeps its limb directions, takes the
// body's lengths, keeps the midpoint joints, and travels and leaves the ground in proportion to
// the legs; moved onto its own body it is unchanged.
#include "mocap/body_transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace transmomo::mocap {
namespace {

constexpr int64_t kFrames = 40;

Body15 AdultBody() {
  Body15 b;
  //               neck  rsh   rarm  rfore lsh   larm  lfore spine rpel  rthi  rshin lpel  lthi
  //               lshin
  b.limb_lengths = {0.25, 0.18, 0.29, 0.26, 0.18, 0.30, 0.25,
                    0.50, 0.10, 0.44, 0.42, 0.10, 0.45, 0.41};
  return b;
}

Body15 ChildBody() {
  Body15 b;
  b.limb_lengths = {0.20, 0.13, 0.20, 0.18, 0.13, 0.20, 0.18,
                    0.35, 0.08, 0.30, 0.28, 0.08, 0.30, 0.28};
  return b;
}

double Length(const float* pose, int a, int b) {
  double s = 0;
  for (int d = 0; d < 3; ++d) s += std::pow(pose[b * 3 + d] - pose[a * 3 + d], 2);
  return std::sqrt(s);
}

// `body` in random poses: random limb directions (opposite for the two halves of the shoulders
// and of the pelvis, so the neck and the mid-hip are midpoints), the root walking along +X at
// a height that makes the lowest ankle touch y = 0 on even frames and float 5 cm on odd ones.
std::vector<float> RandomClip(const Body15& body, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<float> xyz(kFrames * kNumJoints * 3);
  for (int64_t t = 0; t < kFrames; ++t) {
    float* pose = &xyz[t * kNumJoints * 3];
    for (int d = 0; d < 3; ++d) pose[kMidHip * 3 + d] = 0;
    double half_dir[2][3];
    for (auto& h : half_dir) {
      double n = 0;
      for (double& v : h) {
        v = normal(rng);
        n += v * v;
      }
      for (double& v : h) v /= std::sqrt(n);
    }
    for (int j : kTopologicalOrder) {
      const int l = LimbEndingAt(j);
      if (l < 0) continue;
      double dir[3];
      if (j == kRShoulder || j == kLShoulder || j == kRHip || j == kLHip) {
        const double sign = (j == kRShoulder || j == kRHip) ? 1.0 : -1.0;
        const auto& h = half_dir[(j == kRHip || j == kLHip) ? 1 : 0];
        for (int d = 0; d < 3; ++d) dir[d] = sign * h[d];
      } else {
        double n = 0;
        for (double& v : dir) {
          v = normal(rng);
          n += v * v;
        }
        for (double& v : dir) v /= std::sqrt(n);
      }
      const int p = kLimbs[l].parent;
      for (int d = 0; d < 3; ++d) {
        pose[j * 3 + d] = static_cast<float>(pose[p * 3 + d] + body.limb_lengths[l] * dir[d]);
      }
    }
    const double low = std::min(pose[kRAnkle * 3 + 1], pose[kLAnkle * 3 + 1]);
    const double lift = -low + (t % 2 == 0 ? 0.0 : 0.05);
    for (int j = 0; j < kNumJoints; ++j) {
      pose[j * 3 + 0] += static_cast<float>(0.03 * t);
      pose[j * 3 + 1] += static_cast<float>(lift);
    }
  }
  return xyz;
}

TEST(BodyTransferTest, MedianBodyMeasuresTheClip) {
  const auto clip = RandomClip(AdultBody(), 1);
  const Body15 measured = MedianBody(clip.data(), kFrames);
  for (int l = 0; l < kNumLimbs; ++l) {
    EXPECT_NEAR(measured.limb_lengths[l], AdultBody().limb_lengths[l], 1e-5) << l;
  }
  EXPECT_NEAR(GroundHeight(clip.data(), kFrames), 0.0, 1e-6);
  EXPECT_NEAR(AdultBody().LegLength(), 0.5 * (0.44 + 0.42 + 0.45 + 0.41), 1e-12);
  EXPECT_NEAR(AdultBody().AnkleToHead(), 0.86 + 0.10 + 0.50 + 0.25, 1e-12);
}

TEST(BodyTransferTest, OwnBodyChangesNothing) {
  const auto clip = RandomClip(AdultBody(), 2);
  const auto moved = TransferClipToBody(clip, kFrames, MedianBody(clip.data(), kFrames));
  ASSERT_EQ(moved.size(), clip.size());
  for (size_t i = 0; i < clip.size(); ++i) EXPECT_NEAR(moved[i], clip[i], 1e-5) << i;
}

TEST(BodyTransferTest, AnotherBodyKeepsDirectionsAndTakesItsLengths) {
  const auto clip = RandomClip(AdultBody(), 3);
  const Body15 child = ChildBody();
  const auto moved = TransferClipToBody(clip, kFrames, child);
  const double ratio = child.LegLength() / AdultBody().LegLength();
  for (int64_t t = 0; t < kFrames; ++t) {
    const float* in = &clip[t * kNumJoints * 3];
    const float* out = &moved[t * kNumJoints * 3];
    for (int l = 0; l < kNumLimbs; ++l) {
      const int p = kLimbs[l].parent, c = kLimbs[l].child;
      EXPECT_NEAR(Length(out, p, c), child.limb_lengths[l], 1e-5);
      const double scale = child.limb_lengths[l] / AdultBody().limb_lengths[l];
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(out[c * 3 + d] - out[p * 3 + d], scale * (in[c * 3 + d] - in[p * 3 + d]), 1e-5);
      }
    }
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(out[kNeck * 3 + d], 0.5 * (out[kRShoulder * 3 + d] + out[kLShoulder * 3 + d]),
                  1e-5);
      EXPECT_NEAR(out[kMidHip * 3 + d], 0.5 * (out[kRHip * 3 + d] + out[kLHip * 3 + d]), 1e-5);
    }
    // Feet on the floor stay on it; a hop is scaled with the legs; so is the walk.
    const double low = std::min(out[kRAnkle * 3 + 1], out[kLAnkle * 3 + 1]);
    EXPECT_NEAR(low, t % 2 == 0 ? 0.0 : ratio * 0.05, 1e-5) << t;
    EXPECT_NEAR(out[kMidHip * 3] - moved[kMidHip * 3], ratio * 0.03 * t, 1e-5);
    EXPECT_NEAR(out[kMidHip * 3 + 2] - moved[kMidHip * 3 + 2], 0.0, 1e-5);
  }
}

TEST(BodyTransferTest, PoseHalvesAreAveraged) {
  auto clip = RandomClip(AdultBody(), 4);
  // Move the right hip out by 2 cm along the pelvis: the halves differ, the body averages them.
  float* pose = clip.data();
  for (int d = 0; d < 3; ++d) {
    pose[kRHip * 3 + d] += static_cast<float>(0.2 * (pose[kRHip * 3 + d] - pose[kMidHip * 3 + d]));
  }
  const Body15 b = BodyOfPose(pose);
  EXPECT_NEAR(b.limb_lengths[8], b.limb_lengths[11], 1e-12);
  EXPECT_NEAR(b.limb_lengths[8], 0.5 * (0.12 + 0.10), 1e-5);
}

}  // namespace
}  // namespace transmomo::mocap
