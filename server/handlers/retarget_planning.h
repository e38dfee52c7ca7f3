// Retarget's planning on plain C++ types, without gRPC or protobuf: which view and method a
// request gets (its own, or the best for the view), which combinations cannot apply, and the
// plan onto an actor profile (loaded in the caller's namespace, the default method falling back
// where the profile lacks what it needs) or onto an inline clip. The API layer reads and checks
// the request's fields, cleans its clips, and calls these; every error names the request field
// with `prefix` ("" or "retarget.").
#ifndef TRANSMOMO_SERVER_HANDLERS_RETARGET_PLANNING_H_
#define TRANSMOMO_SERVER_HANDLERS_RETARGET_PLANNING_H_

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "server/actors/actor_library.h"
#include "server/handlers/retarget_runner.h"
#include "server/types/clip.h"

namespace transmomo::server {

// "VIEW_MODE_TARGET", ..., as the API names the model's ViewMode (model/inference.h).
const char* ViewModeName(ViewMode mode);

// A request's view and method, resolved.
struct ViewAndMethod {
  ViewMode view = ViewMode::kTarget;
  RetargetMethod method = RetargetMethod::kLifted3d;
  bool method_asked = false;  // the request named the method (no fallback then)
  double yaw = 0;             // radians; 0 unless view is kYaw
};

// Unset view: the target's, or the source's for lifted limbs (its only one). Unset method: the
// one closest to the truth on the ground-truth benchmark for the view (docs/api.md): lifted 3D
// in the target's and the source's view, the decoder for a turn by `yaw` (the lifted depth is
// less accurate seen from the side). INVALID_ARGUMENT for lifted limbs in another view than the
// source's or with a yaw, and for a yaw without kYaw. Cheap: no clip is cleaned or loaded first.
absl::StatusOr<ViewAndMethod> ChooseViewAndMethod(std::optional<ViewMode> view,
                                                  std::optional<RetargetMethod> method, double yaw,
                                                  const std::string& prefix);

// The plan of `source` onto actor `actor_id` of `tenant` (ActorLibrary::LoadUsable, which makes
// a profile of another model again with `reencode`, within the caller's call; without one such a
// profile is FAILED_PRECONDITION). Lifted
// limbs need the profile's limb lengths and an asked-for lifted 3D its lift geometry
// (FAILED_PRECONDITION saying to create it again); the default lifted 3D falls back to the
// decoder (the plan's method says so).
absl::StatusOr<RetargetPlan> PlanOntoActor(const ViewAndMethod& choice, PreparedClip source,
                                           const ActorLibrary& actors, const std::string& tenant,
                                           const std::string& actor_id, const std::string& prefix,
                                           const ActorLibrary::Reencoder& reencode = {});

// The plan of `source` onto the inline clip `target` (encoded when the plan runs).
RetargetPlan PlanOntoClip(const ViewAndMethod& choice, PreparedClip source, PreparedClip target);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_RETARGET_PLANNING_H_
