// The CLI's local commands (convert, video skeleton) and its videos made through the server
// (side-by-side, turntable, interpolate, versus-rule); see commands.h.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/proto_json.h"
#include "client/cli/scene_request.h"
#include "client/cli/sequence_output.h"
#include "client/cli/still_comparison.h"
#include "formats/transmomo_json.h"

namespace transmomo::client {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The retargeted (or decoded) poses the server returned, as a panel.
render::PanelTrack TrackFromProto(const v1::KeypointSequence& seq, const std::string& title) {
  return TrackFromClip(KeypointClipFromProto(seq), title);
}

absl::Status RequireVideoOut(const OutputOptions& o) {
  auto kind = OutputKindFor(o.path);
  if (!kind.ok()) return kind.status();
  if (*kind != OutputKind::kVideo && *kind != OutputKind::kSheet) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--out must name a video file (.mp4 or .avi) or a still (.png), got \"", o.path, "\""));
  }
  return absl::OkStatus();
}

std::string Degrees(double radians) { return absl::StrFormat("%.0f deg", radians * 180 / kPi); }

// Encodes `seq` on the server, cleaned as `cleaning` says.
absl::StatusOr<v1::Codes> Encode(const CleaningOptions& cleaning, const RetargeterClient& client,
                                 const v1::KeypointSequence& seq) {
  v1::EncodeRequest req;
  *req.mutable_sequence() = seq;
  if (auto s = SetCleaning(cleaning, &req); !s.ok()) return s;
  auto resp = client.Encode(req);
  if (!resp.ok()) return resp.status();
  return resp->codes();
}

// source | target | result (the paper's Fig. 6); source | result for an actor. As long as
// the result (the source's length).
absl::Status SideBySide(const VideoCommand& o, const std::string& source) {
  auto retargeted = RetargetAsFlagsSay(o.connection, o.retarget, source);
  if (!retargeted.ok()) return retargeted.status();
  const v1::RetargetRequest* req = &retargeted->request;
  const v1::RetargetResponse* resp = &retargeted->response;
  std::vector<render::PanelTrack> tracks;
  tracks.push_back(TrackFromProto(req->source(), "source (motion)"));
  if (req->has_target_sequence()) {
    // The video lasts as long as the result: a longer target is cut, a shorter one loops.
    render::PanelTrack target = TrackFromProto(req->target_sequence(), "target (body)");
    target.frames = std::min<int64_t>(target.frames, resp->joints2d().frames());
    target.xy.resize(static_cast<size_t>(target.frames) * 15 * 2);
    tracks.push_back(std::move(target));
  }
  tracks.push_back(TrackFromProto(
      resp->joints2d(),
      o.retarget.actor.empty() ? "result" : absl::StrCat("result on ", o.retarget.actor)));
  return WriteTracksVideo(o.output, tracks, 0, /*shared_scale=*/false, req->source().fps());
}

// A scene: the source with everyone | the result with everyone, in one frame (one scale and
// placement for both panels).
absl::Status SceneSideBySide(const VideoCommand& o, const std::string& source) {
  auto req = BuildSceneRequest(o.retarget, source);
  if (!req.ok()) return req.status();
  auto scene = LoadSceneFile(o.retarget.input, source);
  if (!scene.ok()) return scene.status();
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return client.status();
  auto resp = client->RetargetScene(*req);
  if (!resp.ok()) return resp.status();
  std::vector<render::PanelTrack> tracks = {
      TrackFromScene(*scene, "source (everyone)"),
      TrackFromScene(SceneClip(*resp, false), "result (everyone)")};
  return WriteTracksVideo(o.output, tracks, 0, /*shared_scale=*/true, resp->fps(),
                          /*shared_frame=*/true);
}

// The clip (or its retarget) at --views yaws around the full circle (Fig. 7).
absl::Status Turntable(const VideoCommand& o, const std::string& clip) {
  if (o.views < 1 || o.views > 36) {
    return absl::InvalidArgumentError(absl::StrCat("--views must lie in [1, 36], got ", o.views));
  }
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return client.status();
  std::vector<render::PanelTrack> tracks;
  double fps = 30;
  const bool retarget = !o.retarget.actor.empty() || !o.retarget.target.empty();
  if (o.retarget.method == "lifted") {
    return absl::InvalidArgumentError(
        "--method lifted keeps the source's view, so it cannot turn; video turntable uses the "
        "decoder (leave out --method)");
  }
  v1::RetargetRequest rreq;
  v1::DecodeRequest dreq;
  if (retarget) {
    auto r = BuildRetarget(o.retarget, clip);
    if (!r.ok()) return r.status();
    rreq = *std::move(r);
    rreq.set_view(v1::VIEW_MODE_YAW);
    fps = rreq.source().fps();
  } else {
    auto seq = LoadSequence(o.retarget.input, clip);
    if (!seq.ok()) return seq.status();
    auto codes = Encode(o.retarget.cleaning, *client, *seq);
    if (!codes.ok()) return codes.status();
    *dreq.mutable_codes() = *std::move(codes);
    fps = seq->fps();
  }
  for (int k = 0; k < o.views; ++k) {
    const double yaw = 2 * kPi * k / o.views;
    if (retarget) {
      rreq.set_yaw(yaw);
      auto resp = client->Retarget(rreq);
      if (!resp.ok()) return resp.status();
      tracks.push_back(TrackFromProto(resp->joints2d(), Degrees(yaw)));
    } else {
      dreq.set_yaw(yaw);
      auto resp = client->Decode(dreq);
      if (!resp.ok()) return resp.status();
      tracks.push_back(TrackFromProto(resp->joints2d(), Degrees(yaw)));
    }
  }
  const int columns = std::min(o.views, 4);
  return WriteTracksVideo(o.output, tracks, columns, /*shared_scale=*/true, fps);
}

// A --steps x --steps grid: motion blended from A to B down the rows, body across the columns,
// A's view (Fig. 8). Both clips are cut to the shorter one's frames (motion codes must match).
absl::Status Interpolate(const VideoCommand& o, const std::string& a, const std::string& b) {
  if (o.steps < 2 || o.steps > 8) {
    return absl::InvalidArgumentError(absl::StrCat("--steps must lie in [2, 8], got ", o.steps));
  }
  auto sa = LoadSequence(o.retarget.input, a);
  if (!sa.ok()) return sa.status();
  auto sb = LoadSequence(o.retarget.input, b);
  if (!sb.ok()) return sb.status();
  const int frames = std::min(sa->frames(), sb->frames());
  for (v1::KeypointSequence* s : {&*sa, &*sb}) {
    if (s->frames() == frames) continue;
    if (!o.output.quiet) {
      std::cerr << "transmomo: note: cutting a clip from " << s->frames() << " to " << frames
                << " frames (interpolated motions need equal lengths)\n";
    }
    s->mutable_data()->Truncate(frames * s->joints() * 3);
    s->set_frames(frames);
  }
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return client.status();
  auto ca = Encode(o.retarget.cleaning, *client, *sa);
  if (!ca.ok()) return ca.status();
  auto cb = Encode(o.retarget.cleaning, *client, *sb);
  if (!cb.ok()) return cb.status();
  v1::DecodeRequest req;
  *req.mutable_codes() = *ca;
  *req.mutable_blend_with()->mutable_motion() = cb->motion();
  *req.mutable_blend_with()->mutable_body() = cb->body();
  std::vector<render::PanelTrack> tracks;
  for (int row = 0; row < o.steps; ++row) {
    for (int col = 0; col < o.steps; ++col) {
      const double wm = static_cast<double>(row) / (o.steps - 1);
      const double wb = static_cast<double>(col) / (o.steps - 1);
      req.set_motion_weight(wm);
      req.set_body_weight(wb);
      auto resp = client->Decode(req);
      if (!resp.ok()) return resp.status();
      tracks.push_back(
          TrackFromProto(resp->joints2d(), absl::StrFormat("motion %.2f, body %.2f", wm, wb)));
    }
  }
  return WriteTracksVideo(o.output, tracks, o.steps, /*shared_scale=*/true, sa->fps());
}

}  // namespace

int RunConvert(const ConvertCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1 || o.output.path.empty()) {
    return Usage(
        "transmomo convert INPUT --out OUTPUT   (INPUT: our JSON, OpenPose folder or file, COCO "
        "(WholeBody) results JSON, POSE_KEYPOINT JSON, MediaPipe JSON, .npy; OUTPUT: .json, "
        ".pose.json, .npy, .mp4/.avi, or a folder for OpenPose JSON)");
  }
  auto clip = LoadClipFile(o.input, args[0]);
  if (!clip.ok()) return Fail(clip.status());
  // In its own layout, so that the eyes, ears, feet, hands and face come along.
  if (auto s = WriteSequenceOutput(o.output, *clip, formats::TransmomoJson(*clip)); !s.ok())
    return Fail(s);
  return 0;
}

int RunVideo(const VideoCommand& o, const std::vector<std::string>& args) {
  const std::string usage =
      "transmomo video skeleton CLIP --out V.mp4 | "
      "video side-by-side SOURCE (--target CLIP | --actor ID) [--method "
      "auto|lifted3d|decoder|lifted] "
      "--out V.mp4 | "
      "video side-by-side SCENE --scene (--target CLIP | --actor ID | --targets LIST) "
      "--out V.mp4 | "
      "video turntable CLIP [--target CLIP | --actor ID] [--views N] --out V.mp4 | "
      "video interpolate CLIP_A CLIP_B [--steps N] --out V.mp4 | "
      "video versus-rule DANCE --target STILL --out V.mp4";
  if (args.empty()) return Usage(usage);
  const std::string& kind = args[0];
  const bool known =
      (kind == "skeleton" || kind == "side-by-side" || kind == "turntable" || kind == "versus-rule")
          ? args.size() == 2
          : kind == "interpolate" && args.size() == 3;
  if (!known) return Usage(usage);
  if ((o.retarget.scene || !o.retarget.targets.empty()) && kind != "side-by-side") {
    return Usage("--scene and --targets are for video side-by-side");
  }
  const OutputOptions& out = o.output;
  if (auto s = RequireVideoOut(out); !s.ok()) return Fail(s);
  if (out.panel_width < 16 || out.panel_height < 16 || out.panel_width % 2 ||
      out.panel_height % 2) {
    return Usage("--panel_width and --panel_height must be even and at least 16");
  }
  absl::Status s;
  if (kind == "skeleton") {
    auto clip = LoadClipFile(o.retarget.input, args[1]);
    if (!clip.ok()) return Fail(clip.status());
    s = WriteTracksVideo(out, {TrackFromClip(*clip, "")}, 1, false, clip->fps);
  } else if (kind == "side-by-side") {
    s = o.retarget.scene ? SceneSideBySide(o, args[1]) : SideBySide(o, args[1]);
  } else if (kind == "turntable") {
    s = Turntable(o, args[1]);
  } else if (kind == "versus-rule") {
    s = VersusRule(o, args[1]);
  } else {
    s = Interpolate(o, args[1], args[2]);
  }
  return s.ok() ? 0 : Fail(s);
}

}  // namespace transmomo::client
