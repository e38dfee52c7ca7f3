// Where a command's --out sends a 2D keypoint sequence, chosen by the name:
//   "" or "-"      our JSON ("transmomo.keypoints/1") on stdout
//   NAME.pose.json POSE_KEYPOINT JSON (ComfyUI's controlnet_aux; formats/pose_keypoint.h):
//                  COCO-18 bodies, hands and face, normalized coordinates when the clip was read
//                  from normalized ones, else pixels
//   NAME.json      our JSON file (any other .json name)
//   NAME.npy       NumPy array [15, 2, T] float32, pixels (the reference implementation's layout)
//   NAME.mp4/.avi  a skeleton video (one panel, the clip's frame rate)
//   NAME.png       a still of that video: --sheet_frames frames, evenly spaced, top to bottom
//   a folder       OpenPose JSON, one BODY_25 file per frame (NAME_000000000000_keypoints.json)
//                  with the hands and face the clip has, for EDN / pix2pixHD pipelines: an
//                  existing directory, a name ending in "/", or a name without an extension
// A scene (a clip with `everyone`, a RetargetScene result) is written with every person by the
// OpenPose folder, POSE_KEYPOINT and video outputs; .npy refuses it.
// The clip is written in its own layout where the format can hold it (a whole-body BODY_25
// clip, e.g. a Retarget's whole_body, keeps its eyes, ears and feet in OpenPose folders and its
// eyes and ears in POSE_KEYPOINT), with its hands and face in both; the JSON outputs write the
// command's document (formats::TransmomoJson writes a clip's hands and face).
// Any other extension is refused with the list above. Nothing is written under the final name
// until the output is complete.
#ifndef TRANSMOMO_CLIENT_CLI_SEQUENCE_OUTPUT_H_
#define TRANSMOMO_CLIENT_CLI_SEQUENCE_OUTPUT_H_

#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/status.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_options.h"
#include "render/video_panels.h"

namespace transmomo::client {

enum class OutputKind { kStdout, kJson, kPoseKeypoint, kNpy, kVideo, kSheet, kOpenPoseFolder };

absl::StatusOr<OutputKind> OutputKindFor(const std::string& out);

// clip: any layout clip_io knows (converted to our 15 joints where the format needs it).
// json: the document for the JSON outputs (formats::TransmomoJson(clip) plus extra keys).
// Written where o.path names (--out), replacing an OpenPose folder's files only with
// o.overwrite; reports "wrote ..." on stderr unless o.quiet.
absl::Status WriteSequenceOutput(const OutputOptions& o, const formats::KeypointClip& clip,
                                 const nlohmann::json& json);

// The clip as a panel of a skeleton video: our 15 joints, missing points NaN.
render::PanelTrack TrackFromClip(const formats::KeypointClip& clip, const std::string& title);
// A scene (a clip with `everyone`) as one panel with every person, each in the frames of their
// span (people[k].first_frame on).
render::PanelTrack TrackFromScene(const formats::KeypointClip& scene, const std::string& title);

// A video of `tracks` at o.path (.mp4/.avi, or a still .png of o.sheet_frames frames) with
// o.panel_width x o.panel_height panels, at `fps` frames per second (30 when `fps` is not in
// (0, 240]: a clip that records no rate); shared_scale, shared_frame: render::PanelLayout's.
absl::Status WriteTracksVideo(const OutputOptions& o, const std::vector<render::PanelTrack>& tracks,
                              int columns, bool shared_scale, double fps,
                              bool shared_frame = false);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_SEQUENCE_OUTPUT_H_
