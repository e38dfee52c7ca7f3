// RetargetScene's model work on plain C++ types, without gRPC or protobuf: a validated scene
// (every cast person's cleaned clip, the targets as actor codes or cleaned clips, the method)
// run on the Engine as one model call (Engine::RetargetScene), each person's hands, feet and
// face carried onto their result. The gRPC layer makes the plan from a request and the response
// from the results.
#ifndef TRANSMOMO_SERVER_HANDLERS_SCENE_RUNNER_H_
#define TRANSMOMO_SERVER_HANDLERS_SCENE_RUNNER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/engine/engine.h"
#include "server/types/clip.h"

namespace transmomo::server {

// One target of a scene: an actor profile's codes (with what the method needs) or a cleaned
// clip encoded when the scene runs.
struct SceneTargetPlan {
  std::string actor_id;  // "" for an inline clip
  Codes codes;           // an actor's
  PreparedClip clip;     // an inline target's
  bool is_inline() const { return actor_id.empty(); }
};

struct ScenePersonPlan {
  int track = 0;
  int64_t first_frame = 0;  // the source frame of the clip's frame 0
  PreparedClip source;      // the track's frames, cleaned, in the source's frame
  int target = 0;           // index into ScenePlan::targets
};

struct ScenePlan {
  std::vector<ScenePersonPlan> people;  // by track id
  std::vector<SceneTargetPlan> targets;
  RetargetMethod method = RetargetMethod::kLifted3d;
};

struct ScenePersonResult {
  int track = 0;
  int64_t first_frame = 0;
  Decoded decoded;  // (T, 15, 2) and (T, 15, 3), the source's pixels, T = the track's frames
  formats::BodyParts parts;  // the source's parts carried onto it; empty when it has none
  CleaningReport source_cleaning;
  std::optional<CleaningReport> target_cleaning;  // an inline target's
  std::string actor_id;
};

// Runs `plan` on `engine` as one model call within `call`'s deadline and cancellation. Each
// person's parts are scaled to their target's hands (Codes::hand_size; an inline target's from
// its own parts).
absl::StatusOr<std::vector<ScenePersonResult>> RunScene(const Engine& engine, const ScenePlan& plan,
                                                        const CallContext& call);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_SCENE_RUNNER_H_
