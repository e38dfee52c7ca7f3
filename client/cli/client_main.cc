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
//     video skeleton CLIP --out V.mp4                      (local, no server)
//     (every video command also writes a still: --out V.png, --sheet_frames N)
//     video side-by-side SOURCE (--target CLIP | --actor ID) [--method
//     auto|lifted3d|decoder|lifted]
//           --out V.mp4
//     video turntable CLIP [--target CLIP | --actor ID] [--views N] --out V.mp4
//     video interpolate CLIP_A CLIP_B [--steps N] --out V.mp4
//     bench SOURCE_CLIP [--target CLIP] [--callers N] (--seconds S | --calls N) [--mix ...]
//           [--json]                                   load figures as JSON (bench_command.cc)
// CLIP: our JSON clip file, an OpenPose JSON folder (BODY_25, BODY_25B, COCO-18), a COCO
// keypoint results JSON (Detectron2, MMPose), a MediaPipe Pose JSON, or a NumPy .npy
// [15, 2, T] array (docs/formats.md). --clip_width/--clip_height/--clip_fps give the frame of
// formats that do not carry it; --layout overrides the detected layout; --person picks another
// detected person to follow. OUT by its name: .json, .npy, .mp4/.avi (skeleton video), a folder
// (OpenPose JSON per frame), or - / nothing for stdout. Flags may come anywhere.
// The API key (--api-key, else $TRANSMOMO_API_KEY) goes with every call as
// "authorization: Bearer KEY"; --tls-ca switches the channel to TLS. Dashes and underscores
// are interchangeable in flag names.
// Exit code 0 on success, 1 on an error from the server or a file, 2 on a usage error.
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/usage.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "common/program_usage.h"

ABSL_FLAG(std::string, server, "localhost:50051",
          "server HOST:PORT; replicas A:P,B:Q (IP addresses) or dns:///NAME:PORT, balanced "
          "round robin with retries (client/lib/channel_config.h)");
ABSL_FLAG(int, deadline_ms, 120000, "deadline of every call, milliseconds");
ABSL_FLAG(std::string, api_key, "",
          "API key sent with every call (authorization: Bearer KEY); default $TRANSMOMO_API_KEY");
ABSL_FLAG(std::string, tls_ca, "",
          "PEM CA certificates that sign the server's certificate: connect with TLS");
ABSL_FLAG(std::string, tls_cert, "", "PEM client certificate chain for mTLS (with --tls-key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls-cert");
ABSL_FLAG(std::string, tls_server_name, "",
          "name the server's certificate must carry, when it is not the --server host");
ABSL_FLAG(int64_t, render_deadline_ms, 0,
          "deadline of a render, milliseconds; 0 = --deadline_ms + 100 ms per frame");
ABSL_FLAG(std::string, out, "",
          "output file (JSON) or folder (render); JSON goes to stdout without it");
ABSL_FLAG(std::string, actor, "", "target actor id (retarget, render)");
ABSL_FLAG(std::string, target, "", "target clip (retarget, render) instead of --actor");
ABSL_FLAG(std::string, view, "",
          "view of a retarget: target, source or yaw; default the target's (the source's with "
          "--method lifted, its only view)");
ABSL_FLAG(std::string, method, "auto",
          "retarget method (retarget, render, video side-by-side): auto (the server picks the "
          "best for the view: lifted3d, or decoder for --view yaw), lifted3d (the source's own 2D "
          "lifted with the network's depth, limbs set to the target's 3D lengths, turned to the "
          "view), decoder (the paper's: motion of the source decoded with the target's body) or "
          "lifted (the source's 2D limbs scaled to the target's decoded 3D lengths; source view)");
ABSL_FLAG(double, yaw, 0, "yaw in radians (decode; retarget with --view yaw)");
ABSL_FLAG(std::string, yaws, "", "render turntable: comma-separated yaws in radians");
ABSL_FLAG(int, width, 0, "render width in pixels (16..4096); 0 = the frame width");
ABSL_FLAG(int, height, 0, "render height in pixels (16..4096); 0 = the frame height");
ABSL_FLAG(std::string, format, "edn",
          "render label format: edn, class or openpose (OpenPose-style skeleton frames)");
ABSL_FLAG(bool, overwrite, false, "actor create: replace an existing actor");
ABSL_FLAG(int, page_size, 0, "actor list: page size (0 = the server's default)");
ABSL_FLAG(std::string, smoothing, "auto",
          "how the server cleans the input keypoints: auto (robust, or gaussian with "
          "--smoothing_sigma), robust (swaps, outliers, gaps, adaptive smoothing), off (gaps "
          "filled, nothing else) or gaussian (the repairs, then --smoothing_sigma)");
ABSL_FLAG(double, smoothing_sigma, 0,
          "Gaussian smoothing of the input keypoints, frames (--smoothing gaussian or auto)");
ABSL_FLAG(int, clip_width, 0, "frame width of inputs that do not carry one (0 = guess)");
ABSL_FLAG(int, clip_height, 0, "frame height of inputs that do not carry one (0 = guess)");
ABSL_FLAG(double, clip_fps, 30, "frame rate of inputs that do not carry one");
ABSL_FLAG(std::string, layout, "auto",
          "joint layout of OpenPose / NumPy inputs: auto, body25, body25b, coco18, coco17, "
          "mediapipe33, transmomo15");
ABSL_FLAG(int, person, 0, "which detected person to follow: 0 = the main one, 1 = the next, ...");
ABSL_FLAG(int, views, 8, "video turntable: number of views around the circle (1..36)");
ABSL_FLAG(int, steps, 3, "video interpolate: steps from A to B on each axis (2..8)");
ABSL_FLAG(int, panel_width, 360, "video: width of each panel, pixels (even)");
ABSL_FLAG(int, panel_height, 480, "video: height of each panel, pixels (even)");
ABSL_FLAG(int, sheet_frames, 4, "video written as .png: number of frames shown (1..64)");
ABSL_FLAG(int, callers, 4, "bench: concurrent callers (1..1024)");
ABSL_FLAG(double, seconds, 0, "bench: run for this long (or --calls)");
ABSL_FLAG(int64_t, calls, 0, "bench: make this many calls in all (or --seconds)");
ABSL_FLAG(std::string, mix, "retarget=6,render=1,actor=3", "bench: weights of the calls");
ABSL_FLAG(int, render_frames, 8, "bench: frames of each RenderView call");
ABSL_FLAG(bool, json, false, "bench: print the figures as one JSON line");
ABSL_FLAG(bool, quiet, false, "no progress or notes on stderr");

int main(int argc, char** argv) {
  // Debian builds Abseil without NDEBUG, so every absl::Mutex lock (gRPC takes many per call)
  // would run the deadlock detector's graph bookkeeping: measured at about 7 % of the server's
  // CPU under 16 callers.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  std::vector<std::string> args = transmomo::ParseProgramFlags(
      argc, argv,
      "transmomo [--server HOST:PORT] health|encode|decode|retarget|render|actor|convert|video "
      "...");
  if (args.empty()) {
    std::cerr << "transmomo: usage: transmomo [--server HOST:PORT] "
                 "health|encode|decode|retarget|render|actor|convert|video|bench ... (--help for "
                 "flags)\n";
    return 2;
  }
  transmomo::client::CliOptions o;
  o.connection.server = absl::GetFlag(FLAGS_server);
  o.connection.deadline = absl::Milliseconds(absl::GetFlag(FLAGS_deadline_ms));
  o.connection.api_key = absl::GetFlag(FLAGS_api_key);
  o.connection.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  o.connection.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  o.connection.tls_key = absl::GetFlag(FLAGS_tls_key);
  o.connection.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  o.render_deadline_ms = absl::GetFlag(FLAGS_render_deadline_ms);
  o.out = absl::GetFlag(FLAGS_out);
  o.actor = absl::GetFlag(FLAGS_actor);
  o.target = absl::GetFlag(FLAGS_target);
  o.view = absl::GetFlag(FLAGS_view);
  o.method = absl::GetFlag(FLAGS_method);
  o.yaw = absl::GetFlag(FLAGS_yaw);
  for (absl::string_view y : absl::StrSplit(absl::GetFlag(FLAGS_yaws), ',', absl::SkipEmpty())) {
    double v;
    if (!absl::SimpleAtod(y, &v)) {
      std::cerr << "transmomo: usage: --yaws must be numbers separated by commas\n";
      return 2;
    }
    o.yaws.push_back(v);
  }
  o.width = absl::GetFlag(FLAGS_width);
  o.height = absl::GetFlag(FLAGS_height);
  o.format = absl::GetFlag(FLAGS_format);
  o.overwrite = absl::GetFlag(FLAGS_overwrite);
  o.page_size = absl::GetFlag(FLAGS_page_size);
  o.smoothing = absl::GetFlag(FLAGS_smoothing);
  o.smoothing_sigma = absl::GetFlag(FLAGS_smoothing_sigma);
  o.clip_width = absl::GetFlag(FLAGS_clip_width);
  o.clip_height = absl::GetFlag(FLAGS_clip_height);
  o.clip_fps = absl::GetFlag(FLAGS_clip_fps);
  o.layout = absl::GetFlag(FLAGS_layout);
  o.person = absl::GetFlag(FLAGS_person);
  o.views = absl::GetFlag(FLAGS_views);
  o.steps = absl::GetFlag(FLAGS_steps);
  o.panel_width = absl::GetFlag(FLAGS_panel_width);
  o.panel_height = absl::GetFlag(FLAGS_panel_height);
  o.sheet_frames = absl::GetFlag(FLAGS_sheet_frames);
  o.callers = absl::GetFlag(FLAGS_callers);
  o.seconds = absl::GetFlag(FLAGS_seconds);
  o.calls = absl::GetFlag(FLAGS_calls);
  o.mix = absl::GetFlag(FLAGS_mix);
  o.render_frames = absl::GetFlag(FLAGS_render_frames);
  o.json = absl::GetFlag(FLAGS_json);
  o.quiet = absl::GetFlag(FLAGS_quiet);
  // The connection flags (--server, --api-key, TLS) are checked before any subcommand runs.
  if (auto client = transmomo::client::Connect(o); !client.ok()) {
    std::cerr << "transmomo: usage: " << client.status().message() << "\n";
    return 2;
  }
  if (o.connection.deadline <= absl::ZeroDuration() || o.render_deadline_ms < 0) {
    std::cerr << "transmomo: usage: --deadline_ms must be > 0 and --render_deadline_ms >= 0\n";
    return 2;
  }

  const std::string cmd = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  using namespace transmomo::client;  // NOLINT: the subcommand table
  if (cmd == "health") return RunHealth(o, rest);
  if (cmd == "encode") return RunEncode(o, rest);
  if (cmd == "decode") return RunDecode(o, rest);
  if (cmd == "retarget") return RunRetarget(o, rest);
  if (cmd == "render") return RunRender(o, rest);
  if (cmd == "actor") return RunActor(o, rest);
  if (cmd == "convert") return RunConvert(o, rest);
  if (cmd == "video") return RunVideo(o, rest);
  if (cmd == "bench") return RunBench(o, rest);
  if (cmd == "shake") return RunShake(o, rest);
  std::cerr << "transmomo: usage: unknown subcommand \"" << cmd << "\"\n";
  return 2;
}
