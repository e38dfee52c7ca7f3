// resample.h: frame-rate conversion of per-frame float data (e.g. joint
// positions) by linear interpolation in time.
//
// Output frame k lies at time k / dst_fps (seconds from the first source
// frame); source frame i lies at i / src_fps. Output frames cover the source
// duration (num_frames - 1) / src_fps inclusively, so
//   count = floor((num_frames - 1) * dst_fps / src_fps + 1e-6) + 1
// (e.g. 121 frames 120 -> 30 fps: 31 frames; 61 frames 60 -> 30: 31).
// Each output value is (1 - a) * v[i] + a * v[i + 1] with i = floor(t * src_fps),
// a = t * src_fps - i. Interpolating positions (after FK) is what TransMoMo
// consumes; rotations are never interpolated here.
//
// An output of more than kMaxResampledFrames frames is refused (INVALID_ARGUMENT), so that a
// nonsensical source rate (a BVH "Frame Time: 1e8") cannot ask for hundreds of GiB.
#ifndef TRANSMOMO_COMMON_RESAMPLE_H_
#define TRANSMOMO_COMMON_RESAMPLE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo {

// 2^22 frames: 38.8 hours at 30 fps (755 MiB of 15 x 3 floats per frame).
inline constexpr int64_t kMaxResampledFrames = int64_t{1} << 22;

// The count above, computed in double; saturates at INT64_MAX instead of overflowing. 0 for
// num_frames <= 0 or a rate that is not positive.
int64_t ResampledFrameCount(int64_t num_frames, double src_fps, double dst_fps);

// `frames` holds num_frames * values_per_frame values, frame-major. Returns
// ResampledFrameCount(...) * values_per_frame values. If src_fps == dst_fps
// (within 1e-9) the input is returned unchanged. INVALID_ARGUMENT for a rate that is not a
// positive finite number or an output longer than kMaxResampledFrames.
absl::StatusOr<std::vector<float>> ResampleLinear(const std::vector<float>& frames,
                                                  int values_per_frame, double src_fps,
                                                  double dst_fps);

}  // namespace transmomo

#endif  // TRANSMOMO_COMMON_RESAMPLE_H_
