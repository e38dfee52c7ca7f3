// The whole-body points of detected people beside their bodies (feet, hands, face), as the
// whole-body readers parse them per candidate (OpenPose JSON, POSE_KEYPOINT, COCO-WholeBody),
// and the step that keeps those of the person that tracking followed (TrackedPerson::chosen).
//
// Shapes (formats/body_parts.h orders; each point (x, y, confidence), pixels):
//   PersonParts::feet [6, 3], hand_left / hand_right [21, 3], face [68 or 70, 3], each empty
//   when the file has none for that person (an empty array or null).
#ifndef TRANSMOMO_FORMATS_PERSON_PARTS_H_
#define TRANSMOMO_FORMATS_PERSON_PARTS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/body_parts.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

struct PersonParts {
  std::vector<float> feet;                   // [6, 3] or empty
  std::vector<float> hand_left, hand_right;  // [21, 3] or empty
  std::vector<float> face;                   // [68, 3], [70, 3] or empty
};

// One frame's parts, parallel to its Candidates (parts[i] belongs to candidate i).
using FrameParts = std::vector<PersonParts>;

// A flat [x0, y0, c0, x1, ...] array of `field` in `origin`: empty for null or [] (the part is
// absent), else one of `point_counts` points. InvalidArgument "<origin>: <field> has N
// numbers; expected 63 (21 points x [x, y, c])" for another length (never truncated), or
// "<origin>: <field>[n] is not a number".
absl::StatusOr<std::vector<float>> ParsePartArray(const nlohmann::json& array,
                                                  const std::string& origin,
                                                  const std::string& field,
                                                  const std::vector<int>& point_counts);

// The hands and face of one OpenPose-style person object (OpenPose JSON, POSE_KEYPOINT):
// "hand_left_keypoints_2d" and "hand_right_keypoints_2d" (21 points), "face_keypoints_2d" (70
// or 68 points), each absent, null or [] for none (ParsePartArray; the field is named
// "<who>.<key>", e.g. "people[0].face_keypoints_2d", in errors).
absl::StatusOr<PersonParts> ParseOpenPoseParts(const nlohmann::json& person,
                                               const std::string& origin, const std::string& who);

// The parts of parts[f][chosen[f]] for every frame f (chosen: TrackedPerson::chosen, -1 = the
// person was not found; `parts` may be shorter than a frame's candidates, or empty: no parts),
// as BodyParts of chosen.size() frames (no head). A part that no frame gives a found point
// (IsMissing) stays empty; otherwise frames without it are (0, 0, 0), as are missing points.
// The face has 70 points when any chosen face has 70 (68-point ones get their pupils
// (0, 0, 0)), else 68.
BodyParts TrackedParts(const std::vector<FrameParts>& parts, const std::vector<int>& chosen);

// The frames [first, first + count) of `parts` (fewer where `parts` is shorter): those of one
// track, for TrackedParts with that track's chosen (KeypointClip::everyone).
std::vector<FrameParts> PartsOfFrames(const std::vector<FrameParts>& parts, int64_t first,
                                      int64_t count);

// Sets the hands and face of every clip of clip->everyone from `parts` and chosen_by_track
// (ClipFromCandidates'), and their frame to clip's (which the parts may have set).
void SetEveryonesHandsAndFace(const std::vector<FrameParts>& parts,
                              const std::vector<std::vector<int>>& chosen_by_track,
                              KeypointClip* clip);

// Sets clip's hand_left, hand_right, face and face_points from `parts` (its feet are the
// body's business: AssembleBody25).
void SetHandsAndFace(const BodyParts& parts, KeypointClip* clip);

// As SetRateAndFrameSize (keypoint_clip.h), with the frame size guessed from the body and the
// clip's hands and face together when options give none.
void SetRateAndFrameSizeWithParts(const ReadOptions& options, KeypointClip* clip);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_PERSON_PARTS_H_
