// Writing a clip as OpenPose BODY_25 JSON: one file per frame, readable by tools that take
// OpenPose output (and by ReadOpenPoseFolder).
//
// File <dir>/<prefix>_<frame, 12 digits zero-padded>_keypoints.json:
//   {"version": 1.3, "people": [{"person_id": [-1], "pose_keypoints_2d": [75 numbers],
//     "face_keypoints_2d": [], "hand_left_keypoints_2d": [], "hand_right_keypoints_2d": [],
//     "pose_keypoints_3d": [], "face_keypoints_3d": [], "hand_left_keypoints_3d": [],
//     "hand_right_keypoints_3d": []}]}
// pose_keypoints_2d = our 15 joints (BODY_25's first 15) then 10 joints (0, 0, 0); x, y in
// pixels rounded to 0.001, confidence to 1e-6; missing points are (0, 0, 0). A frame with
// every joint missing has "people": [].
#ifndef TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_
#define TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/status.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

struct OpenPoseWriteOptions {
  std::string prefix;      // "" = the folder's own name ("frame" for a root folder)
  bool overwrite = false;  // replace existing <prefix>_*_keypoints.json files
};

// One frame of our 15 joints (`joints15`: [15, 3]) as the OpenPose JSON above.
nlohmann::json OpenPoseFrameJson(const float* joints15);

// Writes every frame of `clip` (any layout; converted by ToOurJoints) into `dir`, creating
// it. Each file is written atomically. Without `overwrite`, AlreadyExists when any
// <prefix>_<digits>_keypoints.json is already there (nothing is written); with it, those
// files are replaced and the ones past the clip's last frame are removed, so the folder
// holds exactly this clip. InvalidArgument for a clip failing ValidateClip's data check.
absl::Status WriteOpenPoseFolder(const KeypointClip& clip, const std::string& dir,
                                 const OpenPoseWriteOptions& options = {});

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_OPENPOSE_WRITER_H_
