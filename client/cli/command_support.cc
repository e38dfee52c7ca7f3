// Shared pieces of the subcommands; see command_support.h.
#include "client/cli/command_support.h"

#include <cstddef>
#include <iostream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "client/cli/proto_json.h"

namespace transmomo::client {
namespace {

// The value `name` stands for among `choices`, or INVALID_ARGUMENT `error`.
template <typename T, size_t N>
absl::StatusOr<T> Choice(const std::string& name, const char* error,
                         const std::pair<const char*, T> (&choices)[N]) {
  for (const auto& [text, value] : choices) {
    if (name == text) return value;
  }
  return absl::InvalidArgumentError(error);
}

// --view: "" (no --view) is VIEW_MODE_UNSPECIFIED, the server picks the method's own default.
constexpr std::pair<const char*, v1::ViewMode> kViews[] = {{"", v1::VIEW_MODE_UNSPECIFIED},
                                                           {"target", v1::VIEW_MODE_TARGET},
                                                           {"source", v1::VIEW_MODE_SOURCE},
                                                           {"yaw", v1::VIEW_MODE_YAW}};
// --method: auto is RETARGET_METHOD_UNSPECIFIED, the server picks the best method for the view.
constexpr std::pair<const char*, v1::RetargetMethod> kMethods[] = {
    {"auto", v1::RETARGET_METHOD_UNSPECIFIED},
    {"lifted3d", v1::RETARGET_METHOD_LIFTED_3D},
    {"decoder", v1::RETARGET_METHOD_DECODER},
    {"lifted", v1::RETARGET_METHOD_LIFTED_LIMBS}};

constexpr std::pair<const char*, v1::Smoothing> kSmoothings[] = {
    {"auto", v1::SMOOTHING_UNSPECIFIED},
    {"robust", v1::SMOOTHING_ROBUST},
    {"off", v1::SMOOTHING_OFF},
    {"gaussian", v1::SMOOTHING_GAUSSIAN}};

}  // namespace

absl::StatusOr<v1::Smoothing> SmoothingOf(const CleaningOptions& o) {
  return Choice(o.smoothing, "--smoothing must be auto, robust, off or gaussian", kSmoothings);
}

absl::StatusOr<v1::RetargetMethod> MethodOf(const std::string& name) {
  return Choice(name, "--method must be auto, lifted3d, decoder or lifted", kMethods);
}

int Fail(const absl::Status& s) {
  std::cerr << "transmomo: " << absl::StatusCodeToString(s.code()) << ": " << s.message() << "\n";
  return 1;
}

int Usage(const std::string& what) {
  std::cerr << "transmomo: usage: " << what << "\n";
  return 2;
}

namespace {

LoadOptions LoadOptionsOf(const InputOptions& input) {
  LoadOptions options;
  options.width = input.width, options.height = input.height, options.fps = input.fps;
  options.layout = input.layout;
  options.person = input.person;
  return options;
}

}  // namespace

absl::StatusOr<formats::KeypointClip> LoadSceneFile(const InputOptions& input,
                                                    const std::string& path) {
  LoadOptions options = LoadOptionsOf(input);
  options.every_person = true;
  auto scene = LoadClip(path, options);
  if (!scene.ok()) return scene.status();
  return formats::AsScene(*std::move(scene));
}

absl::StatusOr<formats::KeypointClip> LoadClipFile(const InputOptions& input,
                                                   const std::string& path) {
  auto clip = LoadClip(path, LoadOptionsOf(input));
  if (clip.ok() && clip->untracked_frames > 0 && !input.quiet) {
    std::cerr << "transmomo: note: " << path << ": the person was not found in "
              << clip->untracked_frames << " of " << clip->frames
              << " frames (their points count as missing)\n";
  }
  return clip;
}

absl::StatusOr<v1::KeypointSequence> LoadSequence(const InputOptions& input,
                                                  const std::string& path, bool* normalized) {
  auto clip = LoadClipFile(input, path);
  if (!clip.ok()) return clip.status();
  if (normalized != nullptr) *normalized = clip->normalized_input;
  v1::KeypointSequence seq;
  ClipToProto(*clip, &seq);
  return seq;
}

absl::StatusOr<v1::RetargetRequest> BuildRetarget(const RetargetOptions& o,
                                                  const std::string& source,
                                                  bool* source_normalized) {
  v1::RetargetRequest req;
  auto src = LoadSequence(o.input, source, source_normalized);
  if (!src.ok()) return src.status();
  *req.mutable_source() = *std::move(src);
  if (!o.actor.empty() == !o.target.empty()) {
    return absl::InvalidArgumentError("give exactly one of --actor ID and --target CLIP");
  }
  if (!o.actor.empty()) {
    req.set_actor_id(o.actor);
  } else {
    auto tgt = LoadSequence(o.input, o.target);
    if (!tgt.ok()) return tgt.status();
    *req.mutable_target_sequence() = *std::move(tgt);
  }
  auto view = Choice(o.view, "--view must be target, source or yaw", kViews);
  if (!view.ok()) return view.status();
  req.set_view(*view);
  if (*view == v1::VIEW_MODE_YAW) req.set_yaw(o.yaw);
  auto method = MethodOf(o.method);
  if (!method.ok()) return method.status();
  req.set_method(*method);
  if (auto s = SetCleaning(o.cleaning, &req); !s.ok()) return s;
  return req;
}

absl::Status CheckMethodUsed(const v1::RetargetRequest& req, v1::RetargetMethod used) {
  // A server older than the field leaves it unset: it always used the decoder.
  if (used == v1::RETARGET_METHOD_UNSPECIFIED) used = v1::RETARGET_METHOD_DECODER;
  if (req.method() == v1::RETARGET_METHOD_UNSPECIFIED || used == req.method()) {
    return absl::OkStatus();
  }
  return absl::FailedPreconditionError(absl::StrCat(
      "the server answered --method ", MethodName(req.method()), " with the ", MethodName(used),
      " method: it is older than that method and ignores it; upgrade the server, or use "
      "--method auto"));
}

absl::StatusOr<RetargetExchange> RetargetAsFlagsSay(const ClientOptions& connection,
                                                    const RetargetOptions& o,
                                                    const std::string& source,
                                                    bool* source_normalized) {
  RetargetExchange x;
  auto req = BuildRetarget(o, source, source_normalized);
  if (!req.ok()) return req.status();
  x.request = *std::move(req);
  auto client = RetargeterClient::Connect(connection);
  if (!client.ok()) return client.status();
  auto resp = client->Retarget(x.request);
  if (!resp.ok()) return resp.status();
  x.response = *std::move(resp);
  if (auto s = CheckMethodUsed(x.request, x.response.method()); !s.ok()) return s;
  return x;
}

const char* MethodName(v1::RetargetMethod method) {
  switch (method) {
    case v1::RETARGET_METHOD_LIFTED_3D:
      return "lifted3d";
    case v1::RETARGET_METHOD_LIFTED_LIMBS:
      return "lifted";
    default:
      return "decoder";
  }
}

}  // namespace transmomo::client
