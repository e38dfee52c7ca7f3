// Frames drawn and PNG-encoded on a few worker threads and handed to one writer in order, for
// RenderView: the writer (a gRPC stream) sends frame t while the workers encode the next
// ones. Memory is bounded: at most `window` encoded frames wait for the writer, and each
// worker has one image it draws into again and again.
#ifndef TRANSMOMO_RENDER_PNG_STREAM_H_
#define TRANSMOMO_RENDER_PNG_STREAM_H_

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <string>

#include "absl/status/status.h"

namespace transmomo::render {

struct PngStreamOptions {
  // Worker threads that draw and encode; 1 (or less) does everything on the calling thread.
  int threads = 2;
  // Frames encoded ahead of the writer at most (raised to `threads` if smaller).
  int window = 8;
};

// Draws frame t into *image (which keeps its buffer from the worker's previous frame). Called
// on worker threads, concurrently for different frames: it must only read shared state.
using DrawFrameFn = std::function<void(int64_t t, cv::Mat* image)>;
// Takes frame t's PNG, for t = 0, 1, ..., frames - 1 in order, on the calling thread. It may
// swap the bytes out of *png (the buffer is reused for a later frame). A non-OK status stops
// the stream: no later frame is written, workers stop after their current frame, and
// StreamPngFrames returns that status.
using WriteFrameFn = std::function<absl::Status(int64_t t, std::string* png)>;

// Returns OK once all frames are written, or the first error of `write` or of the encoder.
absl::Status StreamPngFrames(int64_t frames, const PngStreamOptions& options,
                             const DrawFrameFn& draw, const WriteFrameFn& write);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_PNG_STREAM_H_
