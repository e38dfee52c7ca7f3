// The checks of a clip a request brings (sent as a KeypointSequence or read from a KeypointFile)
// against the server's limits: its length, frame and rate, and every (x, y, confidence) of its
// body, hands and face finite, x and y within a bound (pixels), confidence in [0, 1]. Each error
// is INVALID_ARGUMENT and names the field, and for a value the frame, the point and the value.
#ifndef TRANSMOMO_SERVER_API_CLIP_CHECKS_H_
#define TRANSMOMO_SERVER_API_CLIP_CHECKS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "formats/keypoint_clip.h"
#include "server/types/request_limits.h"

namespace transmomo::server {

// points: [frames, per_frame, 3] (x, y, confidence), pixels. bound: the largest |x| and |y|
// (limits.max_coordinate_factor frame sizes). `field` is the array's path ("source.data"),
// `noun` what one point is called in the message ("joint", "point").
absl::Status CheckPoints(const float* points, int64_t frames, int per_frame, const double bound[2],
                         absl::string_view field, absl::string_view noun,
                         const RequestLimits& limits);

// A frame of width x height pixels, each in [1, limits.max_frame_size], and a rate (frames per
// second) finite and > 0: "FIELD.width", "FIELD.height" or "FIELD.fps" otherwise.
absl::Status CheckFrame(int width, int height, double fps, absl::string_view field,
                        const RequestLimits& limits);

// The whole clip, `field` its path ("source"): frames in [1, limits.max_frames], frame width
// and height in [1, limits.max_frame_size], fps finite and > 0, the body's points
// ("FIELD.data") within limits.max_coordinate_factor frame sizes, each hand ("FIELD.hand_left")
// empty or [frames, 21, 3] and the face ("FIELD.face") empty or [frames, 68 or 70, 3] of points
// checked as the body's. The data's size matches the layout (the wire conversion or the reader
// has checked it).
absl::Status CheckClip(const formats::KeypointClip& clip, absl::string_view field,
                       const RequestLimits& limits);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_CLIP_CHECKS_H_
