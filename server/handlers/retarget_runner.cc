// A retarget plan run on the engine; see retarget_runner.h.
#include "server/handlers/retarget_runner.h"

#include <utility>

#include "pose/part_transfer.h"

namespace transmomo::server {

absl::StatusOr<RetargetResult> RunRetarget(const Engine& engine, const RetargetPlan& plan,
                                           const CallContext& call) {
  RetargetResult result;
  const Codes* target = &plan.target;
  Codes encoded;
  absl::StatusOr<Decoded> decoded;
  if (plan.inline_target) result.target_cleaning = plan.target_clip.cleaning;
  if (plan.inline_target && plan.method == RetargetMethod::kLifted3d) {
    // Both sequences through the network in one pass.
    decoded = engine.RetargetLifted3dInline(
        plan.source, plan.target_clip, plan.view == ViewChoice::kTarget, plan.yaw, call, &encoded);
    target = &encoded;
  } else {
    if (plan.inline_target) {
      auto codes = engine.Encode(plan.target_clip, /*structure_only=*/true, call,
                                 /*with_limb_lengths=*/plan.method != RetargetMethod::kDecoder);
      if (!codes.ok()) return codes.status();
      encoded = *std::move(codes);
      target = &encoded;
    }
    switch (plan.method) {
      case RetargetMethod::kLiftedLimbs:
        decoded = engine.RetargetLiftedLimbs(plan.source, *target, call);
        break;
      case RetargetMethod::kLifted3d:
        decoded = engine.RetargetLifted3d(plan.source, *target, plan.view == ViewChoice::kTarget,
                                          plan.yaw, call);
        break;
      case RetargetMethod::kDecoder:
        decoded = engine.Retarget(plan.source, *target, plan.view, plan.yaw, call);
        break;
    }
  }
  if (!decoded.ok()) return decoded.status();
  if (plan.inline_target) encoded.hand_size = pose::HandSize(plan.target_clip.parts);
  result.decoded = *std::move(decoded);
  result.width = target->width;
  result.height = target->height;
  result.fps = plan.source.fps;
  result.yaw = plan.yaw;
  result.start_x = target->placement.start_x;
  result.source_cleaning = plan.source.cleaning;
  result.target_hand_size = target->hand_size;
  if (!plan.source.parts.empty()) {
    result.parts = pose::TransferParts(plan.source.parts, plan.source.xy.data(),
                                       result.decoded.joints2d.data(), result.decoded.frames,
                                       {target->hand_size});
  }
  return result;
}

}  // namespace transmomo::server
