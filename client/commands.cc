// The CLI subcommands; see commands.h.
#include "client/commands.h"

#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/clip_io.h"
#include "client/command_support.h"
#include "client/proto_json.h"
#include "client/sequence_output.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::client {
namespace {

// Writes JSON to --out, or stdout without it; indented when `pretty` (small summaries).
int Emit(const CliOptions& o, const nlohmann::json& j, bool pretty = false) {
  const std::string text = pretty ? j.dump(2) : j.dump();
  if (o.out.empty() || o.out == "-") {
    std::cout << text << "\n";
    return 0;
  }
  if (auto s = WriteTextFile(o.out, text + "\n"); !s.ok()) return Fail(s);
  if (!o.quiet) std::cerr << "wrote " << o.out << "\n";
  return 0;
}

nlohmann::json PosesJson(const v1::KeypointSequence& seq, const v1::Sequence3d& joints3d,
                         const std::string& model_version) {
  nlohmann::json j = ClipToJson(ClipFileFromProto(seq), 3);
  j["model_version"] = model_version;
  j["joints3d"] = Sequence3dToJson(joints3d);
  return j;
}

}  // namespace

int64_t RenderDeadlineMs(const CliOptions& o, int64_t frames) {
  if (o.render_deadline_ms > 0) return o.render_deadline_ms;
  return o.deadline_ms + kRenderMsPerFrame * std::max<int64_t>(frames, 0);
}

int RunHealth(const CliOptions& o, const std::vector<std::string>& args) {
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = grpc::health::v1::Health::NewStub(*channel);
  grpc::ClientContext ctx;
  SetDeadline(o, &ctx);
  grpc::health::v1::HealthCheckRequest req;
  if (!args.empty()) req.set_service(args[0]);
  grpc::health::v1::HealthCheckResponse resp;
  const grpc::Status s = stub->Check(&ctx, req, &resp);
  if (!s.ok()) return Fail(s);
  std::cout << grpc::health::v1::HealthCheckResponse::ServingStatus_Name(resp.status()) << "\n";
  return resp.status() == grpc::health::v1::HealthCheckResponse::SERVING ? 0 : 1;
}

int RunEncode(const CliOptions& o, const std::vector<std::string>& args) {
  if (args.size() != 1) return Usage("transmomo encode CLIP [--out CODES.json]");
  v1::EncodeRequest req;
  auto seq = LoadSequence(o, args[0]);
  if (!seq.ok()) return Fail(seq.status());
  *req.mutable_sequence() = *std::move(seq);
  req.set_smoothing_sigma(o.smoothing_sigma);
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  grpc::ClientContext ctx;
  SetDeadline(o, &ctx);
  v1::EncodeResponse resp;
  if (auto s = stub->Encode(&ctx, req, &resp); !s.ok()) return Fail(s);
  nlohmann::json j = CodesToJson(resp.codes());
  j["model_version"] = resp.model_version();
  j["filled_points"] = resp.filled_points();
  return Emit(o, j);
}

int RunDecode(const CliOptions& o, const std::vector<std::string>& args) {
  if (args.size() != 1)
    return Usage("transmomo decode CODES.json [--yaw RAD] [--out OUT.json|.npy|.mp4|DIR]");
  auto j = ReadJsonFile(args[0]);
  if (!j.ok()) return Fail(j.status());
  auto codes = CodesFromJson(*j, args[0]);
  if (!codes.ok()) return Fail(codes.status());
  v1::DecodeRequest req;
  *req.mutable_codes() = *std::move(codes);
  req.set_yaw(o.yaw);
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  grpc::ClientContext ctx;
  SetDeadline(o, &ctx);
  v1::DecodeResponse resp;
  if (auto s = stub->Decode(&ctx, req, &resp); !s.ok()) return Fail(s);
  const absl::Status written =
      WriteSequenceOutput(o, ClipFileFromProto(resp.joints2d()),
                          PosesJson(resp.joints2d(), resp.joints3d(), resp.model_version()));
  return written.ok() ? 0 : Fail(written);
}

int RunRetarget(const CliOptions& o, const std::vector<std::string>& args) {
  if (args.size() != 1) {
    return Usage(
        "transmomo retarget SOURCE_CLIP (--actor ID | --target CLIP) [--method "
        "auto|lifted3d|decoder|lifted] "
        "--out OUT.json|.npy|.mp4|DIR");
  }
  auto req = BuildRetarget(o, args[0]);
  if (!req.ok()) return Fail(req.status());
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  grpc::ClientContext ctx;
  SetDeadline(o, &ctx);
  v1::RetargetResponse resp;
  if (auto s = stub->Retarget(&ctx, *req, &resp); !s.ok()) return Fail(s);
  if (auto s = CheckMethodUsed(*req, resp.method()); !s.ok()) return Fail(s);
  nlohmann::json j = PosesJson(resp.joints2d(), resp.joints3d(), resp.model_version());
  j["method"] = MethodName(resp.method());
  j["source_filled_points"] = resp.source_filled_points();
  j["target_filled_points"] = resp.target_filled_points();
  const absl::Status written = WriteSequenceOutput(o, ClipFileFromProto(resp.joints2d()), j);
  return written.ok() ? 0 : Fail(written);
}

int RunRender(const CliOptions& o, const std::vector<std::string>& args) {
  if (args.size() != 1 || o.out.empty()) {
    return Usage(
        "transmomo render CLIP [--actor ID | --target CLIP [--method "
        "auto|lifted3d|decoder|lifted]] --out DIR "
        "[--width W --height H --format edn|class --yaws A,B,...]");
  }
  v1::RenderViewRequest req;
  if (o.actor.empty() && o.target.empty()) {
    if (o.method != "auto") return Usage("--method is for a retarget (--actor or --target)");
    auto seq = LoadSequence(o, args[0]);
    if (!seq.ok()) return Fail(seq.status());
    *req.mutable_sequence() = *std::move(seq);
  } else {
    auto r = BuildRetarget(o, args[0]);
    if (!r.ok()) return Fail(r.status());
    *req.mutable_retarget() = *std::move(r);
  }
  req.set_width(o.width);
  req.set_height(o.height);
  for (double y : o.yaws) req.add_yaws(y);
  if (o.format == "edn") {
    req.set_format(v1::LABEL_FORMAT_EDN);
  } else if (o.format == "class") {
    req.set_format(v1::LABEL_FORMAT_CLASS_INDEX);
  } else {
    return Usage("--format must be edn or class");
  }
  // A render streams every frame: its deadline grows with the video's length.
  const int64_t frames =
      req.has_sequence() ? req.sequence().frames() : req.retarget().source().frames();
  const int64_t deadline_ms = RenderDeadlineMs(o, frames);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec)
    return Fail(absl::UnavailableError(absl::StrCat("cannot create ", o.out, ": ", ec.message())));

  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  grpc::ClientContext ctx;
  SetDeadline(deadline_ms, &ctx);
  auto reader = stub->RenderView(&ctx, req);
  v1::RenderViewResponse msg;
  int64_t written = 0;
  const bool tty = isatty(STDERR_FILENO) != 0;
  while (reader->Read(&msg)) {
    if (req.has_retarget() && written == 0) {
      if (auto s = CheckMethodUsed(req.retarget(), msg.method()); !s.ok()) {
        ctx.TryCancel();
        reader->Finish();
        return Fail(s);
      }
    }
    const std::string path =
        (std::filesystem::path(o.out) / absl::StrFormat("%06d.png", msg.frame_index())).string();
    if (auto s = WriteTextFile(path, msg.png()); !s.ok()) {
      ctx.TryCancel();
      reader->Finish();
      return Fail(s);
    }
    ++written;
    if (!o.quiet) {  // a live counter on a terminal, a line per 10% otherwise
      const int64_t total = std::max(1, msg.total_frames());
      if (tty) {
        std::cerr << "\rrender: " << written << "/" << total << " frames" << std::flush;
      } else if (written * 10 / total != (written - 1) * 10 / total || written == total) {
        std::cerr << "render: " << written << "/" << total << " frames\n";
      }
    }
  }
  if (!o.quiet && tty && written > 0) std::cerr << "\n";
  if (auto s = reader->Finish(); !s.ok()) return Fail(s);
  if (!o.quiet) {
    std::cerr << "wrote " << written << " frames to " << o.out << " (model " << msg.model_version()
              << ")\n";
  }
  return 0;
}

int RunActor(const CliOptions& o, const std::vector<std::string>& args) {
  const std::string usage =
      "transmomo actor create ID CLIP [--overwrite] | get ID | list [--page_size N] | delete ID";
  if (args.empty()) return Usage(usage);
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  const std::string& verb = args[0];
  if (verb == "create" && args.size() == 3) {
    v1::CreateActorRequest req;
    req.set_actor_id(args[1]);
    auto seq = LoadSequence(o, args[2]);
    if (!seq.ok()) return Fail(seq.status());
    *req.mutable_sequence() = *std::move(seq);
    req.set_overwrite(o.overwrite);
    req.set_smoothing_sigma(o.smoothing_sigma);
    grpc::ClientContext ctx;
    SetDeadline(o, &ctx);
    v1::CreateActorResponse resp;
    if (auto s = stub->CreateActor(&ctx, req, &resp); !s.ok()) return Fail(s);
    nlohmann::json j = ProfileSummaryJson(resp.profile());
    j["filled_points"] = resp.filled_points();
    j["replaced"] = resp.replaced();
    return Emit(o, j, /*pretty=*/true);
  }
  if (verb == "get" && args.size() == 2) {
    v1::GetActorRequest req;
    req.set_actor_id(args[1]);
    grpc::ClientContext ctx;
    SetDeadline(o, &ctx);
    v1::GetActorResponse resp;
    if (auto s = stub->GetActor(&ctx, req, &resp); !s.ok()) return Fail(s);
    return Emit(o, ProfileSummaryJson(resp.profile()), /*pretty=*/true);
  }
  if (verb == "list" && args.size() == 1) {
    nlohmann::json all = nlohmann::json::array();
    std::string token;
    do {  // every page (each call with its own deadline)
      v1::ListActorsRequest req;
      req.set_page_size(o.page_size);
      req.set_page_token(token);
      grpc::ClientContext ctx;
      SetDeadline(o, &ctx);
      v1::ListActorsResponse resp;
      if (auto s = stub->ListActors(&ctx, req, &resp); !s.ok()) return Fail(s);
      for (const auto& p : resp.actors()) all.push_back(ProfileSummaryJson(p));
      token = resp.next_page_token();
    } while (!token.empty());
    return Emit(o, all, /*pretty=*/true);
  }
  if (verb == "delete" && args.size() == 2) {
    v1::DeleteActorRequest req;
    req.set_actor_id(args[1]);
    grpc::ClientContext ctx;
    SetDeadline(o, &ctx);
    v1::DeleteActorResponse resp;
    if (auto s = stub->DeleteActor(&ctx, req, &resp); !s.ok()) return Fail(s);
    if (!o.quiet) std::cerr << "deleted " << args[1] << "\n";
    return 0;
  }
  return Usage(usage);
}

}  // namespace transmomo::client
