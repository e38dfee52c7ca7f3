// The CLI's flags and their reading into the subcommands' options; see cli_flags.h.
#include "client/cli/cli_flags.h"

#include <cstdint>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"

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
ABSL_FLAG(std::string, actor, "", "target actor id (retarget, render, video, shake, bench)");
ABSL_FLAG(std::string, target, "", "target clip instead of --actor");
ABSL_FLAG(bool, scene, false,
          "retarget: every person of the source (a multi-person detection file), each on the "
          "scene's stage, onto --target/--actor (one body for everyone) or the --targets list");
ABSL_FLAG(std::string, targets, "",
          "retarget --scene: the people's bodies, comma-separated, each CLIP or actor:ID: one per "
          "person in track order (`transmomo people` lists them), or TRACK=CLIP / TRACK=actor:ID "
          "for only the named people");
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
ABSL_FLAG(bool, overwrite, false,
          "replace an existing actor (actor create) or the frame files of an OpenPose output "
          "folder (--out DIR)");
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

namespace transmomo::client {
namespace {

InputOptions InputFromFlags() {
  InputOptions o;
  o.width = absl::GetFlag(FLAGS_clip_width);
  o.height = absl::GetFlag(FLAGS_clip_height);
  o.fps = absl::GetFlag(FLAGS_clip_fps);
  o.layout = absl::GetFlag(FLAGS_layout);
  o.person = absl::GetFlag(FLAGS_person);
  o.quiet = absl::GetFlag(FLAGS_quiet);
  return o;
}

CleaningOptions CleaningFromFlags() {
  CleaningOptions o;
  o.smoothing = absl::GetFlag(FLAGS_smoothing);
  o.sigma = absl::GetFlag(FLAGS_smoothing_sigma);
  return o;
}

RetargetOptions RetargetOptionsFromFlags() {
  RetargetOptions o;
  o.input = InputFromFlags();
  o.cleaning = CleaningFromFlags();
  o.actor = absl::GetFlag(FLAGS_actor);
  o.target = absl::GetFlag(FLAGS_target);
  o.view = absl::GetFlag(FLAGS_view);
  o.method = absl::GetFlag(FLAGS_method);
  o.yaw = absl::GetFlag(FLAGS_yaw);
  o.scene = absl::GetFlag(FLAGS_scene);
  o.targets = absl::GetFlag(FLAGS_targets);
  return o;
}

OutputOptions OutputFromFlags() {
  OutputOptions o;
  o.path = absl::GetFlag(FLAGS_out);
  o.overwrite = absl::GetFlag(FLAGS_overwrite);
  o.quiet = absl::GetFlag(FLAGS_quiet);
  o.panel_width = absl::GetFlag(FLAGS_panel_width);
  o.panel_height = absl::GetFlag(FLAGS_panel_height);
  o.sheet_frames = absl::GetFlag(FLAGS_sheet_frames);
  return o;
}

absl::StatusOr<int64_t> RenderDeadlineFromFlags() {
  const int64_t ms = absl::GetFlag(FLAGS_render_deadline_ms);
  if (ms < 0) return absl::InvalidArgumentError("--render_deadline_ms must be >= 0");
  return ms;
}

}  // namespace

absl::StatusOr<ClientOptions> ConnectionFromFlags() {
  ClientOptions o;
  o.server = absl::GetFlag(FLAGS_server);
  if (absl::GetFlag(FLAGS_deadline_ms) <= 0) {
    return absl::InvalidArgumentError("--deadline_ms must be > 0");
  }
  o.deadline = absl::Milliseconds(absl::GetFlag(FLAGS_deadline_ms));
  o.api_key = absl::GetFlag(FLAGS_api_key);
  o.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  o.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  o.tls_key = absl::GetFlag(FLAGS_tls_key);
  o.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  return o;
}

HealthCommand HealthFromFlags(const ClientOptions& connection) { return {connection}; }

EncodeCommand EncodeFromFlags(const ClientOptions& connection) {
  return {connection, InputFromFlags(), CleaningFromFlags(), OutputFromFlags()};
}

DecodeCommand DecodeFromFlags(const ClientOptions& connection) {
  return {connection, absl::GetFlag(FLAGS_yaw), OutputFromFlags()};
}

RetargetCommand RetargetFromFlags(const ClientOptions& connection) {
  return {connection, RetargetOptionsFromFlags(), OutputFromFlags()};
}

ShakeCommand ShakeFromFlags(const ClientOptions& connection) {
  return {connection, RetargetOptionsFromFlags()};
}

absl::StatusOr<RenderCommand> RenderFromFlags(const ClientOptions& connection) {
  RenderCommand o;
  o.connection = connection;
  o.retarget = RetargetOptionsFromFlags();
  o.output = OutputFromFlags();
  o.render.width = absl::GetFlag(FLAGS_width);
  o.render.height = absl::GetFlag(FLAGS_height);
  o.render.format = absl::GetFlag(FLAGS_format);
  for (absl::string_view y : absl::StrSplit(absl::GetFlag(FLAGS_yaws), ',', absl::SkipEmpty())) {
    double v;
    if (!absl::SimpleAtod(y, &v)) {
      return absl::InvalidArgumentError("--yaws must be numbers separated by commas");
    }
    o.render.yaws.push_back(v);
  }
  auto deadline = RenderDeadlineFromFlags();
  if (!deadline.ok()) return deadline.status();
  o.render.deadline_ms = *deadline;
  return o;
}

ActorCommand ActorFromFlags(const ClientOptions& connection) {
  return {connection, InputFromFlags(), CleaningFromFlags(), OutputFromFlags(),
          absl::GetFlag(FLAGS_page_size)};
}

ConvertCommand ConvertFromFlags() { return {InputFromFlags(), OutputFromFlags()}; }

PeopleCommand PeopleFromFlags() { return {InputFromFlags()}; }

VideoCommand VideoFromFlags(const ClientOptions& connection) {
  return {connection, RetargetOptionsFromFlags(), OutputFromFlags(), absl::GetFlag(FLAGS_views),
          absl::GetFlag(FLAGS_steps)};
}

absl::StatusOr<BenchCommand> BenchFromFlags(const ClientOptions& connection) {
  BenchCommand o;
  o.connection = connection;
  o.retarget = RetargetOptionsFromFlags();
  o.bench.callers = absl::GetFlag(FLAGS_callers);
  o.bench.seconds = absl::GetFlag(FLAGS_seconds);
  o.bench.calls = absl::GetFlag(FLAGS_calls);
  o.bench.mix = absl::GetFlag(FLAGS_mix);
  o.bench.render_frames = absl::GetFlag(FLAGS_render_frames);
  auto deadline = RenderDeadlineFromFlags();
  if (!deadline.ok()) return deadline.status();
  o.bench.render_deadline_ms = *deadline;
  o.bench.json = absl::GetFlag(FLAGS_json);
  o.bench.quiet = absl::GetFlag(FLAGS_quiet);
  return o;
}

}  // namespace transmomo::client
