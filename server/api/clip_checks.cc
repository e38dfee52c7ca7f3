// The checks of a request's clip; see clip_checks.h.
#include "server/api/clip_checks.h"

#include <cmath>
#include <string>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/keypoint_layouts.h"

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

namespace {

// The hands and face beside the body: each empty, or its points per frame checked.
absl::Status CheckParts(const formats::KeypointClip& clip, absl::string_view field,
                        const double bound[2], const RequestLimits& limits) {
  using formats::kFacePoints;
  using formats::kFacePointsWithPupils;
  using formats::kHandPoints;
  const int64_t frames = clip.frames;
  const int64_t hand_values = frames * kHandPoints * 3;
  for (auto [values, name] :
       {std::tuple{&clip.hand_left, "hand_left"}, std::tuple{&clip.hand_right, "hand_right"}}) {
    if (values->empty()) continue;
    const std::string path = absl::StrCat(field, ".", name);
    if (static_cast<int64_t>(values->size()) != hand_values) {
      return Invalid(
          path, absl::StrCat("expected frames x 21 x 3 = ", frames, " x 21 x 3 = ", hand_values,
                             " floats (OpenPose's 21 hand points per "
                             "frame), got ",
                             values->size()));
    }
    if (auto s = CheckPoints(values->data(), frames, kHandPoints, bound, path, "point", limits);
        !s.ok()) {
      return s;
    }
  }
  if (clip.face.empty()) return absl::OkStatus();
  const std::string path = absl::StrCat(field, ".face");
  int points = 0;
  for (int n : {kFacePoints, kFacePointsWithPupils}) {
    if (static_cast<int64_t>(clip.face.size()) == frames * n * 3) points = n;
  }
  if (points == 0 || points != clip.face_points) {
    return Invalid(path, absl::StrCat("expected frames x 68 x 3 = ", frames * kFacePoints * 3,
                                      " floats (68 face landmarks) or frames x 70 x 3 = ",
                                      frames * kFacePointsWithPupils * 3,
                                      " (OpenPose's 70, with the pupils), got ", clip.face.size()));
  }
  return CheckPoints(clip.face.data(), frames, points, bound, path, "point", limits);
}

}  // namespace

absl::Status CheckFrame(int width, int height, double fps, absl::string_view field,
                        const RequestLimits& limits) {
  if (width <= 0 || width > limits.max_frame_size) {
    return Invalid(absl::StrCat(field, ".width"),
                   absl::StrCat("frame width must be in [1, ", limits.max_frame_size,
                                "] pixels, got ", width));
  }
  if (height <= 0 || height > limits.max_frame_size) {
    return Invalid(absl::StrCat(field, ".height"),
                   absl::StrCat("frame height must be in [1, ", limits.max_frame_size,
                                "] pixels, got ", height));
  }
  if (!(fps > 0) || !std::isfinite(fps)) {
    return Invalid(absl::StrCat(field, ".fps"),
                   absl::StrCat("must be finite and > 0 (frames per second), got ", fps));
  }
  return absl::OkStatus();
}

absl::Status CheckClip(const formats::KeypointClip& clip, absl::string_view field,
                       const RequestLimits& limits) {
  if (clip.frames <= 0) {
    return Invalid(absl::StrCat(field, ".frames"),
                   absl::StrCat("must be >= 1, got ", clip.frames, " (zero frames)"));
  }
  if (clip.frames > limits.max_frames) {
    return Invalid(absl::StrCat(field, ".frames"),
                   absl::StrCat(clip.frames, " frames is more than the server's limit of ",
                                limits.max_frames, " (--max_frames); split the clip"));
  }
  if (auto s = CheckFrame(clip.width, clip.height, clip.fps, field, limits); !s.ok()) return s;
  const double bound[2] = {limits.max_coordinate_factor * clip.width,
                           limits.max_coordinate_factor * clip.height};
  if (auto s = CheckPoints(clip.data.data(), clip.frames, formats::JointCount(clip.layout), bound,
                           absl::StrCat(field, ".data"), "joint", limits);
      !s.ok()) {
    return s;
  }
  return CheckParts(clip, field, bound, limits);
}

}  // namespace transmomo::server
