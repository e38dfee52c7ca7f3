// Retarget's view, method and plan; see retarget_planning.h.
#include "server/handlers/retarget_planning.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace transmomo::server {
namespace {

RetargetPlan WithChoice(const ViewAndMethod& choice, PreparedClip source) {
  RetargetPlan plan;
  plan.source = std::move(source);
  plan.yaw = choice.yaw;
  plan.view = choice.view;
  plan.method = choice.method;
  return plan;
}

}  // namespace

const char* ViewModeName(ViewMode mode) {
  switch (mode) {
    case ViewMode::kTarget:
      return "VIEW_MODE_TARGET";
    case ViewMode::kSource:
      return "VIEW_MODE_SOURCE";
    case ViewMode::kYaw:
      return "VIEW_MODE_YAW";
  }
  return "VIEW_MODE_UNSPECIFIED";
}

absl::StatusOr<ViewAndMethod> ChooseViewAndMethod(std::optional<ViewMode> view,
                                                  std::optional<RetargetMethod> method, double yaw,
                                                  const std::string& prefix) {
  ViewAndMethod out;
  out.method_asked = method.has_value();
  const bool lifted = method == RetargetMethod::kLiftedLimbs;
  out.view = view.value_or(lifted ? ViewMode::kSource : ViewMode::kTarget);
  out.method = method.value_or(out.view == ViewMode::kYaw ? RetargetMethod::kDecoder
                                                          : RetargetMethod::kLifted3d);
  if (lifted && out.view != ViewMode::kSource) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "view: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view (got ",
        ViewModeName(out.view),
        "); use VIEW_MODE_SOURCE or leave view unset, or use RETARGET_METHOD_DECODER to change "
        "the view"));
  }
  if (lifted && yaw != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "yaw: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view, ",
                     "so yaw must be 0 (got ", yaw,
                     "); use RETARGET_METHOD_DECODER with VIEW_MODE_YAW to turn it"));
  }
  if (out.view != ViewMode::kYaw && yaw != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "yaw: only used with view = VIEW_MODE_YAW (got ", ViewModeName(out.view), ")"));
  }
  out.yaw = out.view == ViewMode::kYaw ? yaw : 0.0;
  return out;
}

absl::StatusOr<RetargetPlan> PlanOntoActor(const ViewAndMethod& choice, PreparedClip source,
                                           const ActorLibrary& actors, const std::string& tenant,
                                           const std::string& actor_id, const std::string& prefix,
                                           const ActorLibrary::Reencoder& reencode) {
  auto profile = actors.LoadUsable(tenant, actor_id, prefix + "actor_id", reencode);
  if (!profile.ok()) return profile.status();
  ViewAndMethod used = choice;
  if (used.method == RetargetMethod::kLiftedLimbs && profile->codes.limb_lengths.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        prefix, "actor_id: actor \"", profile->id,
        "\" was created by an older server without limb lengths; create it again (CreateActor "
        "with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_LIMBS"));
  }
  if (used.method == RetargetMethod::kLifted3d && profile->codes.lift.empty()) {
    if (used.method_asked) {
      return absl::FailedPreconditionError(absl::StrCat(
          prefix, "actor_id: actor \"", profile->id,
          "\" was created by an older server without its lift geometry; create it again "
          "(CreateActor with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_3D"));
    }
    used.method = RetargetMethod::kDecoder;  // the default falls back; the response says so
  }
  RetargetPlan plan = WithChoice(used, std::move(source));
  plan.target = profile->codes;
  plan.width = plan.target.width;
  plan.height = plan.target.height;
  return plan;
}

RetargetPlan PlanOntoClip(const ViewAndMethod& choice, PreparedClip source, PreparedClip target) {
  RetargetPlan plan = WithChoice(choice, std::move(source));
  plan.inline_target = true;
  plan.target_clip = std::move(target);
  plan.width = plan.target_clip.pose.width;
  plan.height = plan.target_clip.pose.height;
  return plan;
}

}  // namespace transmomo::server
