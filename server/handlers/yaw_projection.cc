// Per-frame yaw projection; see yaw_projection.h.
#include "server/handlers/yaw_projection.h"

#include <cmath>

#include "server/types/clip.h"

namespace transmomo::server {

std::vector<float> ProjectAtYaws(const std::vector<float>& joints3d, int64_t frames, float start_x,
                                 const std::vector<double>& yaws) {
  std::vector<float> out(frames * kJoints * 2);
  for (int64_t f = 0; f < frames; ++f) {
    const double c = std::cos(yaws[f]), s = std::sin(yaws[f]);
    for (int j = 0; j < kJoints; ++j) {
      const float* p = &joints3d[(f * kJoints + j) * 3];
      out[(f * kJoints + j) * 2] = static_cast<float>(c * (p[0] - start_x) + s * p[1] + start_x);
      out[(f * kJoints + j) * 2 + 1] = p[2];
    }
  }
  return out;
}

double TurntableYaw(const std::vector<double>& yaws, int64_t t, int64_t frames) {
  if (yaws.empty() || frames <= 0) return 0;
  return yaws[static_cast<size_t>(t * static_cast<int64_t>(yaws.size()) / frames)];
}

}  // namespace transmomo::server
