// Frame-size guess from the extent of the points; see frame_size.h.
#include "formats/frame_size.h"

#include <algorithm>
#include <cmath>

#include "formats/keypoint_layouts.h"

namespace transmomo::formats {

FrameSize InferFrameSize(const float* data, int64_t frames, int joints) {
  static constexpr FrameSize kSizes[] = {{640, 480},   {1280, 720},  {720, 1280}, {1920, 1080},
                                         {1080, 1920}, {3840, 2160}, {2160, 3840}};
  float max_x = 0, max_y = 0;
  for (int64_t i = 0; i < frames * joints; ++i) {
    const float* p = data + 3 * i;
    if (IsMissing(p[0], p[1], p[2])) continue;
    max_x = std::max(max_x, p[0]);
    max_y = std::max(max_y, p[1]);
  }
  for (const FrameSize& s : kSizes) {
    if (max_x < s.width && max_y < s.height) return s;
  }
  // Capped before the int conversion, which would overflow for points far out (or infinite).
  constexpr float kLargest = kMaxInferredFrameSize - 1;
  const float x = std::min(std::ceil(max_x), kLargest), y = std::min(std::ceil(max_y), kLargest);
  return {static_cast<int>(x) + 1, static_cast<int>(y) + 1};
}

}  // namespace transmomo::formats
