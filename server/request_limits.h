// Bounds the service enforces on requests (set from the server's flags).
#ifndef TRANSMOMO_SERVER_REQUEST_LIMITS_H_
#define TRANSMOMO_SERVER_REQUEST_LIMITS_H_

#include <cstdint>

namespace transmomo::server {

struct RequestLimits {
  int64_t max_frames = 20000;  // frames per sequence (--max_frames)
  int min_render_size = 16;    // RenderView width / height, pixels
  int max_render_size = 4096;
  int default_page_size = 50;  // ListActors
  int max_page_size = 1000;
  double max_smoothing_sigma = 10;  // frames
  int max_frame_size = 100000;      // frame width / height, pixels
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_REQUEST_LIMITS_H_
