// Keypoint clips on disk, for the client (no LibTorch, no gRPC):
//  * our JSON format "transmomo.keypoints/1" (docs/api.md):
//      {"format": "transmomo.keypoints/1", "layout": "transmomo15" | "body25" | "coco17",
//       "width": W, "height": H, "fps": F,
//       "frames": [[[x, y, c], ... one per joint], ... one per frame]}
//    x, y in pixels of the W x H frame (x right, y down), c = confidence in [0, 1];
//    other top-level keys are ignored (outputs add "model_version", "joints3d", ...);
//  * an OpenPose JSON folder: one "*_keypoints.json" (or "*.json") file per frame, in name
//    order, people[i].pose_keypoints_2d in BODY_25 (75 numbers); the largest person (bounding
//    box of confident points) of each frame is taken, a frame without people is all missing.
//    OpenPose files carry no frame size or rate: they come from OpenPoseOptions, else the size
//    is the smallest of 640x480, 1280x720, 1920x1080, 3840x2160 holding every point.
#ifndef TRANSMOMO_CLIENT_CLIP_IO_H_
#define TRANSMOMO_CLIENT_CLIP_IO_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo::client {

inline constexpr char kClipFormat[] = "transmomo.keypoints/1";

struct ClipFile {
  std::string layout = "transmomo15";  // "transmomo15" | "body25" | "coco17"
  int joints = 15;                     // 15 | 25 | 17
  int width = 0, height = 0;           // frame, pixels
  double fps = 0;
  int64_t frames = 0;
  std::vector<float> data;  // [frames, joints, 3] (x, y, confidence), frame-major
};

struct OpenPoseOptions {
  int width = 0, height = 0;  // 0 = inferred (see above)
  double fps = 30;
};

// Joints of a layout name, or 0 for an unknown name.
int LayoutJoints(const std::string& layout);

// A file in our JSON format, or an OpenPose folder.
absl::StatusOr<ClipFile> LoadClip(const std::string& path, const OpenPoseOptions& openpose);
absl::StatusOr<ClipFile> ParseClipJson(const nlohmann::json& j, const std::string& origin);
absl::StatusOr<ClipFile> LoadOpenPoseFolder(const std::string& dir, const OpenPoseOptions& o);

// Our JSON format; coordinates rounded to `decimals` (confidence to 3 decimals).
nlohmann::json ClipToJson(const ClipFile& clip, int decimals = 2);

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path);
absl::Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLIP_IO_H_
