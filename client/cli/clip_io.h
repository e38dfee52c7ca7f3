// Keypoint clips on disk, for the client (no LibTorch, no gRPC): LoadClip reads every format
// below into a formats::KeypointClip (the pose type of formats/ and the client); the writers turn
// one into our JSON, OpenPose JSON, POSE_KEYPOINT JSON or NumPy files. The parsing itself lives in
// formats/ (one file per format); this is the dispatcher the CLI calls.
//
// Readable formats (x, y in pixels of the W x H frame, x right, y down; c = confidence in
// [0, 1]; hands and face in formats/body_parts.h's orders):
//  * our JSON format "transmomo.keypoints/1" (docs/api.md):
//      {"format": "transmomo.keypoints/1", "layout": <a layout name, formats::LayoutName>,
//       "width": W, "height": H, "fps": F,
//       "frames": [[[x, y, c], ... one per joint], ... one per frame],
//       "hand_left": [[[x, y, c] x 21], ... one per frame], "hand_right": (the same),
//       "face": [[[x, y, c] x 68 or 70], ... one per frame], "normalized_input": true}
//    the last four keys optional (absent or null = none; normalized_input: KeypointClip's);
//    other top-level keys are ignored (outputs add "model_version", "joints3d", ...);
//  * an OpenPose JSON folder (formats/openpose_reader.h): one "*_keypoints.json" (or
//    "*.json") file per frame in natural name order, BODY_25 or BODY_25B (auto-detected) or
//    COCO-18, with the hands and face when the files have them; a single OpenPose frame file
//    is a one-frame clip;
//  * POSE_KEYPOINT JSON of ComfyUI's DWPose / OpenPose nodes (formats/pose_keypoint.h):
//    [{"people": [...], "canvas_width", "canvas_height"}, ...] or one such frame, coco18 with
//    hands and face, pixel or normalized coordinates (recognised per clip, recorded in
//    formats::KeypointClip::normalized_input);
//  * COCO-WholeBody results of MMPose (formats/coco_wholebody.h): 133 points per entry (399
//    numbers, or 51 with foot_kpts, face_kpts, lefthand_kpts, righthand_kpts), body25 with
//    hands and the 68-point face;
//  * COCO keypoint results of Detectron2 / MMPose (formats/coco_results.h), coco17;
//  * MediaPipe Pose landmark dumps (formats/mediapipe_json.h), mediapipe33;
//  * NumPy .npy joint arrays [15, 2, T], [T, 15, 2], [T, 15, 3] (formats/npy_reader.h).
// Detector files with several people per frame follow one person (formats/person_tracking.h,
// LoadOptions::person), hands and face included. Files without a frame size or rate get
// LoadOptions' (the size is guessed from the points when not given, formats/frame_size.h). A
// loaded detector file keeps its own layout; ToOurJoints converts any clip to our 15 joints
// (keeping its hands and face).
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

inline constexpr char kClipFormat[] = "transmomo.keypoints/1";

struct LoadOptions {
  int width = 0, height = 0;    // frame size, pixels, for files without one (0 = guessed)
  double fps = 30;              // frame rate for files without one
  std::string layout = "auto";  // "auto" or a layout name (formats::LayoutName)
  int person = 0;               // which person of multi-person files (0 = the main one)
};

// Any format above: a folder is read as OpenPose output, a ".npy" file as NumPy, any other
// file as JSON, told apart by its content. An unknown JSON shape is an InvalidArgument that
// lists the accepted formats.
absl::StatusOr<formats::KeypointClip> LoadClip(const std::string& path, const LoadOptions& options);
// Our JSON format only.
absl::StatusOr<formats::KeypointClip> ParseClipJson(const nlohmann::json& j,
                                                    const std::string& origin);
// Any JSON format above (our format, POSE_KEYPOINT, COCO-WholeBody and COCO results, an OpenPose
// frame, MediaPipe), told apart by content in that order.
absl::StatusOr<formats::KeypointClip> ParseAnyClipJson(const nlohmann::json& j,
                                                       const std::string& origin,
                                                       const LoadOptions& options);
absl::StatusOr<formats::KeypointClip> LoadOpenPoseFolder(const std::string& dir,
                                                         const LoadOptions& options);

// Our JSON format; coordinates rounded to `decimals` (confidence to 3 decimals); the hands and
// face when the clip has them (missing points as [0, 0, 0]), "normalized_input": true when set.
nlohmann::json ClipToJson(const formats::KeypointClip& clip, int decimals = 2);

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
