// The value checks of keypoint arrays in requests: every (x, y, confidence) finite, x and y
// within a bound (pixels), confidence in [0, 1]; the error (INVALID_ARGUMENT) names the field,
// the frame, the point and the value. Shared by the body (KeypointSequence.data) and the
// hands and face beside it.
#ifndef TRANSMOMO_SERVER_API_POINT_CHECKS_H_
#define TRANSMOMO_SERVER_API_POINT_CHECKS_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "server/types/request_limits.h"

namespace transmomo::server {

// points: [frames, per_frame, 3] (x, y, confidence), pixels. bound: the largest |x| and |y|
// (limits.max_coordinate_factor frame sizes). `field` is the array's path ("source.data"),
// `noun` what one point is called in the message ("joint", "point").
absl::Status CheckPoints(const float* points, int64_t frames, int per_frame, const double bound[2],
                         absl::string_view field, absl::string_view noun,
                         const RequestLimits& limits);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_POINT_CHECKS_H_
