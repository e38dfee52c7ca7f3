// Bounds the service enforces on requests (set from the server's flags).
#ifndef TRANSMOMO_SERVER_TYPES_REQUEST_LIMITS_H_
#define TRANSMOMO_SERVER_TYPES_REQUEST_LIMITS_H_

#include <cstdint>

namespace transmomo::server {

struct RequestLimits {
  int64_t max_frames = 20000;  // frames per sequence (--max_frames)
  int64_t max_file_bytes = 32 << 20;  // KeypointFile.content (--max_file_bytes)
  int min_render_size = 16;    // RenderView width / height, pixels
  int max_render_size = 4096;
  int64_t max_render_pixels = 4096 * 2048;  // RenderView width x height (8 megapixels)
  int max_concurrent_renders = 16;          // RenderView calls at once (--max_concurrent_renders)
  int default_page_size = 50;               // ListActors
  int max_page_size = 1000;
  double max_smoothing_sigma = 10;  // frames
  int max_frame_size = 100000;      // frame width / height, pixels
  // Keypoints and placements: |x| <= factor x width, |y| <= factor x height (pixels).
  double max_coordinate_factor = 10;
  double max_code_magnitude = 1e4;   // |value| of motion / body / view codes
  double max_placement_scale = 1e6;  // placement.scale in (0, this], pixels
  int64_t max_deadline_ms = 300000;  // the deadline of calls that set none (--max_deadline_ms)
  int max_scene_people = 16;         // people a RetargetScene call retargets (--max_scene_people)
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_REQUEST_LIMITS_H_
