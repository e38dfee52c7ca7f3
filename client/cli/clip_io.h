// The CLI's clip files (no LibTorch, no gRPC): LoadClip reads any keypoint file that
// formats/keypoint_file.h reads (our JSON, OpenPose folders and frame files, POSE_KEYPOINT,
// COCO and COCO-WholeBody results, MediaPipe, NumPy) into a formats::KeypointClip (the pose type
// of formats/ and the client) with the command line's options; the writers turn one into
// OpenPose JSON, POSE_KEYPOINT JSON or NumPy files (our JSON: formats/transmomo_json.h).
// Detector files with several people per frame follow one person (LoadOptions::person), hands
// and face included. Files without a frame size or rate get LoadOptions' (the size is guessed
// from the points when not given, formats/frame_size.h). A loaded detector file keeps its own
// layout; formats::ToOurJoints converts any clip to our 15 joints (keeping its hands and face).
#ifndef TRANSMOMO_CLIENT_CLI_CLIP_IO_H_
#define TRANSMOMO_CLIENT_CLI_CLIP_IO_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::client {

struct LoadOptions {
  int width = 0, height = 0;    // frame size, pixels, for files without one (0 = guessed)
  double fps = 30;              // frame rate for files without one
  std::string layout = "auto";  // "auto" or a layout name (formats::LayoutName)
  int person = 0;               // which person of multi-person files (0 = the main one)
  bool every_person = false;    // also every person (formats::KeypointClip::everyone: a scene)
};

// LoadOptions as the readers' options: InvalidArgument for an unknown layout name or a
// negative person.
absl::StatusOr<formats::ReadOptions> ToReadOptions(const LoadOptions& options);

// Any keypoint file (formats::ReadKeypointFile) read with `options`.
absl::StatusOr<formats::KeypointClip> LoadClip(const std::string& path, const LoadOptions& options);

// The writers fail with InvalidArgument when formats::ValidateClip does.
// OpenPose BODY_25 JSON, one file per frame, "<folder name>_<frame>_keypoints.json"
// (formats/openpose_writer.h): any layout as BODY_25 (a body25 clip's 25 joints as they are),
// with the hands and face; AlreadyExists when frame files are there and !overwrite.
absl::Status WriteOpenPoseFolder(const formats::KeypointClip& clip, const std::string& dir,
                                 bool overwrite);
// POSE_KEYPOINT JSON (formats/pose_keypoint.h): COCO-18 bodies, hands, 70-point faces,
// normalized coordinates when the clip was read normalized, else pixels.
absl::Status WritePoseKeypoint(const formats::KeypointClip& clip, const std::string& path);
// NumPy [15, 2, T] float32, pixels (formats/npy_writer.h; our 15 joints, formats::ToOurJoints).
absl::Status WriteNpy(const formats::KeypointClip& clip, const std::string& path);

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);
// Writes the file atomically (a temporary beside it, then a rename).
absl::Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_CLIP_IO_H_
