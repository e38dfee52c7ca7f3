// Reading MediaPipe Pose landmarks dumped to JSON (there is no official file format; this is
// the shape that dumps of `pose_landmarks`, from the legacy Pose solution or the Tasks
// PoseLandmarker, usually take):
//
//   file     := {"width": W, "height": H, "fps": F, "frames": [frame, ...]} | [frame, ...]
//   frame    := null | [] | pose | [pose, ...] | {"pose_landmarks": poses} | {"landmarks": poses}
//   poses    := null | [] | pose | [pose, ...]
//   pose     := [landmark x 33] | {"landmark": [landmark x 33]}
//   landmark := {"x": X, "y": Y, "z": Z, "visibility": V, "presence": P}
//
// X and Y are normalized to the frame ([0, 1], x right, y down; MediaPipe may go slightly
// outside) and are multiplied by the frame width and height: from the file, else from
// ReadOptions, else an error. Z is ignored. Confidence = visibility (when absent: presence,
// when both are absent: 1), clipped to [0, 1]. "width", "height", "fps" are optional; the
// file's values win over ReadOptions', which only fill in what the file lacks (fps: else
// ReadOptions::fps). An empty frame is all missing; several poses in a frame go through
// TrackPerson. Layout mediapipe33 (keypoint_layouts.h).
#ifndef TRANSMOMO_FORMATS_MEDIAPIPE_JSON_H_
#define TRANSMOMO_FORMATS_MEDIAPIPE_JSON_H_

#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

// True for an object with a "frames" array and no "format" key, or an array whose first
// element is null, an array, or an object with "pose_landmarks" or "landmarks".
bool LooksLikeMediaPipe(const nlohmann::json& j);

// `origin` names the file in errors (which frame, which pose, what is wrong).
absl::StatusOr<KeypointClip> ParseMediaPipeJson(const nlohmann::json& j, const std::string& origin,
                                                const ReadOptions& options);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_MEDIAPIPE_JSON_H_
