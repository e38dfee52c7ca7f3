// Reading OpenPose JSON output: a folder with one file per frame, or a single frame file.
//
// Each file is {"people": [{"pose_keypoints_2d": [x0, y0, c0, x1, ...],
// "hand_left_keypoints_2d": [...], "hand_right_keypoints_2d": [...], "face_keypoints_2d": [...],
// ...}, ...], ...}: x, y in pixels of the video frame, c = confidence in [0, 1], (0, 0, 0) =
// not detected. 75 numbers per person are BODY_25 or BODY_25B (told apart by
// DetectBody25Variant unless ReadOptions::layout says which), 54 are COCO-18; people with an
// empty pose_keypoints_2d are skipped, any other count is an error naming the file. Every file
// must use the same count. Multi-person frames go through TrackPerson (person_tracking.h); a
// frame without people is all missing. OpenPose records no frame size or rate: they come from
// ReadOptions (size guessed by InferFrameSize from the body, hands and face when not given).
//
// Hands and face (OpenPose --hand --face): hand_left_keypoints_2d and hand_right_keypoints_2d
// hold 63 numbers (21 points, formats/body_parts.h order), face_keypoints_2d 210 (70 points)
// or 204 (68); [] or null (or no key) = that part absent for that person. The followed
// person's parts become the clip's hand_left, hand_right and face (person_parts.h's
// TrackedParts: a part no frame finds stays empty; frames without it are (0, 0, 0)). Another
// length is an InvalidArgument naming the file, the person and the field, and the numbers
// found and expected.
#ifndef TRANSMOMO_FORMATS_OPENPOSE_READER_H_
#define TRANSMOMO_FORMATS_OPENPOSE_READER_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"
#include "formats/person_parts.h"
#include "formats/person_tracking.h"

namespace transmomo::formats {

// True for an object with a "people" array (one OpenPose frame file).
bool LooksLikeOpenPoseFrame(const nlohmann::json& j);

// One frame file: its people's bodies (pose_keypoints_2d as it is, 75 or 54 numbers) and,
// parallel to them, their hands and face (no feet: those are in the BODY_25 body).
struct OpenPoseFrame {
  Candidates people;
  FrameParts parts;  // parts[i] belongs to people[i]
};

// `origin` names the file in errors (which person, which field, what is wrong).
absl::StatusOr<OpenPoseFrame> ParseOpenPoseFrameWithParts(const nlohmann::json& j,
                                                          const std::string& origin);

// The bodies of ParseOpenPoseFrameWithParts (the same checks, hands and face included).
absl::StatusOr<Candidates> ParseOpenPoseFrame(const nlohmann::json& j, const std::string& origin);

// BODY_25 or BODY_25B for frames of 75-number people. Distances below are divided by the
// bounding-box diagonal of the person's confident points; a check needs its three points
// confident.
//   BODY_25 error:  mean of |p1 - mid(p2, p5)| (neck between the shoulders) and
//                   |p8 - mid(p9, p12)| (mid-hip between the hips), those that can be checked;
//   BODY_25B error: |p17 - mid(p5, p6)| (BODY_25B's neck between its shoulders).
// Every person with both errors votes for the smaller; BODY_25B wins a majority of votes.
// Without any such person, BODY_25B wins when more people have a BODY_25B error below 0.1
// than a BODY_25 error below 0.1. Ties (no evidence included) give BODY_25.
KeypointLayout DetectBody25Variant(const std::vector<Candidates>& frames);

// The frames of one or more frame files (ParseOpenPoseFrameWithParts each) as one clip with the
// followed person's hands and face; `origins` (one per frame) name the files in errors. One
// frame is a one-frame clip.
absl::StatusOr<KeypointClip> ClipFromOpenPoseFrames(const std::vector<OpenPoseFrame>& frames,
                                                    const std::vector<std::string>& origins,
                                                    const ReadOptions& options);
// The same for bodies only (ParseOpenPoseFrame each): no hands or face.
absl::StatusOr<KeypointClip> ClipFromOpenPoseFrames(const std::vector<Candidates>& frames,
                                                    const std::vector<std::string>& origins,
                                                    const ReadOptions& options);

// A folder of "*_keypoints.json" files (or, when there are none, of "*.json" files), one per
// frame in natural name order (file_io.h). InvalidArgument for an empty folder, a file that
// is not JSON or not an OpenPose frame, or a wrong keypoint count; NotFound for no folder.
absl::StatusOr<KeypointClip> ReadOpenPoseFolder(const std::string& dir, const ReadOptions& options);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_OPENPOSE_READER_H_
