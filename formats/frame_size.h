// Guessing the video frame size of keypoints from files that do not record it (OpenPose,
// COCO results, NumPy arrays).
#ifndef TRANSMOMO_FORMATS_FRAME_SIZE_H_
#define TRANSMOMO_FORMATS_FRAME_SIZE_H_

#include <cstdint>

namespace transmomo::formats {

struct FrameSize {
  int width = 0, height = 0;  // pixels
};

// data: [frames, joints, 3] (x, y, confidence), pixels. The smallest common video size, in
// the order 640x480, 1280x720, 720x1280, 1920x1080, 1080x1920, 3840x2160, 2160x3840, with
// x < width and y < height for every point that is not IsMissing(); when none holds them,
// (ceil(max x) + 1) x (ceil(max y) + 1), each at most kMaxInferredFrameSize (points farther
// out, or infinite, give that). 640x480 when there are no points.
inline constexpr int kMaxInferredFrameSize = 100000;  // the server's default --max_frame_size
FrameSize InferFrameSize(const float* data, int64_t frames, int joints);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_FRAME_SIZE_H_
