// RetargeterService's request plans: a Retarget request (or RenderView's retarget input) and a
// RenderView request checked field by field and turned into plans of cleaned keypoints and
// codes (RetargetPlan: server/handlers/retarget_runner.h) before any model call; see
// retargeter_service.h.
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/actors/actor_library.h"
#include "server/api/proto_conversion.h"
#include "server/api/retargeter_service.h"

namespace transmomo::server {

absl::StatusOr<PreparedClip> RetargeterService::PrepareSequence(
    const v1::KeypointSequence& seq, double smoothing_sigma, const std::string& field,
    const std::string& sigma_field) const {
  auto clip = ClipFromProto(seq, field, limits_);
  if (!clip.ok()) return clip.status();
  if (auto s = ValidateSmoothing(smoothing_sigma, sigma_field, limits_); !s.ok()) return s;
  auto prepared = engine_->Prepare(*clip, smoothing_sigma);
  if (!prepared.ok()) return WithField(prepared.status(), field);
  return prepared;
}

absl::StatusOr<RetargetPlan> RetargeterService::PlanRetarget(const v1::RetargetRequest& req,
                                                             const std::string& prefix,
                                                             const std::string& tenant) {
  if (!req.has_source()) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "source: required"));
  }
  // Cheap checks first: nothing is cleaned or loaded for a request with a bad field.
  if (auto s = ValidateSmoothing(req.smoothing_sigma(), prefix + "smoothing_sigma", limits_);
      !s.ok()) {
    return s;
  }
  if (auto s = ValidateYaw(req.yaw(), prefix + "yaw"); !s.ok()) return s;
  if (!v1::RetargetMethod_IsValid(req.method())) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "method: unknown value ", req.method(),
                     "; use RETARGET_METHOD_LIFTED_3D, RETARGET_METHOD_DECODER or "
                     "RETARGET_METHOD_LIFTED_LIMBS"));
  }
  const bool method_asked = req.method() != v1::RETARGET_METHOD_UNSPECIFIED;
  // Unset: the target's view, or the source's for lifted limbs (its only one).
  const v1::ViewMode mode = req.view() != v1::VIEW_MODE_UNSPECIFIED ? req.view()
                            : req.method() == v1::RETARGET_METHOD_LIFTED_LIMBS
                                ? v1::VIEW_MODE_SOURCE
                                : v1::VIEW_MODE_TARGET;
  if (!v1::ViewMode_IsValid(mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "view: unknown value ", req.view(),
                     "; use VIEW_MODE_TARGET, VIEW_MODE_SOURCE or VIEW_MODE_YAW"));
  }
  // Unset method: the one closest to the truth on the ground-truth benchmark for the view
  // (docs/api.md): the lifted 3D retarget in the target's and the source's view, the decoder
  // for a turn by `yaw` (the lifted depth is less accurate seen from the side).
  v1::RetargetMethod method = req.method();
  if (!method_asked) {
    method =
        mode == v1::VIEW_MODE_YAW ? v1::RETARGET_METHOD_DECODER : v1::RETARGET_METHOD_LIFTED_3D;
  }
  const bool lifted = method == v1::RETARGET_METHOD_LIFTED_LIMBS;
  if (lifted && mode != v1::VIEW_MODE_SOURCE) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "view: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view (got ",
        v1::ViewMode_Name(mode),
        "); use VIEW_MODE_SOURCE or leave view unset, or use RETARGET_METHOD_DECODER to change "
        "the view"));
  }
  if (lifted && req.yaw() != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "yaw: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view, ",
                     "so yaw must be 0 (got ", req.yaw(),
                     "); use RETARGET_METHOD_DECODER with VIEW_MODE_YAW to turn it"));
  }
  if (mode != v1::VIEW_MODE_YAW && req.yaw() != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "yaw: only used with view = VIEW_MODE_YAW (got ", v1::ViewMode_Name(mode), ")"));
  }
  if (req.target_case() == v1::RetargetRequest::TARGET_NOT_SET) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "target: set actor_id or target_sequence"));
  }
  RetargetPlan plan;
  auto source = PrepareSequence(req.source(), req.smoothing_sigma(), prefix + "source",
                                prefix + "smoothing_sigma");
  if (!source.ok()) return source.status();
  plan.source = *std::move(source);
  if (req.target_case() == v1::RetargetRequest::kActorId) {
    auto profile = actors_.LoadUsable(tenant, req.actor_id(), prefix + "actor_id");
    if (!profile.ok()) return profile.status();
    if (lifted && profile->limb_lengths.empty()) {
      return absl::FailedPreconditionError(absl::StrCat(
          prefix, "actor_id: actor \"", profile->id,
          "\" was created by an older server without limb lengths; create it again (CreateActor "
          "with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_LIMBS"));
    }
    if (method == v1::RETARGET_METHOD_LIFTED_3D && profile->lift.empty()) {
      if (method_asked) {
        return absl::FailedPreconditionError(absl::StrCat(
            prefix, "actor_id: actor \"", profile->id,
            "\" was created by an older server without its lift geometry; create it again "
            "(CreateActor with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_3D"));
      }
      method = v1::RETARGET_METHOD_DECODER;  // the default falls back; the response says so
    }
    plan.target = ProfileCodes(*profile);
    plan.width = plan.target.width;
    plan.height = plan.target.height;
  } else {
    auto target = PrepareSequence(req.target_sequence(), req.smoothing_sigma(),
                                  prefix + "target_sequence", prefix + "smoothing_sigma");
    if (!target.ok()) return target.status();
    plan.inline_target = true;
    plan.target_clip = *std::move(target);
    plan.width = plan.target_clip.width;
    plan.height = plan.target_clip.height;
  }
  plan.yaw = mode == v1::VIEW_MODE_YAW ? req.yaw() : 0.0;
  plan.view = mode == v1::VIEW_MODE_TARGET ? ViewChoice::kTarget : ViewChoice::kSource;
  plan.method = MethodFromProto(method);
  return plan;
}

absl::StatusOr<RetargeterService::RenderRequestPlan> RetargeterService::PlanRender(
    const v1::RenderViewRequest& req, const std::string& tenant) {
  RenderRequestPlan out;
  for (int i = 0; i < req.yaws_size(); ++i) {
    if (auto s = ValidateYaw(req.yaws(i), absl::StrCat("yaws[", i, "]")); !s.ok()) return s;
  }
  out.yaws.assign(req.yaws().begin(), req.yaws().end());
  out.format = req.format() == v1::LABEL_FORMAT_UNSPECIFIED ? v1::LABEL_FORMAT_EDN : req.format();
  if (out.format != v1::LABEL_FORMAT_EDN && out.format != v1::LABEL_FORMAT_CLASS_INDEX) {
    return absl::InvalidArgumentError(
        absl::StrCat("format: unknown value ", req.format(),
                     "; use LABEL_FORMAT_EDN or LABEL_FORMAT_CLASS_INDEX"));
  }
  switch (req.input_case()) {
    case v1::RenderViewRequest::kSequence: {
      auto prepared = PrepareSequence(req.sequence(), 0, "sequence", "smoothing_sigma");
      if (!prepared.ok()) return prepared.status();
      out.sequence = *std::move(prepared);
      out.frames = out.sequence->frames;
      out.frame_w = out.sequence->width, out.frame_h = out.sequence->height;
      break;
    }
    case v1::RenderViewRequest::kRetarget: {
      auto p = PlanRetarget(req.retarget(), "retarget.", tenant);
      if (!p.ok()) return p.status();
      out.plan = *std::move(p);
      out.frames = out.plan->source.frames;  // a retarget has the source's length
      out.frame_w = out.plan->width, out.frame_h = out.plan->height;
      break;
    }
    default:
      return absl::InvalidArgumentError("input: set sequence or retarget");
  }
  if (static_cast<int64_t>(out.yaws.size()) > out.frames) {
    return absl::InvalidArgumentError(absl::StrCat("yaws: ", out.yaws.size(), " yaws for ",
                                                   out.frames, " frames (at most one per frame)"));
  }
  out.out_w = req.width() == 0 ? out.frame_w : req.width();
  out.out_h = req.height() == 0 ? out.frame_h : req.height();
  const int out_w = out.out_w, out_h = out.out_h;
  for (auto [name, v, given] :
       {std::tuple{"width", out_w, req.width()}, std::tuple{"height", out_h, req.height()}}) {
    if (v < limits_.min_render_size || v > limits_.max_render_size) {
      return absl::InvalidArgumentError(absl::StrCat(
          name, ": ", given == 0 ? "0 means the frame size, " : "", v, " pixels is outside [",
          limits_.min_render_size, ", ", limits_.max_render_size, "]"));
    }
  }
  if (static_cast<int64_t>(out_w) * out_h > limits_.max_render_pixels) {
    return absl::InvalidArgumentError(absl::StrCat(
        "width: ", out_w, " x ", out_h, " = ", static_cast<int64_t>(out_w) * out_h,
        " pixels per frame is more than the server's limit of ", limits_.max_render_pixels));
  }
  return out;
}

}  // namespace transmomo::server
