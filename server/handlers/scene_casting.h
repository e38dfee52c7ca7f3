// RetargetScene's casting on plain C++ types, without gRPC or protobuf: who of a scene's
// tracked people goes onto which of the request's targets (the rule of
// transmomo.v1.RetargetSceneRequest.targets), checked against the tracks before anything is
// cleaned or loaded. Errors name the request field ("targets", "targets[1].tracks[0]").
#ifndef TRANSMOMO_SERVER_HANDLERS_SCENE_CASTING_H_
#define TRANSMOMO_SERVER_HANDLERS_SCENE_CASTING_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"

namespace transmomo::server {

// The fewest frames a person of a scene must be seen in to be retargeted: one motion step of
// the network (kTemporalDownsampling frames).
inline constexpr int kMinScenePersonFrames = 8;

struct SceneRole {
  int track = 0;   // the person (formats::PersonSpan::track)
  int target = 0;  // index into the request's targets
};

struct SceneCast {
  std::vector<SceneRole> roles;  // by track id
  struct LeftOut {
    int track = 0;
    std::string reason;
  };
  std::vector<LeftOut> left_out;  // the people not retargeted, by track id
};

// The cast of `people` (the source's tracks, by id) onto targets of which target i names the
// tracks `target_tracks[i]` (empty: none). INVALID_ARGUMENT for no targets, a mix of targets
// that name tracks and targets that do not, another count than one or one per person for
// targets that name none, a track that does not exist or is named twice, a person to retarget
// seen in fewer than kMinScenePersonFrames frames (one target for everyone leaves such people
// out instead, in `left_out`), or more than `max_people` people to retarget.
absl::StatusOr<SceneCast> CastScene(const std::vector<std::vector<int>>& target_tracks,
                                    const std::vector<formats::PersonSpan>& people, int max_people);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_SCENE_CASTING_H_
