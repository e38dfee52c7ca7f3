// The CLI's scene (transmomo retarget SOURCE --scene): the RetargetScene request its flags
// describe, and the response as a clip of everyone for the writers (no LibTorch).
//
// The source goes to the server as a file, which tracks its people: a file's bytes as they are,
// an OpenPose folder as a tar of its *.json frame files. Targets: --target CLIP or --actor ID
// for everyone, or --targets "A,B,..." with one item per person in track order, or
// "TRACK=ITEM,..." for only the named people; an item is a clip file (read as --clip_width etc.
// say) or "actor:ID".
#ifndef TRANSMOMO_CLIENT_CLI_SCENE_REQUEST_H_
#define TRANSMOMO_CLIENT_CLI_SCENE_REQUEST_H_

#include <nlohmann/json.hpp>
#include <string>

#include "absl/status/statusor.h"
#include "client/cli/command_options.h"
#include "formats/keypoint_clip.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::client {

// INVALID_ARGUMENT for --view, --yaw or --person with a scene, a --targets item without a clip
// or actor, a track that is not a number, --targets beside --target or --actor, or none of them.
absl::StatusOr<v1::RetargetSceneRequest> BuildSceneRequest(const RetargetOptions& o,
                                                           const std::string& source);

// The response as a scene to write (formats::KeypointClip::everyone and their spans): each
// person's whole body where the server sent it, else their 15 joints; the source's frame, rate
// and length. `normalized`: write POSE_KEYPOINT normalized (the source was).
formats::KeypointClip SceneClip(const v1::RetargetSceneResponse& resp, bool normalized);

// The JSON document of a scene ("format": "transmomo.scene/1"): the frame, the tracks, every
// person's keypoints (our JSON) with their track and first frame, who was left out and why.
nlohmann::json SceneJson(const v1::RetargetSceneResponse& resp);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_SCENE_REQUEST_H_
