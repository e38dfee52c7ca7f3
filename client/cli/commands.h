// The transmomo CLI's subcommands. Each takes its command's options (command_options.h) and the
// positional arguments after the subcommand's name, and returns the process exit code: 0 on
// success, 1 when the server (or a file) reports an error, 2 on a usage error. Errors go to stderr
// as "transmomo: CODE_NAME: message".
#ifndef TRANSMOMO_CLIENT_CLI_COMMANDS_H_
#define TRANSMOMO_CLIENT_CLI_COMMANDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "client/cli/command_options.h"

namespace transmomo::client {

// The deadline of a render of `frames` frames: render_deadline_ms (--render_deadline_ms) if set,
// else the call deadline (--deadline_ms) plus kRenderMsPerFrame per frame.
inline constexpr int64_t kRenderMsPerFrame = 100;
int64_t RenderDeadlineMs(absl::Duration call_deadline, int64_t render_deadline_ms, int64_t frames);

// args: the positional arguments after the subcommand name.
int RunHealth(const HealthCommand& o, const std::vector<std::string>& args);
int RunEncode(const EncodeCommand& o, const std::vector<std::string>& args);
int RunDecode(const DecodeCommand& o, const std::vector<std::string>& args);
int RunRetarget(const RetargetCommand& o, const std::vector<std::string>& args);
int RunRender(const RenderCommand& o, const std::vector<std::string>& args);
int RunActor(const ActorCommand& o, const std::vector<std::string>& args);
// Local (no server): any input format to any output (sequence_output.h).
int RunConvert(const ConvertCommand& o, const std::vector<std::string>& args);
// Local (no server): every person of a clip file's detections, one JSON object
// (people_command.cc).
int RunPeople(const PeopleCommand& o, const std::vector<std::string>& args);
// Load: concurrent callers, JSON figures (bench_command.cc).
int RunBench(const BenchCommand& o, const std::vector<std::string>& args);
// Skeleton videos: "skeleton" is local; side-by-side, turntable and interpolate call the server.
int RunVideo(const VideoCommand& o, const std::vector<std::string>& args);
// How much a retarget shakes against its source (shake.h), one JSON line (shake_command.cc).
int RunShake(const ShakeCommand& o, const std::vector<std::string>& args);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_COMMANDS_H_
