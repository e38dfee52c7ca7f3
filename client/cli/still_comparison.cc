// The dance on one still: the service's retarget beside MusePose's rule; see still_comparison.h.
#include "client/cli/still_comparison.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/cli/clip_io.h"
#include "client/cli/proto_json.h"
#include "client/cli/sequence_output.h"
#include "formats/body_parts.h"
#include "formats/keypoint_layouts.h"
#include "pose/musepose_rule.h"

namespace transmomo::client {
namespace {

using formats::BodyParts;
constexpr int kJ = formats::kOurJoints;

// A clip's 15 joints ([frames, 15, 3]) and parts.
struct WholeBody {
  int64_t frames = 0;
  int width = 0, height = 0;
  std::vector<float> joints;  // [frames, 15, 3]
  BodyParts parts;
};

absl::StatusOr<WholeBody> WholeBodyOf(const v1::KeypointSequence& seq) {
  const formats::KeypointClip clip = KeypointClipFromProto(seq);
  if (absl::Status s = formats::ValidateClip(clip); !s.ok()) return s;
  WholeBody w;
  w.frames = clip.frames, w.width = clip.width, w.height = clip.height;
  w.joints = formats::ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  w.parts = formats::PartsOfBody(clip.layout, clip.frames, clip.data.data());
  w.parts.hand_left = clip.hand_left, w.parts.hand_right = clip.hand_right;
  w.parts.face = clip.face, w.parts.face_points = clip.face_points;
  return w;
}

// Frame t's points [t * n * 3, (t + 1) * n * 3) of a part, or none.
std::vector<float> Slice(const std::vector<float>& part, int n, int64_t t) {
  if (part.empty()) return {};
  return {part.begin() + t * n * 3, part.begin() + (t + 1) * n * 3};
}

// The panel of a whole body: its joints place it, every point is drawn OpenPose-style.
render::PanelTrack Track(const WholeBody& w, const std::string& title) {
  formats::KeypointClip joints;
  joints.frames = w.frames, joints.width = w.width, joints.height = w.height, joints.fps = 30;
  joints.data = w.joints;
  render::PanelTrack track = TrackFromClip(joints, title);
  const std::vector<float> body25 = formats::AssembleBody25(w.frames, w.joints.data(), w.parts);
  const std::vector<float> coco18 = formats::Body25ToCoco18(w.frames, body25.data());
  for (int64_t t = 0; t < w.frames; ++t) {
    render::OpenPosePose p;
    p.body = Slice(coco18, formats::kCoco18Joints, t);
    p.hand_left = Slice(w.parts.hand_left, formats::kHandPoints, t);
    p.hand_right = Slice(w.parts.hand_right, formats::kHandPoints, t);
    p.face = Slice(w.parts.face, w.parts.face_points, t);
    track.whole_body.push_back(std::move(p));
  }
  return track;
}

// Every (x, y) of [.., 3] points times s plus (dx, dy); missing points stay (0, 0, 0).
void Affine(std::vector<float>* points, float s, float dx, float dy) {
  for (size_t i = 0; i + 2 < points->size(); i += 3) {
    float* p = &(*points)[i];
    if (formats::IsMissing(p[0], p[1], p[2])) continue;
    p[0] = p[0] * s + dx, p[1] = p[1] * s + dy;
  }
}

// MusePose's result of `dance` on `still` in the still's pixels (see the header).
WholeBody MusePoseResult(const WholeBody& dance, const WholeBody& still) {
  auto xy_in_heights = [](const WholeBody& w, int64_t frames) {
    std::vector<float> xy(static_cast<size_t>(frames) * kJ * 2);
    for (int64_t i = 0; i < frames * kJ; ++i) {
      xy[2 * i] = w.joints[3 * i] / static_cast<float>(w.height);
      xy[2 * i + 1] = w.joints[3 * i + 1] / static_cast<float>(w.height);
    }
    return xy;
  };
  auto parts_in_heights = [](const WholeBody& w) {
    BodyParts p = w.parts;
    const float s = 1.0f / static_cast<float>(w.height);
    for (auto* part : {&p.head, &p.feet, &p.hand_left, &p.hand_right, &p.face}) {
      Affine(part, s, 0, 0);
    }
    return p;
  };
  const std::vector<float> source = xy_in_heights(dance, dance.frames);
  const std::vector<float> reference = xy_in_heights(still, 1);
  pose::AlignedPose aligned =
      pose::MusePoseAlign(source.data(), dance.frames, parts_in_heights(dance), reference.data(),
                          parts_in_heights(still), 0);
  // The global offset: the still's neck minus the calibration frame's (heights), then pixels.
  const float h = static_cast<float>(still.height);
  const float dx = (reference[2 * 1] - source[2 * 1]) * h;
  const float dy = (reference[2 * 1 + 1] - source[2 * 1 + 1]) * h;
  WholeBody out;
  out.frames = dance.frames, out.width = still.width, out.height = still.height;
  out.joints.resize(dance.joints.size());
  for (int64_t i = 0; i < dance.frames * kJ; ++i) {
    out.joints[3 * i] = aligned.joints[2 * i];
    out.joints[3 * i + 1] = aligned.joints[2 * i + 1];
    out.joints[3 * i + 2] = dance.joints[3 * i + 2];  // missing stays missing
  }
  Affine(&out.joints, h, dx, dy);
  out.parts = std::move(aligned.parts);
  for (auto* part : {&out.parts.head, &out.parts.feet, &out.parts.hand_left, &out.parts.hand_right,
                     &out.parts.face}) {
    Affine(part, h, dx, dy);
  }
  return out;
}

}  // namespace

absl::Status VersusRule(const VideoCommand& o, const std::string& dance_path) {
  if (o.retarget.target.empty() || !o.retarget.actor.empty()) {
    return absl::InvalidArgumentError(
        "video versus-rule needs --target STILL (a detection of the body; one frame is a still)");
  }
  auto retargeted = RetargetAsFlagsSay(o.connection, o.retarget, dance_path);
  if (!retargeted.ok()) return retargeted.status();
  const v1::RetargetRequest* req = &retargeted->request;
  const v1::RetargetResponse* resp = &retargeted->response;
  auto dance = WholeBodyOf(req->source());
  if (!dance.ok()) return dance.status();
  auto still = WholeBodyOf(req->target_sequence());
  if (!still.ok()) return still.status();
  auto ours = WholeBodyOf(resp->has_whole_body() ? resp->whole_body() : resp->joints2d());
  if (!ours.ok()) return ours.status();
  std::vector<render::PanelTrack> tracks;
  tracks.push_back(Track(*still, "still (body)"));
  tracks.push_back(Track(*dance, "dance (motion)"));
  tracks.push_back(Track(*ours, "transmomo"));
  tracks.push_back(Track(MusePoseResult(*dance, *still), "MusePose rule"));
  return WriteTracksVideo(o.output, tracks, 0, /*shared_scale=*/false, req->source().fps());
}

}  // namespace transmomo::client
