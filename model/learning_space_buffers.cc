// Plain-loop learning-space passes for the fast path; see learning_space_buffers.h.
#include "model/learning_space_buffers.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/network.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

// Joint order of the localized representation: 0..7, 9..14 (the velocity then goes in slot 14).
constexpr int kNonRoot[kNumJoints - 1] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14};

// torch::quantile(values, 0.9) with linear interpolation, as ATen computes it in float.
float Quantile90(std::vector<float>* values) {
  std::sort(values->begin(), values->end());
  const int64_t n = static_cast<int64_t>(values->size());
  const float rank = 0.9f * static_cast<float>(n - 1);
  const int64_t below = static_cast<int64_t>(rank);
  const int64_t above = static_cast<int64_t>(std::ceil(rank));
  const float w = rank - static_cast<float>(below);
  const float a = (*values)[below], b = (*values)[above];
  return w < 0.5f ? a + w * (b - a) : b - (b - a) * (1 - w);
}

}  // namespace

FlatStats FlatStats::From(const NormStats& stats) {
  FlatStats f;
  auto mean = stats.mean.to(torch::kFloat32).contiguous();
  auto std = stats.std.to(torch::kFloat32).contiguous();
  for (int j = 0; j < kNumJoints; ++j) {
    for (int c = 0; c < 2; ++c) {
      f.mean[j][c] = mean.data_ptr<float>()[2 * j + c];
      f.std[j][c] = std.data_ptr<float>()[2 * j + c];
    }
  }
  return f;
}

float BodyHeight(const float* joints, int64_t t) {
  std::vector<float> lengths(t);
  auto robust = [&](int parent, int child) {
    for (int64_t i = 0; i < t; ++i) {
      const float* f = joints + i * kNumJoints * 2;
      const float dx = f[2 * child] - f[2 * parent], dy = f[2 * child + 1] - f[2 * parent + 1];
      lengths[i] = std::sqrt(dx * dx + dy * dy);
    }
    return Quantile90(&lengths);
  };
  const float neck = robust(kNeck, kNose);
  const float spine = robust(kMidHip, kNeck);
  const float thigh = 0.5f * (robust(kRHip, kRKnee) + robust(kLHip, kLKnee));
  const float shin = 0.5f * (robust(kRKnee, kRAnkle) + robust(kLKnee, kLAnkle));
  return std::max(neck + spine + thigh + shin, 1e-6f);
}

void ToLearningSpaceRows(const float* joints, int64_t t, int64_t padded, float scale,
                         const FlatStats& stats, float* x) {
  const int64_t period = std::max<int64_t>(1, 2 * (t - 1));
  auto source_frame = [&](int64_t n) {  // ... t-2, t-1, t-2, ... 1, 0, 1, ...
    const int64_t m = t == 1 ? 0 : n % period;
    return m < t ? m : period - m;
  };
  float prev_hip[2] = {0, 0};
  for (int64_t n = 0; n < padded; ++n) {
    const float* f = joints + source_frame(n) * kNumJoints * 2;
    const float hip[2] = {f[2 * kMidHip] / scale, f[2 * kMidHip + 1] / scale};
    float* row = x + n * kInputChannels;
    for (int j = 0; j < kNumJoints - 1; ++j) {
      for (int c = 0; c < 2; ++c) {
        const float local = f[2 * kNonRoot[j] + c] / scale - hip[c];
        row[2 * j + c] = (local - stats.mean[j][c]) / stats.std[j][c];
      }
    }
    for (int c = 0; c < 2; ++c) {
      const float velocity = n == 0 ? 0.f : hip[c] - prev_hip[c];
      row[2 * (kNumJoints - 1) + c] =
          (velocity - stats.mean[kNumJoints - 1][c]) / stats.std[kNumJoints - 1][c];
      prev_hip[c] = hip[c];
    }
  }
}

void FromDecodedRows(const float* decoded, int64_t frames, const FlatStats& stats, float scale,
                     float start_x, float start_y, double yaw, float* joints3d, float* joints2d) {
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  const bool turned = yaw != 0;
  // Hip paths, accumulated in double as ATen's cumsum does for float.
  double hip3[3] = {start_x, 0, start_y}, hip2[2] = {start_x, start_y};
  for (int64_t t = 0; t < frames; ++t) {
    const float* row = decoded + t * kOutputChannels;
    float local[kNumJoints][3];
    for (int j = 0; j < kNumJoints; ++j) {
      // (horizontal, depth, vertical) use the (x, x, y) statistics.
      for (int a = 0; a < 3; ++a) {
        const int sc = a == 2 ? 1 : 0;
        local[j][a] = (row[3 * j + a] * stats.std[j][sc] + stats.mean[j][sc]) * scale;
      }
    }
    if (t == 0) local[kNumJoints - 1][0] = local[kNumJoints - 1][1] = local[kNumJoints - 1][2] = 0;
    float flat[kNumJoints][2];  // local joints turned and projected: (horizontal, vertical)
    for (int j = 0; j < kNumJoints; ++j) {
      const float h = local[j][0], d = local[j][1];
      flat[j][0] = turned ? c * h + s * d : h;
      flat[j][1] = local[j][2];
    }
    for (int a = 0; a < 3; ++a) hip3[a] += local[kNumJoints - 1][a];
    for (int a = 0; a < 2; ++a) hip2[a] += flat[kNumJoints - 1][a];
    float* out3 = joints3d + t * kNumJoints * 3;
    float* out2 = joints2d + t * kNumJoints * 2;
    for (int a = 0; a < 3; ++a) out3[3 * kMidHip + a] = static_cast<float>(hip3[a]);
    for (int a = 0; a < 2; ++a) out2[2 * kMidHip + a] = static_cast<float>(hip2[a]);
    for (int j = 0; j < kNumJoints - 1; ++j) {
      const int joint = kNonRoot[j];
      for (int a = 0; a < 3; ++a) out3[3 * joint + a] = local[j][a] + static_cast<float>(hip3[a]);
      for (int a = 0; a < 2; ++a) out2[2 * joint + a] = flat[j][a] + static_cast<float>(hip2[a]);
    }
  }
}

}  // namespace transmomo
