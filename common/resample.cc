// resample.cc: linear-in-time resampling (see resample.h).
#include "common/resample.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_format.h"

namespace transmomo {

int64_t ResampledFrameCount(int64_t num_frames, double src_fps, double dst_fps) {
  if (num_frames <= 0 || !(src_fps > 0) || !(dst_fps > 0)) return 0;
  const double intervals =
      std::floor(static_cast<double>(num_frames - 1) * dst_fps / src_fps + 1e-6);
  // 2^62: far above any count a caller accepts, and exactly representable.
  if (!(intervals < 4.6e18)) return std::numeric_limits<int64_t>::max();
  return static_cast<int64_t>(intervals) + 1;
}

absl::StatusOr<std::vector<float>> ResampleLinear(const std::vector<float>& frames,
                                                  int values_per_frame, double src_fps,
                                                  double dst_fps) {
  if (!(src_fps > 0) || !std::isfinite(src_fps) || !(dst_fps > 0) || !std::isfinite(dst_fps)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("frame rates must be positive and finite (source %g fps, target %g fps)",
                        src_fps, dst_fps));
  }
  if (values_per_frame <= 0) return std::vector<float>();
  const int64_t n = static_cast<int64_t>(frames.size() / values_per_frame);
  if (std::abs(src_fps - dst_fps) < 1e-9) return frames;
  const int64_t count = ResampledFrameCount(n, src_fps, dst_fps);
  if (count > kMaxResampledFrames) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%d frames at %g fps last %g s: %g fps would make more than the %d frames a clip may "
        "have (is the source frame rate right?)",
        n, src_fps, (n - 1) / src_fps, dst_fps, kMaxResampledFrames));
  }
  std::vector<float> out(static_cast<size_t>(count) * values_per_frame);
  for (int64_t k = 0; k < count; ++k) {
    const double s = k * src_fps / dst_fps;  // position in source frames
    int64_t i = static_cast<int64_t>(std::floor(s + 1e-9));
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

}  // namespace transmomo
