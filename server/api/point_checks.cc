// Keypoint array value checks; see point_checks.h.
#include "server/api/point_checks.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace transmomo::server {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", what));
}

const char* NonFiniteName(float v) { return std::isnan(v) ? "NaN" : "infinite"; }

// The first problem of one keypoint (x, y, confidence) of frame `f`, joint `j`, checked in
// that order: finite, then within +-bound pixels (x, y) or [0, 1] (confidence).
absl::Status BadPoint(const float* point, int64_t f, int j, const double bound[2],
                      absl::string_view field, absl::string_view noun,
                      const RequestLimits& limits) {
  static constexpr const char* kCoord[] = {"x", "y", "confidence"};
  for (int d = 0; d < 3; ++d) {
    const float v = point[d];
    if (!std::isfinite(v)) {
      return Invalid(
          field,
          absl::StrCat("frame ", f, " ", noun, " ", j, " ", kCoord[d], " is ", NonFiniteName(v),
                       "; send finite numbers (a point the detector missed as x = y = "
                       "confidence = 0)"));
    }
    if (d < 2 && std::abs(v) > bound[d]) {
      return Invalid(
          field, absl::StrCat("frame ", f, " ", noun, " ", j, " ", kCoord[d], " = ", v,
                              " is outside +-", bound[d], " pixels (", limits.max_coordinate_factor,
                              " x the frame ", d == 0 ? "width" : "height", ")"));
    }
    if (d == 2 && (v < 0 || v > 1)) {
      return Invalid(field, absl::StrCat("frame ", f, " ", noun, " ", j, " confidence ", v,
                                         " is outside [0, 1]"));
    }
  }
  return absl::InternalError("BadPoint called for a valid point");
}

}  // namespace

absl::Status CheckPoints(const float* points, int64_t frames, int per_frame, const double bound[2],
                         absl::string_view field, absl::string_view noun,
                         const RequestLimits& limits) {
  // One pass with the bounds given; the message is built only for the first bad value.
  const int64_t values = frames * per_frame * 3;
  for (int64_t i = 0; i < values; i += 3) {
    const float x = points[i], y = points[i + 1], c = points[i + 2];
    const bool fine = std::isfinite(x) && std::isfinite(y) && std::isfinite(c) &&
                      std::abs(x) <= bound[0] && std::abs(y) <= bound[1] && c >= 0 && c <= 1;
    if (!fine) {
      return BadPoint(points + i, i / 3 / per_frame, static_cast<int>(i / 3 % per_frame), bound,
                      field, noun, limits);
    }
  }
  return absl::OkStatus();
}

}  // namespace transmomo::server
