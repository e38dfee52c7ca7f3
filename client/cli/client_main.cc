// transmomo: the command-line client of the transmomo.v1.Retargeter service.
//
//   transmomo [--server HOST:PORT] [--deadline_ms MS] [--api-key KEY] [--tls-ca PEM
//             [--tls-cert PEM --tls-key PEM] [--tls-server-name NAME]] SUBCOMMAND ...
//     health [SERVICE]
//     encode CLIP [--out CODES.json]
//     decode CODES.json [--yaw RAD] [--out OUT]
//     retarget SOURCE_CLIP (--actor ID | --target CLIP) [--method auto|lifted3d|decoder|lifted]
//              [--view target|source|yaw] [--yaw RAD] [--out OUT]
//     render CLIP [--actor ID | --target CLIP [--method auto|lifted3d|decoder|lifted]] --out DIR
//            [--width W --height H] [--format edn|class|openpose] [--yaws A,B,...]
//                                                      writes DIR/000000.png, ...
//     actor create ID CLIP [--overwrite] | actor get ID | actor list [--page_size N] |
//     actor delete ID
//     convert CLIP --out OUT                               (local, no server)
//     people CLIP                  every detected person, one track each, as JSON (local)
//     video skeleton CLIP --out V.mp4                      (local, no server)
//     (every video command also writes a still: --out V.png, --sheet_frames N)
//     video side-by-side SOURCE (--target CLIP | --actor ID) [--method
//     auto|lifted3d|decoder|lifted]
//           --out V.mp4
//     video turntable CLIP [--target CLIP | --actor ID] [--views N] --out V.mp4
//     video interpolate CLIP_A CLIP_B [--steps N] --out V.mp4
//     bench SOURCE_CLIP [--target CLIP | --actor ID] [--callers N] (--seconds S | --calls N)
//           [--mix ...] [--json]                       load figures as JSON (bench_command.cc)
// CLIP: our JSON clip file, an OpenPose JSON folder (BODY_25, BODY_25B, COCO-18), a COCO
// keypoint results JSON (Detectron2, MMPose), a MediaPipe Pose JSON, or a NumPy .npy
// [15, 2, T] array (docs/formats.md). --clip_width/--clip_height/--clip_fps give the frame of
// formats that do not carry it; --layout overrides the detected layout; --person picks another
// detected person to follow. OUT by its name: .json, .npy, .mp4/.avi (skeleton video), a folder
// (OpenPose JSON per frame), or - / nothing for stdout. Flags may come anywhere.
// The API key (--api-key, else $TRANSMOMO_API_KEY) goes with every call as
// "authorization: Bearer KEY"; --tls-ca switches the channel to TLS. Dashes and underscores
// are interchangeable in flag names. A flag the subcommand does not read is a usage error that
// names the subcommands that read it (flag_scope.h).
// Exit code 0 on success, 1 on an error from the server or a file, 2 on a usage error.
#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "client/cli/cli_flags.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/flag_scope.h"
#include "client/lib/retargeter_client.h"
#include "common/program_usage.h"

namespace {

constexpr char kSubcommands[] =
    "health|encode|decode|retarget|render|actor|convert|people|video|bench|shake";

// Runs subcommand `cmd` with the options its flags give.
int RunSubcommand(const std::string& cmd, const transmomo::client::ClientOptions& connection,
                  const std::vector<std::string>& args) {
  using namespace transmomo::client;  // NOLINT: the subcommand table
  if (cmd == "health") return RunHealth(HealthFromFlags(connection), args);
  if (cmd == "encode") return RunEncode(EncodeFromFlags(connection), args);
  if (cmd == "decode") return RunDecode(DecodeFromFlags(connection), args);
  if (cmd == "retarget") return RunRetarget(RetargetFromFlags(connection), args);
  if (cmd == "actor") return RunActor(ActorFromFlags(connection), args);
  if (cmd == "convert") return RunConvert(ConvertFromFlags(), args);
  if (cmd == "people") return RunPeople(PeopleFromFlags(), args);
  if (cmd == "video") return RunVideo(VideoFromFlags(connection), args);
  if (cmd == "shake") return RunShake(ShakeFromFlags(connection), args);
  if (cmd == "render") {
    auto o = RenderFromFlags(connection);
    return o.ok() ? RunRender(*o, args) : Usage(std::string(o.status().message()));
  }
  auto o = BenchFromFlags(connection);  // "bench": the caller checked the name
  return o.ok() ? RunBench(*o, args) : Usage(std::string(o.status().message()));
}

}  // namespace

int main(int argc, char** argv) {
  // Debian builds Abseil without NDEBUG, so every absl::Mutex lock (gRPC takes many per call)
  // would run the deadlock detector's graph bookkeeping: measured at about 7 % of the server's
  // CPU under 16 callers.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  std::vector<std::string> args = transmomo::ParseProgramFlags(
      argc, argv, std::string("transmomo [--server HOST:PORT] ") + kSubcommands + " ...");
  using transmomo::client::Usage;
  if (args.empty()) {
    return Usage(std::string("transmomo [--server HOST:PORT] ") + kSubcommands +
                 " ... (--help for flags)");
  }
  const std::string cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const std::vector<std::string> names = absl::StrSplit(kSubcommands, '|');
  if (std::find(names.begin(), names.end(), cmd) == names.end()) {
    return Usage("unknown subcommand \"" + cmd + "\"");
  }
  const std::vector<std::string> given =
      transmomo::client::FlagsGiven(std::vector<std::string>(argv + 1, argv + argc));
  if (auto s = transmomo::client::CheckFlagsOf(cmd, given); !s.ok()) {
    return Usage(std::string(s.message()));
  }
  // The connection flags (--server, --deadline_ms, --api-key, TLS) are checked before any
  // subcommand runs.
  auto connection = transmomo::client::ConnectionFromFlags();
  if (!connection.ok()) return Usage(std::string(connection.status().message()));
  if (auto client = transmomo::client::RetargeterClient::Connect(*connection); !client.ok()) {
    return Usage(std::string(client.status().message()));
  }
  return RunSubcommand(cmd, *connection, rest);
}
