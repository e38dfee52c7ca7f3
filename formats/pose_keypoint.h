// POSE_KEYPOINT JSON, the pose type of ComfyUI's controlnet_aux nodes (Fannovel16/
// comfyui_controlnet_aux: src/custom_controlnet_aux/dwpose/__init__.py and open_pose/
// __init__.py, encode_poses_as_dict; node_wrappers/dwpose.py), in and out:
//
//   file   := [frame, ...] | frame             (one frame object alone is a one-frame clip)
//   frame  := {"people": [person, ...], "canvas_width": W, "canvas_height": H}
//   person := {"pose_keypoints_2d": [18 x (x, y, c)], "face_keypoints_2d": [70 or 68 x 3] | null,
//              "hand_left_keypoints_2d": [21 x 3] | null, "hand_right_keypoints_2d": [21 x 3] |
//              null}
//
// The body is OpenPose COCO-18 (layout coco18, keypoint_layouts.h); hands and face in
// formats/body_parts.h's orders (face 70 = the 68 iBUG landmarks then the right and left
// pupils, as DWPose writes it). Missing points are (0, 0, 0); null or [] = that part absent.
//
// Reading:
//  * Coordinates are normalized to the canvas ([0, 1]; ComfyUI's OpenPose node) or pixels of
//    it (the DWPose node), decided per clip: normalized when at least one point is present
//    (!IsMissing) and every present |x| and |y| of every person and part is <= 1, the rule of
//    ComfyUI's own renderers (dwpose/util.py, is_normalized), so a file is read as ComfyUI
//    draws it; normalized coordinates are multiplied by canvas_width / canvas_height and the
//    clip records KeypointClip::normalized_input. No tolerance above 1: the OpenPose node's
//    normalized points never exceed it (it divides points found inside its detect image by
//    that image's padded size), and a wider rule would read a tiny pixel clip differently
//    from ComfyUI.
//  * The OpenPose node writes missing hand and face points as (-1/W', -1/H', 1) for its padded
//    detect size W' x H' (>= 64): in a normalized clip, a hand or face point with both x and y
//    in [-1/64, 0) is missing.
//  * Confidences are clipped to [0, 1] (ComfyUI writes exactly 1 for present points).
//  * Frame size = the canvas (every frame must have the same, positive integers); rate =
//    ReadOptions::fps. A person with no body numbers (null or []) is skipped; several people go
//    through TrackPerson (person_tracking.h), and the followed person's hands and face become
//    the clip's (person_parts.h's TrackedParts).
//  * InvalidArgument naming the frame (and person and field) for a malformed frame, a body
//    that is not 54 numbers, a hand not 63, a face neither 70 nor 68 points, different canvas
//    sizes, a layout option other than coco18, and for AnimalPose (AP10K) frames ("animals"
//    instead of "people").
//
// Writing (PoseKeypointJson): a list of frames, canvas = the clip's frame size. The body as
// COCO-18: a BODY_25 clip through Body25ToCoco18 (its feet are dropped), any other layout first
// as BODY_25 (ToBody25: our 15 joints, then the eyes and ears where the layout has them, missing
// where it has none). Present points are (x, y, 1.0) exactly and missing ones (0, 0, 0), as the
// DWPose node writes them; coordinates are pixels rounded to 0.001, or, normalized (the clip
// was read normalized, or the options ask), divided by the canvas size and rounded to 1e-6 -
// a normalized point outside [-1, 1] (more than a canvas off it) is written missing, so the
// file stays normalized for every reader's rule. Faces are written with 70 points: a 68-point
// face gets its pupils (0, 0, 0). A part the clip has none of, or none of whose points is
// found in that frame, is null (as the DWPose node writes it). A frame with no point of the
// person at all has "people": [].
#ifndef TRANSMOMO_FORMATS_POSE_KEYPOINT_H_
#define TRANSMOMO_FORMATS_POSE_KEYPOINT_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::formats {

// True for an object with "canvas_width" and "people" (or "animals"), or an array whose first
// element is one.
bool LooksLikePoseKeypoint(const nlohmann::json& j);

// The clip (layout kCoco18, with hands and face) of a POSE_KEYPOINT document; `origin` names
// the file in errors.
absl::StatusOr<KeypointClip> ParsePoseKeypoint(const nlohmann::json& j, const std::string& origin,
                                               const ReadOptions& options);

struct PoseKeypointWriteOptions {
  std::optional<bool> normalized;  // nullopt = as the clip was read (normalized_input)
};

// The POSE_KEYPOINT document of `clip` (any layout; a scene, a clip with `everyone`
// (keypoint_clip.h), with every person a frame holds, in track order); InvalidArgument when
// ValidateClip fails (for the clip or one of its people).
absl::StatusOr<nlohmann::json> PoseKeypointJson(const KeypointClip& clip,
                                                const PoseKeypointWriteOptions& options = {});

// PoseKeypointJson written atomically to `path` (file_io.h).
absl::Status WritePoseKeypointFile(const KeypointClip& clip, const std::string& path,
                                   const PoseKeypointWriteOptions& options = {});

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_POSE_KEYPOINT_H_
