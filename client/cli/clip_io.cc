// The CLI's clip files over formats/; see clip_io.h.
#include "client/cli/clip_io.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "formats/file_io.h"
#include "formats/keypoint_file.h"
#include "formats/keypoint_layouts.h"
#include "formats/npy_writer.h"
#include "formats/openpose_writer.h"
#include "formats/pose_keypoint.h"

namespace transmomo::client {
namespace {

constexpr char kLayoutNames[] =
    "\"transmomo15\", \"body25\", \"body25b\", \"coco18\", \"coco17\" or \"mediapipe33\"";

}  // namespace

absl::StatusOr<formats::ReadOptions> ToReadOptions(const LoadOptions& o) {
  formats::ReadOptions r;
  r.width = o.width, r.height = o.height, r.fps = o.fps;
  r.tracking.person = o.person;
  r.every_person = o.every_person;
  if (o.person < 0) return absl::InvalidArgumentError("person must be 0 or more");
  if (!o.layout.empty() && !absl::EqualsIgnoreCase(o.layout, "auto")) {
    r.layout = formats::LayoutFromName(o.layout);
    if (!r.layout) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown layout \"", o.layout, "\"; use \"auto\", ", kLayoutNames));
    }
  }
  return r;
}

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path) {
  return formats::ReadJsonFile(path);
}

absl::Status WriteTextFile(const std::string& path, const std::string& text) {
  return formats::WriteFileAtomically(path, text);
}

absl::StatusOr<formats::KeypointClip> LoadClip(const std::string& path,
                                               const LoadOptions& options) {
  absl::StatusOr<formats::ReadOptions> r = ToReadOptions(options);
  if (!r.ok()) return r.status();
  return formats::ReadKeypointFile(path, *r);
}

absl::Status WriteOpenPoseFolder(const formats::KeypointClip& clip, const std::string& dir,
                                 bool overwrite) {
  if (absl::Status s = formats::ValidateClip(clip); !s.ok()) return s;
  formats::OpenPoseWriteOptions o;
  o.overwrite = overwrite;
  return formats::WriteOpenPoseFolder(clip, dir, o);
}

absl::Status WritePoseKeypoint(const formats::KeypointClip& clip, const std::string& path) {
  return formats::WritePoseKeypointFile(clip, path);  // which validates the clip
}

absl::Status WriteNpy(const formats::KeypointClip& clip, const std::string& path) {
  if (absl::Status s = formats::ValidateClip(clip); !s.ok()) return s;
  return formats::WriteNpy(clip, path);
}

}  // namespace transmomo::client
