// RetargeterService's RetargetScene: the request checked field by field, the source's people
// read and cast onto the targets (server/handlers/scene_casting.h), each person and inline
// target cleaned, the actor targets loaded, all before the one model call
// (server/handlers/scene_runner.h), and the response made of the results; see
// retargeter_service.h.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "server/actors/actor_library.h"
#include "server/api/clip_checks.h"
#include "server/api/enum_conversion.h"
#include "server/api/file_conversion.h"
#include "server/api/parts_conversion.h"
#include "server/api/proto_conversion.h"
#include "server/api/retargeter_service.h"
#include "server/handlers/actor_encoding.h"
#include "server/handlers/scene_casting.h"

namespace transmomo::server {
namespace {

// What the actor `profile` lacks for `method`, "" when nothing.
std::string MissingForMethod(const ActorProfile& profile, RetargetMethod method) {
  if (method == RetargetMethod::kLiftedLimbs && profile.codes.limb_lengths.empty()) {
    return "its limb lengths (RETARGET_METHOD_LIFTED_LIMBS)";
  }
  if (method == RetargetMethod::kLifted3d && profile.codes.lift.empty()) {
    return "its lift geometry (RETARGET_METHOD_LIFTED_3D)";
  }
  return "";
}

}  // namespace

absl::StatusOr<RetargeterService::ScenePlanAndSource> RetargeterService::PlanScene(
    const v1::RetargetSceneRequest& req, const std::string& tenant, const CallContext& call,
    const std::string& prefix) {
  auto plan = PlanSceneFields(req, tenant, call);
  if (plan.ok() || prefix.empty()) return plan;
  // Every message starts with its field's path: RenderView's scene names it "scene.<path>".
  absl::Status prefixed(plan.status().code(), prefix + std::string(plan.status().message()));
  plan.status().ForEachPayload(
      [&](absl::string_view url, const absl::Cord& payload) { prefixed.SetPayload(url, payload); });
  return prefixed;
}

absl::StatusOr<RetargeterService::ScenePlanAndSource> RetargeterService::PlanSceneFields(
    const v1::RetargetSceneRequest& req, const std::string& tenant, const CallContext& call) {
  // Cheap checks first: nothing is read, cleaned or loaded for a request with a bad field.
  auto cleaning = CleaningFromProto(req.smoothing(), req.smoothing_sigma(), "", limits_);
  if (!cleaning.ok()) return cleaning.status();
  if (auto s = ValidateMethod(req.method(), ""); !s.ok()) return s;
  ScenePlanAndSource out;
  ScenePlan& plan = out.plan;
  plan.method = req.method() == v1::RETARGET_METHOD_UNSPECIFIED ? RetargetMethod::kLifted3d
                                                                : MethodFromProto(req.method());
  for (int i = 0; i < req.targets_size(); ++i) {
    if (req.targets(i).target_case() == v1::SceneTarget::TARGET_NOT_SET) {
      return absl::InvalidArgumentError(
          absl::StrCat("targets[", i, "]: set actor_id, target_sequence or target_file"));
    }
  }
  if (req.has_source_file() && req.source_file().person() != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("source_file.person: a scene takes everyone the file shows; leave person "
                     "unset (got ",
                     req.source_file().person(), ") and name the people in targets[].tracks"));
  }
  absl::StatusOr<formats::KeypointClip> source =
      req.has_source_file() && !req.has_source()
          ? ClipFromFile(req.source_file(), "source_file", limits_, /*every_person=*/true)
          : ClipOrFile(req.has_source(), req.source(), req.has_source_file(), req.source_file(),
                       "source", "source_file", limits_);
  if (!source.ok()) return source.status();
  const std::string source_field = req.has_source_file() ? "source_file" : "source";
  *source = formats::AsScene(*std::move(source));  // a single-person source: a scene of one
  out.people = source->people;
  std::vector<std::vector<int>> target_tracks;
  for (const v1::SceneTarget& t : req.targets()) {
    target_tracks.emplace_back(t.tracks().begin(), t.tracks().end());
  }
  auto cast = CastScene(target_tracks, out.people, limits_.max_scene_people);
  if (!cast.ok()) return cast.status();
  out.left_out = std::move(cast->left_out);
  const bool everyone_onto_one = req.targets_size() == 1 && req.targets(0).tracks_size() == 0;
  // Every cast person cleaned; with one target for everyone, a person the cleaning refuses is
  // left out (with its reason) rather than failing the scene.
  for (const SceneRole& role : cast->roles) {
    formats::KeypointClip clip = std::move(source->everyone[role.track]);
    const std::string field = absl::StrCat(source_field, ": track ", role.track);
    absl::StatusOr<PreparedClip> prepared;
    if (absl::Status checked = CheckClip(clip, field, limits_); !checked.ok()) {
      prepared = checked;
    } else {
      prepared = engine_->Prepare(std::move(clip), *cleaning);
      if (!prepared.ok()) prepared = WithField(prepared.status(), field);
    }
    if (!prepared.ok()) {
      if (!everyone_onto_one) return prepared.status();
      out.left_out.push_back({role.track, std::string(prepared.status().message())});
      continue;
    }
    plan.people.push_back(
        {role.track, out.people[role.track].first_frame, *std::move(prepared), role.target});
  }
  if (plan.people.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("targets: nobody to retarget: ", out.left_out.front().reason));
  }
  std::sort(out.left_out.begin(), out.left_out.end(),
            [](const auto& a, const auto& b) { return a.track < b.track; });
  // The targets, each loaded or cleaned once.
  for (int i = 0; i < req.targets_size(); ++i) {
    const v1::SceneTarget& t = req.targets(i);
    const std::string field = absl::StrCat("targets[", i, "].");
    SceneTargetPlan target;
    if (t.target_case() == v1::SceneTarget::kActorId) {
      auto profile = actors_.LoadUsable(tenant, t.actor_id(), field + "actor_id",
                                        ActorReencoder(*engine_, call));
      if (!profile.ok()) return profile.status();
      if (std::string missing = MissingForMethod(*profile, plan.method); !missing.empty()) {
        return absl::FailedPreconditionError(absl::StrCat(
            field, "actor_id: actor \"", profile->id, "\" was created by an older server without ",
            missing, "; create it again (CreateActor with overwrite)"));
      }
      target.actor_id = profile->id;
      target.codes = std::move(profile->codes);
    } else {
      const bool file = t.target_case() == v1::SceneTarget::kTargetFile;
      auto clip = PrepareClip(!file, t.target_sequence(), file, t.target_file(),
                              field + "target_sequence", field + "target_file", *cleaning);
      if (!clip.ok()) return clip.status();
      target.clip = *std::move(clip);
    }
    plan.targets.push_back(std::move(target));
  }
  out.frames = source->frames;
  out.width = source->width;
  out.height = source->height;
  out.fps = source->fps;
  out.normalized_input = source->normalized_input;
  return out;
}

absl::Status RetargeterService::RetargetSceneImpl(const CallContext& call,
                                                  const std::string& tenant,
                                                  const v1::RetargetSceneRequest* req,
                                                  v1::RetargetSceneResponse* resp) {
  auto scene = PlanScene(*req, tenant, call);
  if (!scene.ok()) return scene.status();
  auto results = RunScene(*engine_, scene->plan, call);
  if (!results.ok()) return results.status();
  resp->set_model_version(engine_->model_version());
  resp->set_frames(static_cast<int32_t>(scene->frames));
  resp->set_width(scene->width);
  resp->set_height(scene->height);
  resp->set_fps(scene->fps);
  for (const formats::PersonSpan& p : scene->people) {
    v1::SceneTrack* t = resp->add_tracks();
    t->set_track(p.track);
    t->set_first_frame(static_cast<int32_t>(p.first_frame));
    t->set_last_frame(static_cast<int32_t>(p.last_frame));
    t->set_seen_frames(static_cast<int32_t>(p.seen_frames));
  }
  for (const ScenePersonResult& r : *results) {
    v1::ScenePerson* p = resp->add_people();
    p->set_track(r.track);
    p->set_first_frame(static_cast<int32_t>(r.first_frame));
    PosesToProto(r.decoded.frames, r.decoded.joints2d, scene->width, scene->height, scene->fps,
                 p->mutable_joints2d());
    Joints3dToProto(r.decoded.frames, r.decoded.joints3d, p->mutable_joints3d());
    if (!r.parts.empty()) {
      WholeBodyToProto(r.decoded.frames, r.decoded.joints2d, r.parts, scene->width, scene->height,
                       scene->fps, p->mutable_whole_body());
    }
    CleaningToProto(r.source_cleaning, p->mutable_source_cleaning());
    if (r.target_cleaning) CleaningToProto(*r.target_cleaning, p->mutable_target_cleaning());
    p->set_actor_id(r.actor_id);
  }
  for (const SceneCast::LeftOut& l : scene->left_out) {
    v1::LeftOutPerson* o = resp->add_left_out();
    o->set_track(l.track);
    o->set_reason(l.reason);
  }
  resp->set_method(MethodToProto(scene->plan.method));
  resp->set_source_normalized(scene->normalized_input);
  return absl::OkStatus();
}

absl::Status RetargeterService::RenderScene(const CallContext& call, const RenderRequestPlan& r,
                                            grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  const ScenePlanAndSource& scene = *r.scene;
  auto results = RunScene(*engine_, scene.plan, call);
  if (!results.ok()) return results.status();
  RenderJob job = JobOf(r);
  CleaningReport cleaning = scene.plan.people.front().source.cleaning;
  cleaning.filled_points = cleaning.outliers_dropped = cleaning.swaps_undone = 0;
  for (ScenePersonResult& p : *results) {
    cleaning.filled_points += p.source_cleaning.filled_points;
    cleaning.outliers_dropped += p.source_cleaning.outliers_dropped;
    cleaning.swaps_undone += p.source_cleaning.swaps_undone;
    job.scene.push_back(
        {p.first_frame, p.decoded.frames, std::move(p.decoded.joints2d), std::move(p.parts)});
  }
  v1::RenderViewResponse msg;
  msg.set_model_version(engine_->model_version());
  msg.set_total_frames(static_cast<int32_t>(r.frames));
  msg.set_width(r.out_w);
  msg.set_height(r.out_h);
  msg.set_fps(scene.fps);
  msg.set_format(r.format);
  msg.set_filled_points(static_cast<int32_t>(cleaning.filled_points));
  CleaningToProto(cleaning, msg.mutable_cleaning());
  msg.set_method(MethodToProto(scene.plan.method));
  return StreamRender(job, call, std::vector<double>(r.frames, 0.0), &msg, writer);
}

grpc::ServerUnaryReactor* RetargeterService::RetargetScene(grpc::CallbackServerContext* ctx,
                                                           const v1::RetargetSceneRequest* req,
                                                           v1::RetargetSceneResponse* resp) {
  return RunModelRpc(ctx, "RetargetScene", req, resp, &RetargeterService::RetargetSceneImpl);
}

}  // namespace transmomo::server
