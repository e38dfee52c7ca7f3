// RetargeterService's request plans: a Retarget request (or RenderView's retarget input) and a
// RenderView request checked field by field, their clips cleaned, and turned into plans
// (RetargetPlan: server/handlers/retarget_runner.h) by the planning handlers
// (server/handlers/retarget_planning.h) before any model call; see retargeter_service.h.
#include <optional>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "render/label_map.h"
#include "server/actors/actor_library.h"
#include "server/api/enum_conversion.h"
#include "server/api/file_conversion.h"
#include "server/api/proto_conversion.h"
#include "server/api/retargeter_service.h"
#include "server/handlers/actor_encoding.h"
#include "server/handlers/retarget_planning.h"

namespace transmomo::server {

absl::StatusOr<PreparedClip> RetargeterService::PrepareClip(
    bool has_sequence, const v1::KeypointSequence& sequence, bool has_file,
    const v1::KeypointFile& file, const std::string& field, const std::string& file_field,
    const Cleaning& cleaning) const {
  auto clip = ClipOrFile(has_sequence, sequence, has_file, file, field, file_field, limits_);
  if (!clip.ok()) return clip.status();
  auto prepared = engine_->Prepare(*std::move(clip), cleaning);
  if (!prepared.ok()) return WithField(prepared.status(), has_file ? file_field : field);
  return prepared;
}

absl::StatusOr<RetargetPlan> RetargeterService::PlanRetarget(const v1::RetargetRequest& req,
                                                             const std::string& prefix,
                                                             const std::string& tenant,
                                                             const CallContext& call) {
  if (!req.has_source() && !req.has_source_file()) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "source: required (or source_file)"));
  }
  // Cheap checks first: nothing is cleaned or loaded for a request with a bad field.
  auto cleaning = CleaningFromProto(req.smoothing(), req.smoothing_sigma(), prefix, limits_);
  if (!cleaning.ok()) return cleaning.status();
  if (auto s = ValidateYaw(req.yaw(), prefix + "yaw"); !s.ok()) return s;
  if (auto s = ValidateMethod(req.method(), prefix); !s.ok()) return s;
  if (!v1::ViewMode_IsValid(req.view())) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "view: unknown value ", req.view(),
                     "; use VIEW_MODE_TARGET, VIEW_MODE_SOURCE or VIEW_MODE_YAW"));
  }
  auto choice =
      ChooseViewAndMethod(ViewModeFromProto(req.view()),
                          req.method() == v1::RETARGET_METHOD_UNSPECIFIED
                              ? std::nullopt
                              : std::optional<RetargetMethod>(MethodFromProto(req.method())),
                          req.yaw(), prefix);
  if (!choice.ok()) return choice.status();
  if (req.target_case() == v1::RetargetRequest::TARGET_NOT_SET) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "target: set actor_id, target_sequence or target_file"));
  }
  auto source =
      PrepareClip(req.has_source(), req.source(), req.has_source_file(), req.source_file(),
                  prefix + "source", prefix + "source_file", *cleaning);
  if (!source.ok()) return source.status();
  absl::StatusOr<RetargetPlan> plan;
  if (req.target_case() == v1::RetargetRequest::kActorId) {
    plan = PlanOntoActor(*choice, *std::move(source), actors_, tenant, req.actor_id(), prefix,
                         ActorReencoder(*engine_, call));
  } else {
    const bool file = req.target_case() == v1::RetargetRequest::kTargetFile;
    auto target = PrepareClip(!file, req.target_sequence(), file, req.target_file(),
                              prefix + "target_sequence", prefix + "target_file", *cleaning);
    if (!target.ok()) return target.status();
    plan = PlanOntoClip(*choice, *std::move(source), *std::move(target));
  }
  return plan;
}

absl::StatusOr<RetargeterService::RenderRequestPlan> RetargeterService::PlanRender(
    const v1::RenderViewRequest& req, const std::string& tenant, const CallContext& call) {
  RenderRequestPlan out;
  for (int i = 0; i < req.yaws_size(); ++i) {
    if (auto s = ValidateYaw(req.yaws(i), absl::StrCat("yaws[", i, "]")); !s.ok()) return s;
  }
  out.yaws.assign(req.yaws().begin(), req.yaws().end());
  out.format = req.format() == v1::LABEL_FORMAT_UNSPECIFIED ? v1::LABEL_FORMAT_EDN : req.format();
  if (out.format != v1::LABEL_FORMAT_EDN && out.format != v1::LABEL_FORMAT_CLASS_INDEX &&
      out.format != v1::LABEL_FORMAT_OPENPOSE) {
    return absl::InvalidArgumentError(
        absl::StrCat("format: unknown value ", req.format(),
                     "; use LABEL_FORMAT_EDN, LABEL_FORMAT_CLASS_INDEX or LABEL_FORMAT_OPENPOSE"));
  }
  switch (req.input_case()) {
    case v1::RenderViewRequest::kSequence:
    case v1::RenderViewRequest::kSequenceFile: {
      auto cleaning = CleaningFromProto(req.smoothing(), req.smoothing_sigma(), "", limits_);
      if (!cleaning.ok()) return cleaning.status();
      const bool file = req.input_case() == v1::RenderViewRequest::kSequenceFile;
      auto prepared = PrepareClip(!file, req.sequence(), file, req.sequence_file(), "sequence",
                                  "sequence_file", *cleaning);
      if (!prepared.ok()) return prepared.status();
      out.sequence = *std::move(prepared);
      out.frames = out.sequence->frames();
      out.frame_w = out.sequence->pose.width, out.frame_h = out.sequence->pose.height;
      break;
    }
    case v1::RenderViewRequest::kRetarget: {
      auto p = PlanRetarget(req.retarget(), "retarget.", tenant, call);
      if (!p.ok()) return p.status();
      out.plan = *std::move(p);
      out.frames = out.plan->source.frames();  // a retarget has the source's length
      out.frame_w = out.plan->width, out.frame_h = out.plan->height;
      break;
    }
    case v1::RenderViewRequest::kScene: {
      if (!out.yaws.empty()) {
        return absl::InvalidArgumentError(
            "yaws: a scene is drawn in its people's own views; leave yaws empty");
      }
      auto scene = PlanScene(req.scene(), tenant, call, "scene.");
      if (!scene.ok()) return scene.status();
      const int people = static_cast<int>(scene->plan.people.size());
      if (out.format == v1::LABEL_FORMAT_CLASS_INDEX && people > render::kMaxClassIndexPeople) {
        return absl::InvalidArgumentError(absl::StrCat(
            "format: LABEL_FORMAT_CLASS_INDEX holds ", render::kMaxClassIndexPeople,
            " people per frame, the scene retargets ", people, "; use LABEL_FORMAT_EDN"));
      }
      out.frames = scene->frames;
      out.frame_w = scene->width, out.frame_h = scene->height;
      out.scene = *std::move(scene);
      break;
    }
    default:
      return absl::InvalidArgumentError(
          "input: set sequence, sequence_file or retarget (or scene, every person of a "
          "multi-person clip)");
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
