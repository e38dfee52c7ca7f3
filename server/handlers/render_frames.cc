// RenderView's frame loop; see render_frames.h.
#include "server/handlers/render_frames.h"

#include <algorithm>
#include <array>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "pose/part_transfer.h"
#include "render/label_map.h"
#include "render/openpose_drawing.h"
#include "render/png.h"
#include "server/handlers/yaw_projection.h"
#include "server/types/clip.h"

namespace transmomo::server {

absl::StatusOr<RenderPoses> PosesToDraw(const Engine& engine, const PreparedClip* sequence,
                                        const RetargetPlan* plan, const std::vector<double>& yaws,
                                        const CallContext& call) {
  RenderPoses out;
  const PreparedClip& source = sequence != nullptr ? *sequence : plan->source;
  float target_hand_size = 0;  // the hand size the parts are scaled to
  std::vector<float> joints3d;
  double base_yaw = 0;
  float yaw_axis_x = 0;
  int64_t frames = 0;
  if (sequence != nullptr) {
    frames = sequence->frames();
    target_hand_size = pose::HandSize(sequence->parts());  // a clip keeps its own hands
    out.fps = sequence->pose.fps;
    out.cleaning = sequence->cleaning;
    if (yaws.empty()) {
      out.poses = sequence->xy;
    } else {
      auto codes = engine.Encode(sequence->rows(), CodeSet::kMotionAndStructure, call);
      if (!codes.ok()) return codes.status();
      auto decoded = engine.Decode(*codes, 0, call);
      if (!decoded.ok()) return decoded.status();
      joints3d = std::move(decoded->joints3d);
      yaw_axis_x = codes->placement.start_x;
    }
  } else {
    frames = plan->source.frames();  // a retarget has the source's length
    auto r = RunRetarget(engine, *plan, call);
    if (!r.ok()) return r.status();
    out.fps = r->fps;
    out.cleaning = r->source_cleaning;
    target_hand_size = r->target_hand_size;
    base_yaw = r->yaw;
    yaw_axis_x = r->start_x;
    if (yaws.empty()) {
      out.poses = std::move(r->decoded.joints2d);
    } else {
      joints3d = std::move(r->decoded.joints3d);
    }
  }
  out.frame_yaws.assign(frames, base_yaw);
  if (!yaws.empty()) {
    for (int64_t t = 0; t < frames; ++t) {
      out.frame_yaws[t] = base_yaw + TurntableYaw(yaws, t, frames);
    }
    out.poses = ProjectAtYaws(joints3d, frames, yaw_axis_x, out.frame_yaws);
  }
  if (const formats::BodyParts parts = source.parts(); !parts.empty()) {
    out.parts =
        pose::TransferParts(parts, source.xy.data(), out.poses.data(), frames, {target_hand_size});
  }
  return out;
}

namespace {

// Frame t's points of a [frames, n, 3] part into *out, or none when the part is empty.
void PartFrame(const std::vector<float>& part, int n, int64_t t, std::vector<float>* out) {
  if (part.empty()) {
    out->clear();
  } else {
    out->assign(part.begin() + t * n * 3, part.begin() + (t + 1) * n * 3);
  }
}

// A pose [15, 2] with its parts' frame t as OpenPose draws it: COCO-18 (our joints,
// confidence 1, and the eyes and ears of the parts), the hands and the face.
void OpenPoseFrame(const float* pose, const formats::BodyParts& parts, int64_t t,
                   render::OpenPosePose* out) {
  // COCO-18 point i is BODY_25 joint kCoco18FromBody25[i]: one of ours (< 15) or a head point
  // (15-18).
  const auto& from = formats::kCoco18FromBody25;
  out->body.assign(formats::kCoco18Joints * 3, 0.0f);
  for (int i = 0; i < formats::kCoco18Joints; ++i) {
    float* q = &out->body[i * 3];
    if (from[i] < kJoints) {
      q[0] = pose[from[i] * 2];
      q[1] = pose[from[i] * 2 + 1];
      q[2] = 1;
    } else if (!parts.head.empty()) {
      const float* p = &parts.head[(t * formats::kHeadPoints + from[i] - kJoints) * 3];
      q[0] = p[0], q[1] = p[1], q[2] = p[2];
    }
  }
  PartFrame(parts.hand_left, formats::kHandPoints, t, &out->hand_left);
  PartFrame(parts.hand_right, formats::kHandPoints, t, &out->hand_right);
  PartFrame(parts.face, parts.face_points, t, &out->face);
}

// The lower ankle's y of a pose [15, 2] (larger: nearer the camera).
float FeetY(const float* pose) { return std::max(pose[kLAnkle * 2 + 1], pose[kRAnkle * 2 + 1]); }

// Frame t of a scene: everyone in it, back to front; `colours`: person k's EDN colour set.
void DrawScene(const RenderJob& job, int64_t t, const render::Canvas& canvas,
               const std::vector<std::array<cv::Vec3b, kJoints>>& colours,
               std::vector<render::OpenPosePose>* people, cv::Mat* image) {
  std::vector<std::pair<float, int>> order;  // (feet y, person)
  for (size_t k = 0; k < job.scene.size(); ++k) {
    const ScenePersonPoses& p = job.scene[k];
    const int64_t i = t - p.first_frame;
    if (i < 0 || i >= p.frames) continue;
    order.emplace_back(FeetY(&p.poses[i * kJoints * 2]), static_cast<int>(k));
  }
  std::sort(order.begin(), order.end());
  if (job.format == LabelFormat::kOpenPose) {
    people->resize(order.size());
    for (size_t n = 0; n < order.size(); ++n) {
      const ScenePersonPoses& p = job.scene[order[n].second];
      const int64_t i = t - p.first_frame;
      OpenPoseFrame(&p.poses[i * kJoints * 2], p.parts, i, &(*people)[n]);
    }
    render::RenderOpenPoseFrame(*people, canvas, {}, image);
    return;
  }
  const bool class_index = job.format == LabelFormat::kClassIndex;
  render::BlankLabelMap(canvas, class_index, image);
  for (const auto& [feet, k] : order) {
    const ScenePersonPoses& p = job.scene[k];
    const float* pose = &p.poses[(t - p.first_frame) * kJoints * 2];
    if (class_index) {
      render::DrawClassIndexPerson(pose, canvas, k, image);
    } else {
      render::DrawEdnPerson(pose, canvas, colours[k], image);
    }
  }
}

}  // namespace

absl::Status RenderFrames(const RenderJob& job, const CallContext& call, std::string* png,
                          const std::function<bool(int64_t t)>& write) {
  const render::Canvas canvas = render::CanvasFor(job.frame_w, job.frame_h, job.out_w, job.out_h);
  // Reused for every frame: under many concurrent renders, per-frame images fragment the heap
  // (glibc raises its mmap threshold after the first large free, so they stay resident).
  cv::Mat image;
  render::OpenPosePose whole_body;           // kOpenPose's frame, its buffers reused
  std::vector<render::OpenPosePose> people;  // a scene's, reused
  // A scene's EDN colour sets, made once (each is a colour conversion per joint).
  std::vector<std::array<cv::Vec3b, kJoints>> colours;
  if (job.format == LabelFormat::kEdn) {
    for (size_t k = 0; k < job.scene.size(); ++k) {
      colours.push_back(render::EdnColourSet(static_cast<int>(k)));
    }
  }
  for (int64_t t = 0; t < job.frames; ++t) {
    if (call.is_cancelled && call.is_cancelled()) {
      return absl::CancelledError(
          absl::StrCat("cancelled by the client after ", t, " of ", job.frames, " frames"));
    }
    if (absl::Now() > call.deadline) {
      return absl::DeadlineExceededError(
          absl::StrCat("deadline passed after ", t, " of ", job.frames, " frames"));
    }
    const float* pose = job.scene.empty() ? &job.poses[t * kJoints * 2] : nullptr;
    if (!job.scene.empty()) {
      DrawScene(job, t, canvas, colours, &people, &image);
    } else if (job.format == LabelFormat::kClassIndex) {
      render::RenderClassIndexMap(pose, canvas, &image);
    } else if (job.format == LabelFormat::kOpenPose) {
      OpenPoseFrame(pose, job.parts, t, &whole_body);
      render::RenderOpenPoseFrame(whole_body, canvas, {}, &image);
    } else {
      render::RenderEdnLabelMap(pose, canvas, &image);
    }
    if (auto s = render::EncodePngTo(image, png); !s.ok()) return s;
    if (!write(t)) {
      return absl::CancelledError(
          absl::StrCat("the client went away after ", t, " of ", job.frames, " frames"));
    }
  }
  return absl::OkStatus();
}

}  // namespace transmomo::server
