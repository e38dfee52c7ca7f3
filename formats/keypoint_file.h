// Any keypoint file the service reads, from a path (the CLI, the training tools) or from its
// bytes (a request that carries the file), told apart by what it is, into one KeypointClip:
//  * our JSON, "transmomo.keypoints/1" (transmomo_json.h);
//  * POSE_KEYPOINT JSON of ComfyUI's DWPose / OpenPose nodes (pose_keypoint.h);
//  * COCO-WholeBody results (coco_wholebody.h), then COCO keypoint results (coco_results.h);
//  * one OpenPose frame file, a one-frame clip, or an OpenPose output folder: one
//    "*_keypoints.json" (else "*.json") file per frame in natural name order
//    (openpose_reader.h); a tar or zip archive of those frame files (tar_archive.h,
//    zip_archive.h), all in one folder of the archive;
//  * MediaPipe Pose landmark dumps (mediapipe_json.h);
//  * NumPy .npy joint arrays (npy_reader.h): a path ending in ".npy", or bytes starting with
//    the NumPy magic.
// JSON shapes are tried in the order above. Each reader's rules (layouts, several people,
// frame size and rate from ReadOptions for files without them) are its header's. Errors are
// InvalidArgument naming `origin` (or the path) and what is wrong; an unknown JSON shape lists
// the accepted formats (kAcceptedKeypointFormats).
#ifndef TRANSMOMO_FORMATS_KEYPOINT_FILE_H_
#define TRANSMOMO_FORMATS_KEYPOINT_FILE_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

extern const char kAcceptedKeypointFormats[];

// A format named by the caller instead of told apart by content.
enum class KeypointFileFormat {
  kTransmomoJson,  // our JSON
  kPoseKeypoint,   // ComfyUI's POSE_KEYPOINT
  kCocoResults,    // COCO keypoint results (17 points)
  kCocoWholeBody,  // COCO-WholeBody results (133 points)
  kOpenPose,       // one OpenPose frame file, or a tar or zip archive of frame files
  kMediaPipe,      // MediaPipe Pose landmarks
  kNpy,            // NumPy .npy
};

// A parsed JSON document of any JSON format above.
absl::StatusOr<KeypointClip> ParseKeypointJson(const nlohmann::json& j, const std::string& origin,
                                               const ReadOptions& options);

// A folder (OpenPose output), a ".npy" file, or any other file as ParseKeypointBytes reads
// it (JSON, or an archive of OpenPose frame files). NotFound for a path that is not there.
absl::StatusOr<KeypointClip> ReadKeypointFile(const std::string& path, const ReadOptions& options);

// The bytes of a file: NumPy by its magic, a tar or zip archive of OpenPose frame files by its
// ustar header or "PK\3\4", else JSON. InvalidArgument for bytes that are none of these.
// With `format` named, the bytes go to that format's reader whatever they look like (its error
// when they are not of the format).
absl::StatusOr<KeypointClip> ParseKeypointBytes(
    std::string_view bytes, const std::string& origin, const ReadOptions& options,
    std::optional<KeypointFileFormat> format = std::nullopt);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_KEYPOINT_FILE_H_
