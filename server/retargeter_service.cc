// transmomo.v1.Retargeter; see retargeter_service.h.
#include "server/retargeter_service.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <string>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "render/label_map.h"
#include "render/png.h"
#include "server/actor_id.h"
#include "server/proto_conversion.h"
#include "server/status_util.h"
#include "server/yaw_projection.h"

namespace transmomo::server {
namespace {

// The call's deadline (InfiniteFuture when the client set none).
absl::Time Deadline(const grpc::ServerContext* ctx) {
  const auto d = ctx->deadline();
  if (d >= std::chrono::system_clock::time_point::max() - std::chrono::hours(24 * 365)) {
    return absl::InfiniteFuture();
  }
  return absl::FromChrono(d);
}

// Prefixes a status message with the field it concerns, keeping the code.
absl::Status WithField(const absl::Status& s, absl::string_view field) {
  if (s.ok()) return s;
  return absl::Status(s.code(), absl::StrCat(field, ": ", s.message()));
}

// Logs the outcome of an RPC and converts its status.
grpc::Status Finish(const char* rpc, const absl::Status& s, absl::Time start) {
  const int64_t ms = absl::ToInt64Milliseconds(absl::Now() - start);
  if (s.ok()) {
    spdlog::debug("{} OK in {} ms", rpc, ms);
  } else {
    spdlog::info("{} failed in {} ms: {}", rpc, ms, s.ToString());
  }
  return ToGrpcStatus(s);
}

constexpr char kPageTokenPrefix[] = "after:";

std::string MakePageToken(const std::string& last_id) {
  return absl::WebSafeBase64Escape(absl::StrCat(kPageTokenPrefix, last_id));
}

absl::StatusOr<std::string> ParsePageToken(const std::string& token) {
  std::string raw;
  if (!absl::WebSafeBase64Unescape(token, &raw) || raw.rfind(kPageTokenPrefix, 0) != 0 ||
      !ValidateActorId(raw.substr(sizeof(kPageTokenPrefix) - 1)).ok()) {
    return absl::InvalidArgumentError("page_token: not a token returned by ListActors");
  }
  return raw.substr(sizeof(kPageTokenPrefix) - 1);
}

}  // namespace

RetargeterService::RetargeterService(const Engine* engine, ProfileStore* store,
                                     RequestLimits limits)
    : engine_(engine), store_(store), limits_(limits) {}

grpc::Status RetargeterService::Encode(grpc::ServerContext* ctx, const v1::EncodeRequest* req,
                                       v1::EncodeResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    if (!req->has_sequence()) return absl::InvalidArgumentError("sequence: required");
    auto clip = ClipFromProto(req->sequence(), "sequence", limits_);
    if (!clip.ok()) return clip.status();
    if (auto s = ValidateSmoothing(req->smoothing_sigma(), "smoothing_sigma", limits_); !s.ok()) {
      return s;
    }
    auto prepared = engine_->Prepare(*clip, req->smoothing_sigma());
    if (!prepared.ok()) return WithField(prepared.status(), "sequence");
    auto codes = engine_->Encode(*prepared, /*structure_only=*/false, Deadline(ctx));
    if (!codes.ok()) return codes.status();
    resp->set_model_version(engine_->model_version());
    CodesToProto(*codes, resp->mutable_codes());
    resp->set_filled_points(static_cast<int32_t>(prepared->filled_points));
    return absl::OkStatus();
  };
  return Finish("Encode", run(), start);
}

grpc::Status RetargeterService::Decode(grpc::ServerContext* ctx, const v1::DecodeRequest* req,
                                       v1::DecodeResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto codes = DecodeCodesFromProto(*req, limits_);
    if (!codes.ok()) return codes.status();
    auto decoded = engine_->Decode(*codes, req->yaw(), Deadline(ctx));
    if (!decoded.ok()) return decoded.status();
    resp->set_model_version(engine_->model_version());
    PosesToProto(decoded->frames, decoded->joints2d, codes->width, codes->height, codes->fps,
                 resp->mutable_joints2d());
    Joints3dToProto(decoded->frames, decoded->joints3d, resp->mutable_joints3d());
    return absl::OkStatus();
  };
  return Finish("Decode", run(), start);
}

absl::StatusOr<ActorProfile> RetargeterService::LoadUsableActor(const std::string& id,
                                                                const std::string& field) {
  if (auto s = ValidateActorId(id, field); !s.ok()) return s;
  auto profile = store_->Get(id);
  if (!profile.ok()) return WithField(profile.status(), field);
  if (profile->model_version != engine_->model_version()) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, ": actor \"", id, "\" was made by model version \"", profile->model_version,
        "\" but this server runs \"", engine_->model_version(),
        "\"; its codes cannot be used: re-create it with CreateActor (overwrite = true)"));
  }
  return profile;
}

absl::StatusOr<RetargeterService::RetargetResult> RetargeterService::DoRetarget(
    const v1::RetargetRequest& req, const std::string& prefix, absl::Time deadline) {
  if (!req.has_source())
    return absl::InvalidArgumentError(absl::StrCat(prefix, "source: required"));
  auto source = ClipFromProto(req.source(), prefix + "source", limits_);
  if (!source.ok()) return source.status();
  if (auto s = ValidateSmoothing(req.smoothing_sigma(), prefix + "smoothing_sigma", limits_);
      !s.ok()) {
    return s;
  }
  if (auto s = ValidateYaw(req.yaw(), prefix + "yaw"); !s.ok()) return s;
  const v1::ViewMode mode =
      req.view() == v1::VIEW_MODE_UNSPECIFIED ? v1::VIEW_MODE_TARGET : req.view();
  if (!v1::ViewMode_IsValid(mode)) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "view: unknown value ", req.view()));
  }
  if (mode != v1::VIEW_MODE_YAW && req.yaw() != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "yaw: only used with view = VIEW_MODE_YAW (got ", v1::ViewMode_Name(mode), ")"));
  }

  RetargetResult result;
  Codes target;
  switch (req.target_case()) {
    case v1::RetargetRequest::kActorId: {
      auto profile = LoadUsableActor(req.actor_id(), prefix + "actor_id");
      if (!profile.ok()) return profile.status();
      target = ProfileCodes(*profile);
      break;
    }
    case v1::RetargetRequest::kTargetSequence: {
      auto clip = ClipFromProto(req.target_sequence(), prefix + "target_sequence", limits_);
      if (!clip.ok()) return clip.status();
      auto prepared = engine_->Prepare(*clip, req.smoothing_sigma());
      if (!prepared.ok()) return WithField(prepared.status(), prefix + "target_sequence");
      auto codes = engine_->Encode(*prepared, /*structure_only=*/true, deadline);
      if (!codes.ok()) return codes.status();
      target = *std::move(codes);
      result.target_filled = prepared->filled_points;
      break;
    }
    default:
      return absl::InvalidArgumentError(
          absl::StrCat(prefix, "target: set actor_id or target_sequence"));
  }
  auto prepared = engine_->Prepare(*source, req.smoothing_sigma());
  if (!prepared.ok()) return WithField(prepared.status(), prefix + "source");
  const double yaw = mode == v1::VIEW_MODE_YAW ? req.yaw() : 0.0;
  const ViewChoice view = mode == v1::VIEW_MODE_TARGET ? ViewChoice::kTarget : ViewChoice::kSource;
  auto decoded = engine_->Retarget(*prepared, target, view, yaw, deadline);
  if (!decoded.ok()) return decoded.status();
  result.decoded = *std::move(decoded);
  result.width = target.width;
  result.height = target.height;
  result.fps = source->fps;
  result.yaw = yaw;
  result.start_x = target.placement.start_x;
  result.source_filled = prepared->filled_points;
  return result;
}

grpc::Status RetargeterService::Retarget(grpc::ServerContext* ctx, const v1::RetargetRequest* req,
                                         v1::RetargetResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto r = DoRetarget(*req, "", Deadline(ctx));
    if (!r.ok()) return r.status();
    resp->set_model_version(engine_->model_version());
    PosesToProto(r->decoded.frames, r->decoded.joints2d, r->width, r->height, r->fps,
                 resp->mutable_joints2d());
    Joints3dToProto(r->decoded.frames, r->decoded.joints3d, resp->mutable_joints3d());
    resp->set_source_filled_points(static_cast<int32_t>(r->source_filled));
    resp->set_target_filled_points(static_cast<int32_t>(r->target_filled));
    return absl::OkStatus();
  };
  return Finish("Retarget", run(), start);
}

absl::Status RetargeterService::RenderViewImpl(grpc::ServerContext* ctx,
                                               const v1::RenderViewRequest& req,
                                               grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  const absl::Time deadline = Deadline(ctx);
  for (int i = 0; i < req.yaws_size(); ++i) {
    if (auto s = ValidateYaw(req.yaws(i), absl::StrCat("yaws[", i, "]")); !s.ok()) return s;
  }
  const std::vector<double> yaws(req.yaws().begin(), req.yaws().end());
  const v1::LabelFormat format =
      req.format() == v1::LABEL_FORMAT_UNSPECIFIED ? v1::LABEL_FORMAT_EDN : req.format();
  if (format != v1::LABEL_FORMAT_EDN && format != v1::LABEL_FORMAT_CLASS_INDEX) {
    return absl::InvalidArgumentError(absl::StrCat("format: unknown value ", req.format()));
  }

  // The poses to draw: [frames, 15, 2] in a width x height frame.
  int64_t frames = 0;
  std::vector<float> poses, joints3d;
  int frame_w = 0, frame_h = 0;
  double fps = 0, base_yaw = 0;
  float yaw_axis_x = 0;
  int64_t filled = 0;
  switch (req.input_case()) {
    case v1::RenderViewRequest::kSequence: {
      auto clip = ClipFromProto(req.sequence(), "sequence", limits_);
      if (!clip.ok()) return clip.status();
      auto prepared = engine_->Prepare(*clip, 0);
      if (!prepared.ok()) return WithField(prepared.status(), "sequence");
      frames = prepared->frames;
      frame_w = prepared->width, frame_h = prepared->height, fps = prepared->fps;
      filled = prepared->filled_points;
      if (yaws.empty()) {
        poses = prepared->xy;
      } else {
        auto codes = engine_->Encode(*prepared, /*structure_only=*/false, deadline);
        if (!codes.ok()) return codes.status();
        auto decoded = engine_->Decode(*codes, 0, deadline);
        if (!decoded.ok()) return decoded.status();
        joints3d = std::move(decoded->joints3d);
        yaw_axis_x = codes->placement.start_x;
      }
      break;
    }
    case v1::RenderViewRequest::kRetarget: {
      auto r = DoRetarget(req.retarget(), "retarget.", deadline);
      if (!r.ok()) return r.status();
      frames = r->decoded.frames;
      frame_w = r->width, frame_h = r->height, fps = r->fps;
      filled = r->source_filled;
      base_yaw = r->yaw;
      yaw_axis_x = r->start_x;
      if (yaws.empty()) {
        poses = std::move(r->decoded.joints2d);
      } else {
        joints3d = std::move(r->decoded.joints3d);
      }
      break;
    }
    default:
      return absl::InvalidArgumentError("input: set sequence or retarget");
  }
  if (static_cast<int64_t>(yaws.size()) > frames) {
    return absl::InvalidArgumentError(absl::StrCat("yaws: ", yaws.size(), " yaws for ", frames,
                                                   " frames (at most one per frame)"));
  }
  const int out_w = req.width() == 0 ? frame_w : req.width();
  const int out_h = req.height() == 0 ? frame_h : req.height();
  for (auto [name, v, given] :
       {std::tuple{"width", out_w, req.width()}, std::tuple{"height", out_h, req.height()}}) {
    if (v < limits_.min_render_size || v > limits_.max_render_size) {
      return absl::InvalidArgumentError(absl::StrCat(
          name, ": ", given == 0 ? "0 means the frame size, " : "", v, " pixels is outside [",
          limits_.min_render_size, ", ", limits_.max_render_size, "]"));
    }
  }
  std::vector<double> frame_yaws(frames, base_yaw);
  if (!yaws.empty()) {
    for (int64_t t = 0; t < frames; ++t) frame_yaws[t] = base_yaw + TurntableYaw(yaws, t, frames);
    poses = ProjectAtYaws(joints3d, frames, yaw_axis_x, frame_yaws);
  }

  const render::Canvas canvas = render::CanvasFor(frame_w, frame_h, out_w, out_h);
  v1::RenderViewResponse msg;
  msg.set_model_version(engine_->model_version());
  msg.set_total_frames(static_cast<int32_t>(frames));
  msg.set_width(out_w);
  msg.set_height(out_h);
  msg.set_fps(fps);
  msg.set_format(format);
  msg.set_filled_points(static_cast<int32_t>(filled));
  for (int64_t t = 0; t < frames; ++t) {
    if (ctx->IsCancelled()) {
      counters_.renders_cancelled.fetch_add(1);
      return absl::CancelledError(
          absl::StrCat("cancelled by the client after ", t, " of ", frames, " frames"));
    }
    if (absl::Now() > deadline) {
      return absl::DeadlineExceededError(
          absl::StrCat("deadline passed after ", t, " of ", frames, " frames"));
    }
    const float* pose = &poses[t * kJoints * 2];
    const cv::Mat image = format == v1::LABEL_FORMAT_CLASS_INDEX
                              ? render::RenderClassIndexMap(pose, canvas)
                              : render::RenderEdnLabelMap(pose, canvas);
    auto png = render::EncodePng(image);
    if (!png.ok()) return png.status();
    msg.set_frame_index(static_cast<int32_t>(t));
    msg.set_yaw(frame_yaws[t]);
    *msg.mutable_png() = *std::move(png);
    // Blocks while the client's flow-control window is full: one frame in flight at a time.
    if (!writer->Write(msg)) {
      counters_.renders_cancelled.fetch_add(1);
      return absl::CancelledError(
          absl::StrCat("the client went away after ", t, " of ", frames, " frames"));
    }
    counters_.frames_streamed.fetch_add(1);
  }
  counters_.renders_finished.fetch_add(1);
  return absl::OkStatus();
}

grpc::Status RetargeterService::RenderView(grpc::ServerContext* ctx,
                                           const v1::RenderViewRequest* req,
                                           grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  const absl::Time start = absl::Now();
  return Finish("RenderView", RenderViewImpl(ctx, *req, writer), start);
}

grpc::Status RetargeterService::CreateActor(grpc::ServerContext* ctx,
                                            const v1::CreateActorRequest* req,
                                            v1::CreateActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    if (!req->has_sequence()) return absl::InvalidArgumentError("sequence: required");
    auto clip = ClipFromProto(req->sequence(), "sequence", limits_);
    if (!clip.ok()) return clip.status();
    if (auto s = ValidateSmoothing(req->smoothing_sigma(), "smoothing_sigma", limits_); !s.ok()) {
      return s;
    }
    auto prepared = engine_->Prepare(*clip, req->smoothing_sigma());
    if (!prepared.ok()) return WithField(prepared.status(), "sequence");
    auto codes = engine_->Encode(*prepared, /*structure_only=*/true, Deadline(ctx));
    if (!codes.ok()) return codes.status();
    ActorProfile p;
    p.id = req->actor_id();
    p.body = codes->body;
    p.view = codes->view;
    p.placement = codes->placement;
    p.width = codes->width;
    p.height = codes->height;
    p.fps = codes->fps;
    p.frames = prepared->frames;
    p.created_unix_ms = absl::ToUnixMillis(absl::Now());
    p.model_version = engine_->model_version();
    bool replaced = false;
    if (auto s = store_->Put(p, req->overwrite(), &replaced); !s.ok()) {
      return WithField(s, "actor_id");
    }
    resp->set_model_version(engine_->model_version());
    ProfileToProto(p, resp->mutable_profile());
    resp->set_filled_points(static_cast<int32_t>(prepared->filled_points));
    resp->set_replaced(replaced);
    return absl::OkStatus();
  };
  return Finish("CreateActor", run(), start);
}

grpc::Status RetargeterService::GetActor(grpc::ServerContext* ctx, const v1::GetActorRequest* req,
                                         v1::GetActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    auto p = store_->Get(req->actor_id());
    if (!p.ok()) return WithField(p.status(), "actor_id");
    resp->set_model_version(engine_->model_version());
    ProfileToProto(*p, resp->mutable_profile());
    return absl::OkStatus();
  };
  return Finish("GetActor", run(), start);
}

grpc::Status RetargeterService::ListActors(grpc::ServerContext* ctx,
                                           const v1::ListActorsRequest* req,
                                           v1::ListActorsResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    if (req->page_size() < 0 || req->page_size() > limits_.max_page_size) {
      return absl::InvalidArgumentError(absl::StrCat(
          "page_size: must be in [0, ", limits_.max_page_size, "], got ", req->page_size()));
    }
    const int size = req->page_size() == 0 ? limits_.default_page_size : req->page_size();
    std::string after;
    if (!req->page_token().empty()) {
      auto parsed = ParsePageToken(req->page_token());
      if (!parsed.ok()) return parsed.status();
      after = *parsed;
    }
    // One extra row tells whether another page follows.
    auto rows = store_->List(after, size + 1);
    if (!rows.ok()) return rows.status();
    const bool more = static_cast<int>(rows->size()) > size;
    if (more) rows->resize(size);
    resp->set_model_version(engine_->model_version());
    for (const auto& p : *rows) ProfileToProto(p, resp->add_actors());
    if (more) resp->set_next_page_token(MakePageToken(rows->back().id));
    return absl::OkStatus();
  };
  return Finish("ListActors", run(), start);
}

grpc::Status RetargeterService::DeleteActor(grpc::ServerContext* ctx,
                                            const v1::DeleteActorRequest* req,
                                            v1::DeleteActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    if (auto s = store_->Delete(req->actor_id()); !s.ok()) return WithField(s, "actor_id");
    resp->set_model_version(engine_->model_version());
    return absl::OkStatus();
  };
  return Finish("DeleteActor", run(), start);
}

}  // namespace transmomo::server
