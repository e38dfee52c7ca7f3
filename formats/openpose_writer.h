// Writing a clip as OpenPose BODY_25 JSON: one file per frame, readable by tools that take
// OpenPose output (and by ReadOpenPoseFolder).
//
// File <dir>/<prefix>_<frame, 12 digits zero-padded>_keypoints.json:
//   {"version": 1.3, "people": [{"person_id": [-1], "pose_keypoints_2d": [75 numbers],
//     "face_keypoints_2d": [210 numbers] or [], "hand_left_keypoints_2d": [63] or [],
//     "hand_right_keypoints_2d": [63] or [], "pose_keypoints_3d": [], "face_keypoints_3d": [],
//     "hand_left_keypoints_3d": [], "hand_right_keypoints_3d": []}]}
// pose_keypoints_2d = the clip's BODY_25 joints: a body25 clip's 25 as they are (eyes, ears,
// feet included), any other layout through ToBody25 (body_parts.h: our 15 joints, then the
// eyes, ears and feet where the layout has them, (0, 0, 0) where it has none). The hands (21
// points) and the face (70 points; a 68-point face is written as 70 with the two pupils
// (0, 0, 0)) are written when the clip has them, every frame (a frame without them: zeros, as
// OpenPose writes an undetected hand), and are [] when the clip has none, as OpenPose writes a
// disabled part. x, y in pixels rounded to 0.001, confidence to 1e-6; missing points are
// (0, 0, 0). A frame with every point missing has "people": []. A scene (a clip with
// `everyone`, keypoint_clip.h) is written with every person a frame holds, in track order.
#ifndef TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_
#define TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

struct OpenPoseWriteOptions {
  std::string prefix;      // "" = the folder's own name ("frame" for a root folder)
  bool overwrite = false;  // replace existing <prefix>_*_keypoints.json files
};

// One frame of our 15 joints (`joints15`: [15, 3]) as the OpenPose JSON above (joints 15-24
// and the parts empty).
nlohmann::json OpenPoseFrameJson(const float* joints15);

// One person of a frame (the objects of "people" above), or nullopt when every point is
// missing; arguments as OpenPoseBody25FrameJson's.
std::optional<nlohmann::json> OpenPosePersonJson(const float* body25, const float* hand_left,
                                                 const float* hand_right, const float* face,
                                                 int face_points);
// One frame: `body25` [25, 3]; `hand_left`, `hand_right` [21, 3] and `face` [face_points, 3]
// (68 or 70), each nullptr for a part the clip has none of.
nlohmann::json OpenPoseBody25FrameJson(const float* body25, const float* hand_left,
                                       const float* hand_right, const float* face, int face_points);

// Writes every frame of `clip` (any layout, with its hands and face; see above) into `dir`,
// creating it. Each file is written atomically. Without `overwrite`, AlreadyExists when any
// <prefix>_<digits>_keypoints.json is already there (nothing is written); with it, those
// files are replaced and the ones past the clip's last frame are removed, so the folder
// holds exactly this clip. InvalidArgument for a clip failing ValidateClip's data, hand and
// face checks.
absl::Status WriteOpenPoseFolder(const KeypointClip& clip, const std::string& dir,
                                 const OpenPoseWriteOptions& options = {});

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_
