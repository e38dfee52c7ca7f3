// A retarget plan run on the engine; see retarget_runner.h.
#include "server/handlers/retarget_runner.h"

#include <utility>

#include "pose/part_transfer.h"

namespace transmomo::server {

absl::StatusOr<RetargetResult> RunRetarget(const Engine& engine, const RetargetPlan& plan,
                                           const CallContext& call) {
  RetargetSpec spec;
  spec.source = plan.source.rows();
  if (plan.inline_target) {
    spec.target_pose = plan.target_clip.rows();
  } else {
    spec.target_codes = &plan.target;
  }
  spec.method = plan.method;
  spec.view = plan.view;
  spec.yaw = plan.yaw;
  auto outcome = engine.Retarget(spec, call);
  if (!outcome.ok()) return outcome.status();
  Codes& encoded = outcome->target_codes;
  if (plan.inline_target) encoded.hand_size = pose::HandSize(plan.target_clip.parts());
  const Codes& target = plan.inline_target ? encoded : plan.target;
  RetargetResult result;
  result.decoded = std::move(outcome->decoded);
  result.width = target.width;
  result.height = target.height;
  result.fps = plan.source.pose.fps;
  result.yaw = plan.yaw;
  result.start_x = target.placement.start_x;
  result.source_cleaning = plan.source.cleaning;
  if (plan.inline_target) result.target_cleaning = plan.target_clip.cleaning;
  result.target_hand_size = target.hand_size;
  if (const formats::BodyParts parts = plan.source.parts(); !parts.empty()) {
    result.parts = pose::TransferParts(parts, plan.source.xy.data(), result.decoded.joints2d.data(),
                                       result.decoded.frames, {target.hand_size});
  }
  return result;
}

}  // namespace transmomo::server
