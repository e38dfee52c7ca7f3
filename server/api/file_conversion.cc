// A request's clip from its KeypointSequence or its KeypointFile; see file_conversion.h.
#include "server/api/file_conversion.h"

#include <cmath>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "formats/keypoint_file.h"
#include "proto/wire/keypoint_clip_wire.h"
#include "server/api/clip_checks.h"
#include "server/api/proto_conversion.h"

namespace transmomo::server {
namespace {

constexpr double kMaxFileFps = 1000;
constexpr int kMaxPerson = 100;

constexpr std::pair<v1::KeypointFileFormat, formats::KeypointFileFormat> kFormats[] = {
    {v1::KEYPOINT_FILE_FORMAT_TRANSMOMO_JSON, formats::KeypointFileFormat::kTransmomoJson},
    {v1::KEYPOINT_FILE_FORMAT_POSE_KEYPOINT, formats::KeypointFileFormat::kPoseKeypoint},
    {v1::KEYPOINT_FILE_FORMAT_COCO, formats::KeypointFileFormat::kCocoResults},
    {v1::KEYPOINT_FILE_FORMAT_COCO_WHOLEBODY, formats::KeypointFileFormat::kCocoWholeBody},
    {v1::KEYPOINT_FILE_FORMAT_OPENPOSE, formats::KeypointFileFormat::kOpenPose},
    {v1::KEYPOINT_FILE_FORMAT_MEDIAPIPE, formats::KeypointFileFormat::kMediaPipe},
    {v1::KEYPOINT_FILE_FORMAT_NPY, formats::KeypointFileFormat::kNpy},
};

absl::Status Bad(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(field, ".", what));
}

}  // namespace

absl::StatusOr<formats::KeypointClip> ClipFromFile(const v1::KeypointFile& file,
                                                   const std::string& field,
                                                   const RequestLimits& limits, bool every_person) {
  if (file.content().empty()) return Bad(field, "content: empty (the file's bytes)");
  if (static_cast<int64_t>(file.content().size()) > limits.max_file_bytes) {
    return Bad(field, absl::StrCat("content: ", file.content().size(),
                                   " bytes, over the server's limit of ", limits.max_file_bytes,
                                   " bytes per file"));
  }
  for (auto [name, v] : {std::pair{"width", file.width()}, std::pair{"height", file.height()}}) {
    if (v < 0 || v > limits.max_frame_size) {
      return Bad(field, absl::StrCat(name, ": ", v, " pixels is outside [0, ",
                                     limits.max_frame_size, "] (0 = guessed from the points)"));
    }
  }
  if (!(std::isfinite(file.fps()) && file.fps() >= 0 && file.fps() <= kMaxFileFps)) {
    return Bad(field,
               absl::StrCat("fps: ", file.fps(), " is outside [0, ", kMaxFileFps, "] (0 = 30)"));
  }
  if (file.person() < 0 || file.person() >= kMaxPerson) {
    return Bad(field, absl::StrCat("person: ", file.person(), " is outside [0, ", kMaxPerson,
                                   ") (0 = the main one)"));
  }
  formats::ReadOptions options;
  options.width = file.width(), options.height = file.height();
  options.fps = file.fps() > 0 ? file.fps() : 30;
  options.tracking.person = file.person();
  options.every_person = every_person;
  if (file.layout() != v1::JOINT_LAYOUT_UNSPECIFIED) {
    options.layout = LayoutFromWire(file.layout());
    if (!options.layout) {
      return Bad(field, absl::StrCat("layout: unknown value ", file.layout()));
    }
  }
  std::optional<formats::KeypointFileFormat> format;
  if (file.format() != v1::KEYPOINT_FILE_FORMAT_UNSPECIFIED) {
    for (const auto& [wire, named] : kFormats) {
      if (wire == file.format()) format = named;
    }
    if (!format) return Bad(field, absl::StrCat("format: unknown value ", file.format()));
  }
  const std::string origin = file.name().empty() ? "the file" : file.name();
  absl::StatusOr<formats::KeypointClip> clip =
      formats::ParseKeypointBytes(file.content(), origin, options, format);
  if (!clip.ok()) {
    return absl::Status(clip.status().code(), absl::StrCat(field, ": ", clip.status().message()));
  }
  if (auto s = CheckClip(*clip, field, limits); !s.ok()) return s;
  return clip;
}

absl::StatusOr<formats::KeypointClip> ClipOrFile(bool has_sequence,
                                                 const v1::KeypointSequence& sequence,
                                                 bool has_file, const v1::KeypointFile& file,
                                                 const std::string& field,
                                                 const std::string& file_field,
                                                 const RequestLimits& limits) {
  if (has_sequence && has_file) {
    return absl::InvalidArgumentError(
        absl::StrCat("set ", field, " or ", file_field, ", not both"));
  }
  if (has_file) return ClipFromFile(file, file_field, limits);
  if (!has_sequence) return absl::InvalidArgumentError(absl::StrCat(field, ": required"));
  return ClipFromProto(sequence, field, limits);
}

}  // namespace transmomo::server
