// The transmomo CLI's subcommands. Each returns the process exit code: 0 on success, 1 when the
// server (or a file) reports an error, 2 on a usage error. Errors go to stderr as
// "transmomo: CODE_NAME: message".
#ifndef TRANSMOMO_CLIENT_CLI_COMMANDS_H_
#define TRANSMOMO_CLIENT_CLI_COMMANDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "client/cli/client_options.h"

namespace transmomo::client {

// Options from the command line (flags in client_main.cc).
struct CliOptions {
  // --server, --deadline_ms, --api-key, --tls-*: how every command reaches the service.
  ClientOptions connection;
  int64_t render_deadline_ms = 0;  // render; 0 = RenderDeadlineMs's default
  std::string out;
  std::string actor;
  std::string target;
  std::string view;             // target | source | yaw; "" = the method's default view
  std::string method = "auto";  // auto | lifted3d | decoder | lifted (retarget, render, video)
  double yaw = 0;
  std::vector<double> yaws;    // render turntable
  int width = 0, height = 0;   // render size; 0 = the frame size
  std::string format = "edn";  // edn | class
  bool overwrite = false;
  int page_size = 0;
  std::string smoothing = "auto";  // auto | robust | off | gaussian (command_support.h)
  double smoothing_sigma = 0;
  int clip_width = 0, clip_height = 0;  // for OpenPose folders
  double clip_fps = 30;
  std::string layout = "auto";                // layout of OpenPose / NumPy inputs (clip_io.h)
  int person = 0;                             // which detected person to follow (0 = the main one)
  int views = 8;                              // video turntable: yaws around the circle
  int steps = 3;                              // video interpolate: grid size
  int panel_width = 360, panel_height = 480;  // video panels, pixels
  int sheet_frames = 4;                       // a video written as .png: frames shown
  int callers = 4;                            // bench: concurrent callers
  double seconds = 0;                         // bench: run time (or --calls)
  int64_t calls = 0;                          // bench: total calls (or --seconds)
  std::string mix = "retarget=6,render=1,actor=3";  // bench: weights of the calls
  int render_frames = 8;                            // bench: frames of each RenderView
  bool json = false;                                // bench: one-line JSON
  bool quiet = false;
};

// The deadline of a render of `frames` frames: --render_deadline_ms if set, else --deadline_ms
// plus kRenderMsPerFrame per frame.
inline constexpr int64_t kRenderMsPerFrame = 100;
int64_t RenderDeadlineMs(const CliOptions& o, int64_t frames);

// args: the positional arguments after the subcommand name.
int RunHealth(const CliOptions& o, const std::vector<std::string>& args);
int RunEncode(const CliOptions& o, const std::vector<std::string>& args);
int RunDecode(const CliOptions& o, const std::vector<std::string>& args);
int RunRetarget(const CliOptions& o, const std::vector<std::string>& args);
int RunRender(const CliOptions& o, const std::vector<std::string>& args);
int RunActor(const CliOptions& o, const std::vector<std::string>& args);
// Local (no server): any input format to any output (sequence_output.h).
int RunConvert(const CliOptions& o, const std::vector<std::string>& args);
// Load: concurrent callers, JSON figures (bench_command.cc).
int RunBench(const CliOptions& o, const std::vector<std::string>& args);
// Skeleton videos: "skeleton" is local; side-by-side, turntable and interpolate call the server.
int RunVideo(const CliOptions& o, const std::vector<std::string>& args);
// How much a retarget shakes against its source (shake.h), one JSON line (shake_command.cc).
int RunShake(const CliOptions& o, const std::vector<std::string>& args);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_COMMANDS_H_
