// resample.cc: linear-in-time resampling (see resample.h).
#include "model/mocap/resample.h"

#include <algorithm>
#include <cmath>

namespace transmomo::mocap {

int ResampledFrameCount(int num_frames, double src_fps, double dst_fps) {
  if (num_frames <= 0 || src_fps <= 0 || dst_fps <= 0) return 0;
  return static_cast<int>(std::floor((num_frames - 1) * dst_fps / src_fps + 1e-6)) + 1;
}

std::vector<float> ResampleLinear(const std::vector<float>& frames, int values_per_frame,
                                  double src_fps, double dst_fps) {
  if (values_per_frame <= 0) return {};
  const int n = static_cast<int>(frames.size() / values_per_frame);
  if (std::abs(src_fps - dst_fps) < 1e-9) return frames;
  const int count = ResampledFrameCount(n, src_fps, dst_fps);
  std::vector<float> out(static_cast<size_t>(count) * values_per_frame);
  for (int k = 0; k < count; ++k) {
    const double s = k * src_fps / dst_fps;  // position in source frames
    int i = static_cast<int>(std::floor(s + 1e-9));
    double a = s - i;
    if (i >= n - 1) {
      i = n - 1;
      a = 0.0;
    }
    if (a < 1e-9) a = 0.0;
    const float* v0 = &frames[static_cast<size_t>(i) * values_per_frame];
    const float* v1 = a > 0.0 ? v0 + values_per_frame : v0;
    float* o = &out[static_cast<size_t>(k) * values_per_frame];
    for (int c = 0; c < values_per_frame; ++c) {
      o[c] = static_cast<float>((1.0 - a) * v0[c] + a * v1[c]);
    }
  }
  return out;
}

}  // namespace transmomo::mocap
