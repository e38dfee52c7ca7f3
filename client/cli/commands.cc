// The CLI subcommands; see commands.h.
#include "client/cli/commands.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/proto_json.h"
#include "client/cli/scene_request.h"
#include "client/cli/sequence_output.h"
#include "client/lib/retargeter_client.h"
#include "formats/transmomo_json.h"

namespace transmomo::client {
namespace {

constexpr char kRetargetUsage[] =
    "transmomo retarget SOURCE_CLIP (--actor ID | --target CLIP) [--method "
    "auto|lifted3d|decoder|lifted] --out OUT.json|.pose.json|.npy|.mp4|DIR\n"
    "       transmomo retarget SCENE_FILE --scene (--actor ID | --target CLIP | --targets "
    "[TRACK=]CLIP|actor:ID,...) --out OUT.json|.pose.json|.mp4|DIR";

// Writes JSON to --out, or stdout without it; indented when `pretty` (small summaries).
int Emit(const OutputOptions& o, const nlohmann::json& j, bool pretty = false) {
  const std::string text = pretty ? j.dump(2) : j.dump();
  if (o.path.empty() || o.path == "-") {
    std::cout << text << "\n";
    return 0;
  }
  if (auto s = WriteTextFile(o.path, text + "\n"); !s.ok()) return Fail(s);
  if (!o.quiet) std::cerr << "wrote " << o.path << "\n";
  return 0;
}

nlohmann::json PosesJson(const formats::KeypointClip& clip, const v1::Sequence3d& joints3d,
                         const std::string& model_version) {
  nlohmann::json j = formats::TransmomoJson(clip, 3);
  j["model_version"] = model_version;
  j["joints3d"] = Sequence3dToJson(joints3d);
  return j;
}

}  // namespace

int64_t RenderDeadlineMs(absl::Duration call_deadline, int64_t render_deadline_ms, int64_t frames) {
  if (render_deadline_ms > 0) return render_deadline_ms;
  return absl::ToInt64Milliseconds(call_deadline) +
         kRenderMsPerFrame * std::max<int64_t>(frames, 0);
}

int RunHealth(const HealthCommand& o, const std::vector<std::string>& args) {
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  auto status = client->Health(args.empty() ? "" : args[0]);
  if (!status.ok()) return Fail(status.status());
  std::cout << grpc::health::v1::HealthCheckResponse::ServingStatus_Name(*status) << "\n";
  return *status == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}

int RunEncode(const EncodeCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1) return Usage("transmomo encode CLIP [--out CODES.json]");
  v1::EncodeRequest req;
  auto seq = LoadSequence(o.input, args[0]);
  if (!seq.ok()) return Fail(seq.status());
  *req.mutable_sequence() = *std::move(seq);
  if (auto s = SetCleaning(o.cleaning, &req); !s.ok()) return Usage(std::string(s.message()));
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  auto resp = client->Encode(req);
  if (!resp.ok()) return Fail(resp.status());
  nlohmann::json j = CodesToJson(resp->codes());
  j["model_version"] = resp->model_version();
  j["filled_points"] = resp->filled_points();
  j["cleaning"] = CleaningJson(resp->cleaning());
  return Emit(o.output, j);
}

int RunDecode(const DecodeCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1)
    return Usage("transmomo decode CODES.json [--yaw RAD] [--out OUT.json|.npy|.mp4|DIR]");
  auto j = ReadJsonFile(args[0]);
  if (!j.ok()) return Fail(j.status());
  auto codes = CodesFromJson(*j, args[0]);
  if (!codes.ok()) return Fail(codes.status());
  v1::DecodeRequest req;
  *req.mutable_codes() = *std::move(codes);
  req.set_yaw(o.yaw);
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  auto resp = client->Decode(req);
  if (!resp.ok()) return Fail(resp.status());
  const absl::Status written = WriteSequenceOutput(
      o.output, KeypointClipFromProto(resp->joints2d()),
      PosesJson(KeypointClipFromProto(resp->joints2d()), resp->joints3d(), resp->model_version()));
  return written.ok() ? 0 : Fail(written);
}

// retarget --scene: RetargetScene, everyone written (scene_request.h).
int RunRetargetScene(const RetargetCommand& o, const std::string& source) {
  auto kind = OutputKindFor(o.output.path);
  if (!kind.ok()) return Fail(kind.status());
  if (*kind == OutputKind::kNpy) {
    return Usage(
        "a .npy holds one person; write a scene to OUT.json, OUT.pose.json, an OpenPose "
        "folder (DIR) or a video");
  }
  auto req = BuildSceneRequest(o.retarget, source);
  if (!req.ok()) return Fail(req.status());
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  auto resp = client->RetargetScene(*req);
  if (!resp.ok()) return Fail(resp.status());
  if (!o.output.quiet) {
    for (const v1::LeftOutPerson& l : resp->left_out()) {
      std::cerr << "transmomo: left out track " << l.track() << ": " << l.reason() << "\n";
    }
  }
  const absl::Status written =
      WriteSequenceOutput(o.output, SceneClip(*resp, resp->source_normalized()), SceneJson(*resp));
  return written.ok() ? 0 : Fail(written);
}

int RunRetarget(const RetargetCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1) return Usage(kRetargetUsage);
  if (o.retarget.scene) return RunRetargetScene(o, args[0]);
  if (!o.retarget.targets.empty()) return Usage("--targets is for a scene: add --scene");
  bool normalized = false;
  auto retargeted = RetargetAsFlagsSay(o.connection, o.retarget, args[0], &normalized);
  if (!retargeted.ok()) return Fail(retargeted.status());
  const v1::RetargetResponse* resp = &retargeted->response;
  // The whole body (BODY_25 with hands and face) when the source had parts beyond our joints,
  // normalized to the target's canvas in a POSE_KEYPOINT file when the source's was.
  formats::KeypointClip result =
      KeypointClipFromProto(resp->has_whole_body() ? resp->whole_body() : resp->joints2d());
  result.normalized_input = normalized;
  nlohmann::json j = PosesJson(result, resp->joints3d(), resp->model_version());
  j["method"] = MethodName(resp->method());
  j["source_filled_points"] = resp->source_filled_points();
  j["target_filled_points"] = resp->target_filled_points();
  j["source_cleaning"] = CleaningJson(resp->source_cleaning());
  if (resp->has_target_cleaning()) j["target_cleaning"] = CleaningJson(resp->target_cleaning());
  const absl::Status written = WriteSequenceOutput(o.output, result, j);
  return written.ok() ? 0 : Fail(written);
}

int RunRender(const RenderCommand& o, const std::vector<std::string>& args) {
  const OutputOptions& out = o.output;
  const RetargetOptions& retarget = o.retarget;
  if (args.size() != 1 || out.path.empty()) {
    return Usage(
        "transmomo render CLIP [--actor ID | --target CLIP [--method "
        "auto|lifted3d|decoder|lifted]] --out DIR "
        "[--width W --height H --format edn|class|openpose --yaws A,B,...]\n"
        "       transmomo render SCENE_FILE --scene (--actor ID | --target CLIP | --targets "
        "LIST) --out DIR [--width W --height H --format edn|class|openpose]");
  }
  v1::RenderViewRequest req;
  int64_t scene_frames = 0;  // a scene's length, for the render's deadline
  if (retarget.scene) {
    auto scene = BuildSceneRequest(retarget, args[0]);
    if (!scene.ok()) return Fail(scene.status());
    *req.mutable_scene() = *std::move(scene);
    auto clip = LoadSceneFile(retarget.input, args[0]);
    if (!clip.ok()) return Fail(clip.status());
    scene_frames = clip->frames;
  } else if (!retarget.targets.empty()) {
    return Usage("--targets is for a scene: add --scene");
  } else if (retarget.actor.empty() && retarget.target.empty()) {
    if (retarget.method != "auto") {
      return Usage("--method is for a retarget (--actor or --target)");
    }
    auto seq = LoadSequence(retarget.input, args[0]);
    if (!seq.ok()) return Fail(seq.status());
    *req.mutable_sequence() = *std::move(seq);
    if (auto s = SetCleaning(retarget.cleaning, &req); !s.ok()) {
      return Usage(std::string(s.message()));
    }
  } else {
    auto r = BuildRetarget(retarget, args[0]);
    if (!r.ok()) return Fail(r.status());
    *req.mutable_retarget() = *std::move(r);
  }
  req.set_width(o.render.width);
  req.set_height(o.render.height);
  for (double y : o.render.yaws) req.add_yaws(y);
  if (o.render.format == "edn") {
    req.set_format(v1::LABEL_FORMAT_EDN);
  } else if (o.render.format == "class") {
    req.set_format(v1::LABEL_FORMAT_CLASS_INDEX);
  } else if (o.render.format == "openpose") {
    req.set_format(v1::LABEL_FORMAT_OPENPOSE);
  } else {
    return Usage("--format must be edn, class or openpose");
  }
  // A render streams every frame: its deadline grows with the video's length.
  const int64_t frames = req.has_sequence()   ? req.sequence().frames()
                         : req.has_retarget() ? req.retarget().source().frames()
                                              : scene_frames;
  const int64_t deadline_ms = RenderDeadlineMs(o.connection.deadline, o.render.deadline_ms, frames);
  std::error_code ec;
  std::filesystem::create_directories(out.path, ec);
  if (ec) {
    return Fail(
        absl::UnavailableError(absl::StrCat("cannot create ", out.path, ": ", ec.message())));
  }

  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  int64_t written = 0;
  std::string model_version;
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto write_frame = [&](const v1::RenderViewResponse& msg) -> absl::Status {
    if (req.has_retarget() && written == 0) {
      if (auto s = CheckMethodUsed(req.retarget(), msg.method()); !s.ok()) return s;
    }
    const std::string path =
        (std::filesystem::path(out.path) / absl::StrFormat("%06d.png", msg.frame_index())).string();
    if (auto s = WriteTextFile(path, msg.png()); !s.ok()) return s;
    ++written;
    model_version = msg.model_version();
    if (!out.quiet) {  // a live counter on a terminal, a line per 10% otherwise
      const int64_t total = std::max(1, msg.total_frames());
      if (tty) {
        std::cerr << "\rrender: " << written << "/" << total << " frames" << std::flush;
      } else if (written * 10 / total != (written - 1) * 10 / total || written == total) {
        std::cerr << "render: " << written << "/" << total << " frames\n";
      }
    }
    return absl::OkStatus();
  };
  const absl::Status streamed =
      client->RenderView(req, absl::Milliseconds(deadline_ms), write_frame);
  if (!out.quiet && tty && written > 0) std::cerr << "\n";
  if (!streamed.ok()) return Fail(streamed);
  if (!out.quiet) {
    std::cerr << "wrote " << written << " frames to " << out.path << " (model " << model_version
              << ")\n";
  }
  return 0;
}

int RunActor(const ActorCommand& o, const std::vector<std::string>& args) {
  const std::string usage =
      "transmomo actor create ID CLIP [--overwrite] | get ID | list [--page_size N] | delete ID";
  if (args.empty()) return Usage(usage);
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  const std::string& verb = args[0];
  if (verb == "create" && args.size() == 3) {
    v1::CreateActorRequest req;
    req.set_actor_id(args[1]);
    auto seq = LoadSequence(o.input, args[2]);
    if (!seq.ok()) return Fail(seq.status());
    *req.mutable_sequence() = *std::move(seq);
    req.set_overwrite(o.output.overwrite);
    if (auto s = SetCleaning(o.cleaning, &req); !s.ok()) return Usage(std::string(s.message()));
    auto resp = client->CreateActor(req);
    if (!resp.ok()) return Fail(resp.status());
    nlohmann::json j = ProfileSummaryJson(resp->profile());
    j["filled_points"] = resp->filled_points();
    j["cleaning"] = CleaningJson(resp->cleaning());
    j["replaced"] = resp->replaced();
    return Emit(o.output, j, /*pretty=*/true);
  }
  if (verb == "get" && args.size() == 2) {
    auto resp = client->GetActor(args[1]);
    if (!resp.ok()) return Fail(resp.status());
    return Emit(o.output, ProfileSummaryJson(resp->profile()), /*pretty=*/true);
  }
  if (verb == "list" && args.size() == 1) {
    auto actors = client->ListAllActors(o.page_size);
    if (!actors.ok()) return Fail(actors.status());
    nlohmann::json all = nlohmann::json::array();
    for (const auto& p : *actors) all.push_back(ProfileSummaryJson(p));
    return Emit(o.output, all, /*pretty=*/true);
  }
  if (verb == "delete" && args.size() == 2) {
    if (auto resp = client->DeleteActor(args[1]); !resp.ok()) return Fail(resp.status());
    if (!o.output.quiet) std::cerr << "deleted " << args[1] << "\n";
    return 0;
  }
  return Usage(usage);
}

}  // namespace transmomo::client
