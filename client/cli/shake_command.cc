// transmomo shake: a retarget as the flags ask, and how much its result shakes against its
// source (shake.h), as one JSON line; see commands.h.
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/proto_json.h"
#include "client/cli/shake.h"

namespace transmomo::client {
namespace {

constexpr char kShakeUsage[] =
    "transmomo shake SOURCE_CLIP (--actor ID | --target CLIP) [--method ...] [--smoothing "
    "auto|robust|off|gaussian]: one JSON line, the source's and the result's mean acceleration "
    "per body height and their ratio";

}  // namespace

int RunShake(const ShakeCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1) return Usage(kShakeUsage);
  auto retargeted = RetargetAsFlagsSay(o.connection, o.retarget, args[0]);
  if (!retargeted.ok()) return Fail(retargeted.status());
  const formats::KeypointClip source =
      formats::ToOurJoints(KeypointClipFromProto(retargeted->request.source()));
  const formats::KeypointClip result = KeypointClipFromProto(retargeted->response.joints2d());
  const Shake in = ShakeOf(source.data, source.frames);
  const Shake out = ShakeOf(result.data, result.frames);
  if (in.body_height <= 0 || in.samples == 0) {
    return Fail(absl::InvalidArgumentError(
        "the source has no frame with the whole body or no joint seen in three frames running: "
        "its shake cannot be measured"));
  }
  nlohmann::json j;
  j["source"] = args[0];
  j["target"] = o.retarget.actor.empty() ? o.retarget.target : o.retarget.actor;
  j["frames"] = source.frames;
  j["method"] = MethodName(retargeted->response.method());
  j["source_shake"] = in.per_height();
  j["result_shake"] = out.per_height();
  j["ratio"] = out.per_height() / in.per_height();
  j["source_cleaning"] = CleaningJson(retargeted->response.source_cleaning());
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace transmomo::client
