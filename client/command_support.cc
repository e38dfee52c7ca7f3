// Shared pieces of the subcommands; see command_support.h.
#include "client/command_support.h"

#include <chrono>
#include <iostream>

#include "client/channel_config.h"
#include "client/proto_json.h"

namespace transmomo::client {

int Fail(const grpc::Status& s) {
  // grpc::StatusCode and absl::StatusCode share their numbers.
  std::cerr << "transmomo: "
            << absl::StatusCodeToString(static_cast<absl::StatusCode>(s.error_code())) << ": "
            << s.error_message() << "\n";
  return 1;
}

int Fail(const absl::Status& s) {
  std::cerr << "transmomo: " << absl::StatusCodeToString(s.code()) << ": " << s.message() << "\n";
  return 1;
}

int Usage(const std::string& what) {
  std::cerr << "transmomo: usage: " << what << "\n";
  return 2;
}

std::shared_ptr<grpc::Channel> Channel(const CliOptions& o) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(512 << 20);
  args.SetMaxSendMessageSize(512 << 20);
  args.SetServiceConfigJSON(ServiceConfigJson());
  // A request must stay buffered to be retried: room for the largest sequences.
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, 64 << 20);
  // client_main checks GrpcTarget when it parses the flags; an invalid value that still
  // reaches here gets a channel that fails every call with UNAVAILABLE.
  auto target = GrpcTarget(o.server);
  return grpc::CreateCustomChannel(target.ok() ? *target : o.server,
                                   grpc::InsecureChannelCredentials(), args);
}

void SetDeadline(int64_t ms, grpc::ClientContext* ctx) {
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(ms));
}

void SetDeadline(const CliOptions& o, grpc::ClientContext* ctx) { SetDeadline(o.deadline_ms, ctx); }

absl::StatusOr<ClipFile> LoadClipFile(const CliOptions& o, const std::string& path) {
  LoadOptions options;
  options.width = o.clip_width, options.height = o.clip_height, options.fps = o.clip_fps;
  options.layout = o.layout;
  options.person = o.person;
  auto clip = LoadClip(path, options);
  if (clip.ok() && clip->untracked_frames > 0 && !o.quiet) {
    std::cerr << "transmomo: note: " << path << ": the person was not found in "
              << clip->untracked_frames << " of " << clip->frames
              << " frames (their points count as missing)\n";
  }
  return clip;
}

absl::StatusOr<v1::KeypointSequence> LoadSequence(const CliOptions& o, const std::string& path) {
  auto clip = LoadClipFile(o, path);
  if (!clip.ok()) return clip.status();
  v1::KeypointSequence seq;
  ClipToProto(*clip, &seq);
  return seq;
}

absl::StatusOr<v1::RetargetRequest> BuildRetarget(const CliOptions& o, const std::string& source) {
  v1::RetargetRequest req;
  auto src = LoadSequence(o, source);
  if (!src.ok()) return src.status();
  *req.mutable_source() = *std::move(src);
  if (!o.actor.empty() == !o.target.empty()) {
    return absl::InvalidArgumentError("give exactly one of --actor ID and --target CLIP");
  }
  if (!o.actor.empty()) {
    req.set_actor_id(o.actor);
  } else {
    auto tgt = LoadSequence(o, o.target);
    if (!tgt.ok()) return tgt.status();
    *req.mutable_target_sequence() = *std::move(tgt);
  }
  if (o.view == "target") {
    req.set_view(v1::VIEW_MODE_TARGET);
  } else if (o.view == "source") {
    req.set_view(v1::VIEW_MODE_SOURCE);
  } else if (o.view == "yaw") {
    req.set_view(v1::VIEW_MODE_YAW);
    req.set_yaw(o.yaw);
  } else {
    return absl::InvalidArgumentError("--view must be target, source or yaw");
  }
  req.set_smoothing_sigma(o.smoothing_sigma);
  return req;
}

}  // namespace transmomo::client
