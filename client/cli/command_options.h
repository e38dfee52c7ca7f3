// The CLI's options, per command: each subcommand (commands.h) takes a struct of the option
// groups it reads and nothing else, and command_flags.h fills them from the command line (and
// refuses a flag that the command does not read). Plain C++ + Abseil, no gRPC.
//
//   group             flags                                            read by
//   ClientOptions     --server --deadline_ms --api-key --tls-*          every command but convert
//   InputOptions      --clip_width --clip_height --clip_fps --layout    every command that reads
//                     --person                                          a clip
//   CleaningOptions   --smoothing --smoothing_sigma                     every command that sends
//                                                                       a clip
//   RetargetOptions   --actor --target --view --method --yaw, and the   retarget render video
//                     clips' InputOptions and CleaningOptions            shake bench
//   OutputOptions     --out --overwrite --panel_width --panel_height    encode decode retarget
//                     --sheet_frames                                    render actor convert video
//   RenderOptions     --width --height --format --yaws                  render
//                     --render_deadline_ms                              render bench
//   BenchOptions      --callers --seconds --calls --mix --render_frames bench
//                     --json
// --quiet (nothing but errors on stderr) is read by every command.
#ifndef TRANSMOMO_CLIENT_CLI_COMMAND_OPTIONS_H_
#define TRANSMOMO_CLIENT_CLI_COMMAND_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "client/cli/client_options.h"

namespace transmomo::client {

// How clip files are read (clip_io.h's LoadOptions, from the flags).
struct InputOptions {
  int width = 0, height = 0;    // --clip_width/--clip_height: frames of formats without one
  double fps = 30;              // --clip_fps: frame rate of formats without one
  std::string layout = "auto";  // --layout: joint layout of OpenPose / NumPy inputs
  int person = 0;               // --person: 0 = the main detected person, 1 = the next, ...
  bool quiet = false;           // --quiet: no note on frames where the person was not found
};

// How the server cleans the keypoints a command sends (command_support.h's SetCleaning).
struct CleaningOptions {
  std::string smoothing = "auto";  // --smoothing: auto | robust | off | gaussian
  double sigma = 0;                // --smoothing_sigma, frames
};

// The Retarget request the flags describe (command_support.h's BuildRetarget).
struct RetargetOptions {
  InputOptions input;           // how the source and a target clip are read
  CleaningOptions cleaning;     // how the server cleans them
  std::string actor;            // --actor: a stored target
  std::string target;           // --target: a target clip instead
  std::string view;             // --view: target | source | yaw; "" = the method's default view
  std::string method = "auto";  // --method: auto | lifted3d | decoder | lifted
  double yaw = 0;               // --yaw, radians (with --view yaw)
  // A scene (scene_request.h): every person of the source onto --target / --actor (one for
  // everyone) or onto the --targets list.
  bool scene = false;   // --scene
  std::string targets;  // --targets: [TRACK=]CLIP or [TRACK=]actor:ID, comma-separated
};

// Where a result goes (sequence_output.h).
struct OutputOptions {
  std::string path;        // --out: a file or folder by its name; "" or "-" = stdout
  bool overwrite = false;  // --overwrite: replace the files of an existing OpenPose folder, or an
                           // existing actor (actor create)
  bool quiet = false;      // --quiet: no "wrote ..." or progress on stderr
  int panel_width = 360, panel_height = 480;  // --panel_width/--panel_height: a video's panels
  int sheet_frames = 4;                       // --sheet_frames: frames of a still (.png)
};

// The RenderView request's own fields.
struct RenderOptions {
  int width = 0, height = 0;   // --width/--height, pixels; 0 = the frame size
  std::string format = "edn";  // --format: edn | class | openpose
  std::vector<double> yaws;    // --yaws: a turntable, radians
  int64_t deadline_ms = 0;     // --render_deadline_ms; 0 = RenderDeadlineMs's default
};

// The load generator's (bench_command.cc).
struct BenchOptions {
  int callers = 4;                                  // --callers: concurrent callers
  double seconds = 0;                               // --seconds: run time (or --calls)
  int64_t calls = 0;                                // --calls: calls in all (or --seconds)
  std::string mix = "retarget=6,render=1,actor=3";  // --mix: weights of the calls
  int render_frames = 8;                            // --render_frames: frames of each RenderView
  int64_t render_deadline_ms = 0;                   // --render_deadline_ms
  bool json = false;                                // --json: one line
  bool quiet = false;                               // --quiet: no error lines on stderr
};

// The commands' options.
struct HealthCommand {
  ClientOptions connection;
};
struct EncodeCommand {
  ClientOptions connection;
  InputOptions input;
  CleaningOptions cleaning;
  OutputOptions output;
};
struct DecodeCommand {
  ClientOptions connection;
  double yaw = 0;  // --yaw, radians
  OutputOptions output;
};
struct RetargetCommand {
  ClientOptions connection;
  RetargetOptions retarget;
  OutputOptions output;
};
struct ShakeCommand {
  ClientOptions connection;
  RetargetOptions retarget;
};
struct RenderCommand {
  ClientOptions connection;
  RetargetOptions retarget;  // a retarget with --actor or --target; else its input and cleaning
  RenderOptions render;
  OutputOptions output;
};
struct ActorCommand {
  ClientOptions connection;
  InputOptions input;
  CleaningOptions cleaning;
  OutputOptions output;  // --overwrite: create replaces an existing actor
  int page_size = 0;     // --page_size: list's pages; 0 = the server's default
};
struct ConvertCommand {
  InputOptions input;
  OutputOptions output;
};
struct PeopleCommand {
  InputOptions input;
};
struct VideoCommand {
  ClientOptions connection;  // unused by video skeleton
  RetargetOptions retarget;  // the clips read; the retarget of side-by-side, turntable, versus-rule
  OutputOptions output;
  int views = 8;  // --views: turntable yaws around the circle
  int steps = 3;  // --steps: interpolate's grid size
};
struct BenchCommand {
  ClientOptions connection;
  RetargetOptions retarget;  // --target (the actor every caller uses) and the clips' reading
  BenchOptions bench;
};

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_COMMAND_OPTIONS_H_
