// Retarget's model work on plain C++ types, without gRPC or protobuf: a validated plan (the
// cleaned source, the target as an actor profile's codes or a cleaned clip, the view, the
// method) run on the Engine. Retarget and the retarget input of RenderView both run it; the gRPC
// layer (server/api/) makes the plan from a request and the response from the result.
#ifndef TRANSMOMO_SERVER_HANDLERS_RETARGET_RUNNER_H_
#define TRANSMOMO_SERVER_HANDLERS_RETARGET_RUNNER_H_

#include <cstdint>
#include <optional>

#include "absl/status/statusor.h"
#include "server/engine/engine.h"
#include "server/types/clip.h"

namespace transmomo::server {

// A validated retarget with its inputs cleaned, before any model call.
struct RetargetPlan {
  PreparedClip source;
  bool inline_target = false;  // target_clip is encoded at run time
  PreparedClip target_clip;    // inline_target
  Codes target;                // from an actor profile (!inline_target)
  int width = 0, height = 0;   // the target's frame, pixels
  // As model/inference.h's RetargetSpec: kLifted3d needs a target with its lift geometry,
  // kLiftedLimbs view kSource; a yaw (radians) only with ViewMode::kYaw.
  ViewMode view = ViewMode::kTarget;
  double yaw = 0;
  RetargetMethod method = RetargetMethod::kDecoder;
};

struct RetargetResult {
  Decoded decoded;            // (T, 15, 2) and (T, 15, 3), the target's pixels, T = source frames
  int width = 0, height = 0;  // target frame
  double fps = 0;             // source fps
  double yaw = 0;             // yaw the 2D projection was made at
  float start_x = 0;          // target's first-frame hip x (the yaw axis)
  CleaningReport source_cleaning;
  std::optional<CleaningReport> target_cleaning;  // an inline target's
  // The source's eyes, ears, feet, hands and face carried onto decoded.joints2d
  // (pose/part_transfer.h), target pixels; every part empty when the source has none.
  formats::BodyParts parts;
  float target_hand_size = 0;  // the target's (Codes::hand_size), pixels; 0 = none
};

// Runs `plan` on `engine` as one model call (Engine::Retarget) within `call`'s deadline and
// cancellation. The source's parts are carried onto the result, scaled to the target's hands
// (Codes::hand_size; an inline target's from its own parts).
absl::StatusOr<RetargetResult> RunRetarget(const Engine& engine, const RetargetPlan& plan,
                                           const CallContext& call);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_RETARGET_RUNNER_H_
