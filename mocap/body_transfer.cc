// Moving a motion onto another body; see body_transfer.h.
#include "mocap/body_transfer.h"

#include <algorithm>
#include <cmath>

namespace transmomo::mocap {
namespace {

constexpr int kRShoulderLimb = 1, kLShoulderLimb = 4, kRPelvisLimb = 8, kLPelvisLimb = 11;

double Distance(const float* a, const float* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void AverageHalves(Body15* body) {
  auto& l = body->limb_lengths;
  const double shoulders = 0.5 * (l[kRShoulderLimb] + l[kLShoulderLimb]);
  const double pelvis = 0.5 * (l[kRPelvisLimb] + l[kLPelvisLimb]);
  l[kRShoulderLimb] = l[kLShoulderLimb] = shoulders;
  l[kRPelvisLimb] = l[kLPelvisLimb] = pelvis;
}

}  // namespace

double Body15::AnkleToHead() const {
  const auto& l = limb_lengths;
  const double pelvis = 0.5 * (l[kRPelvisLimb] + l[kLPelvisLimb]);
  return LegLength() + pelvis + l[7] + l[0];
}

double Body15::LegLength() const {
  const auto& l = limb_lengths;
  return 0.5 * (l[9] + l[10] + l[12] + l[13]);
}

Body15 BodyOfPose(const float* xyz) { return MedianBody(xyz, 1); }

Body15 MedianBody(const float* xyz, int64_t frames) {
  Body15 body;
  std::vector<double> lengths(static_cast<size_t>(frames));
  for (int l = 0; l < kNumLimbs; ++l) {
    const Limb& limb = kLimbs[l];
    for (int64_t t = 0; t < frames; ++t) {
      const float* pose = xyz + t * kNumJoints * 3;
      lengths[t] = Distance(pose + limb.parent * 3, pose + limb.child * 3);
    }
    auto mid = lengths.begin() + frames / 2;
    std::nth_element(lengths.begin(), mid, lengths.end());
    body.limb_lengths[l] = *mid;
  }
  AverageHalves(&body);
  return body;
}

double GroundHeight(const float* xyz, int64_t frames) {
  double ground = 1e300;
  for (int64_t t = 0; t < frames; ++t) {
    const float* pose = xyz + t * kNumJoints * 3;
    ground = std::min({ground, static_cast<double>(pose[kRAnkle * 3 + 1]),
                       static_cast<double>(pose[kLAnkle * 3 + 1])});
  }
  return frames > 0 ? ground : 0.0;
}

void TransferToBody(const float* xyz, int64_t frames, const SourceFrame& source, const Body15& body,
                    float* out) {
  if (frames <= 0) return;
  const double ratio = body.LegLength() / std::max(source.leg_length, 1e-9);
  const float* first_root = xyz + kMidHip * 3;
  for (int64_t t = 0; t < frames; ++t) {
    const float* in = xyz + t * kNumJoints * 3;
    float* pose = out + t * kNumJoints * 3;
    for (int d = 0; d < 3; ++d) pose[kMidHip * 3 + d] = 0.0f;
    for (int j : kTopologicalOrder) {
      const int l = LimbEndingAt(j);
      if (l < 0) continue;
      const int p = kLimbs[l].parent;
      const double length = Distance(in + p * 3, in + j * 3);
      const double scale = length > 1e-9 ? body.limb_lengths[l] / length : 0.0;
      for (int d = 0; d < 3; ++d) {
        pose[j * 3 + d] =
            static_cast<float>(pose[p * 3 + d] + scale * (in[j * 3 + d] - in[p * 3 + d]));
      }
    }
    // Place the rebuilt pose: the root's horizontal path scaled about the first frame's root,
    // the lowest ankle at `ratio` times its height above the ground.
    const double source_low = std::min(in[kRAnkle * 3 + 1], in[kLAnkle * 3 + 1]) - source.ground_y;
    const double built_low = std::min(pose[kRAnkle * 3 + 1], pose[kLAnkle * 3 + 1]);
    const double shift[3] = {
        first_root[0] + ratio * (in[kMidHip * 3 + 0] - first_root[0]),
        source.ground_y + ratio * source_low - built_low,
        first_root[2] + ratio * (in[kMidHip * 3 + 2] - first_root[2]),
    };
    for (int j = 0; j < kNumJoints; ++j) {
      for (int d = 0; d < 3; ++d) pose[j * 3 + d] = static_cast<float>(pose[j * 3 + d] + shift[d]);
    }
  }
}

std::vector<float> TransferClipToBody(const std::vector<float>& xyz, int64_t frames,
                                      const Body15& body) {
  SourceFrame source;
  source.ground_y = GroundHeight(xyz.data(), frames);
  source.leg_length = MedianBody(xyz.data(), frames).LegLength();
  std::vector<float> out(xyz.size());
  TransferToBody(xyz.data(), frames, source, body, out.data());
  return out;
}

}  // namespace transmomo::mocap
