// RenderView's frame loop; see render_frames.h.
#include "server/handlers/render_frames.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "render/label_map.h"
#include "render/png.h"
#include "server/common/clip.h"
#include "server/handlers/yaw_projection.h"

namespace transmomo::server {

absl::StatusOr<RenderPoses> PosesToDraw(const Engine& engine, const PreparedClip* sequence,
                                        const RetargetPlan* plan, const std::vector<double>& yaws,
                                        const CallContext& call) {
  RenderPoses out;
  std::vector<float> joints3d;
  double base_yaw = 0;
  float yaw_axis_x = 0;
  int64_t frames = 0;
  if (sequence != nullptr) {
    frames = sequence->frames;
    out.fps = sequence->fps;
    out.filled_points = sequence->filled_points;
    if (yaws.empty()) {
      out.poses = sequence->xy;
    } else {
      auto codes = engine.Encode(*sequence, /*structure_only=*/false, call);
      if (!codes.ok()) return codes.status();
      auto decoded = engine.Decode(*codes, 0, call);
      if (!decoded.ok()) return decoded.status();
      joints3d = std::move(decoded->joints3d);
      yaw_axis_x = codes->placement.start_x;
    }
  } else {
    frames = plan->source.frames;  // a retarget has the source's length
    auto r = RunRetarget(engine, *plan, call);
    if (!r.ok()) return r.status();
    out.fps = r->fps;
    out.filled_points = r->source_filled;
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
  return out;
}

absl::Status RenderFrames(const RenderJob& job, const CallContext& call, std::string* png,
                          const std::function<bool(int64_t t)>& write) {
  const render::Canvas canvas = render::CanvasFor(job.frame_w, job.frame_h, job.out_w, job.out_h);
  // Reused for every frame: under many concurrent renders, per-frame images fragment the heap
  // (glibc raises its mmap threshold after the first large free, so they stay resident).
  cv::Mat image;
  for (int64_t t = 0; t < job.frames; ++t) {
    if (call.is_cancelled && call.is_cancelled()) {
      return absl::CancelledError(
          absl::StrCat("cancelled by the client after ", t, " of ", job.frames, " frames"));
    }
    if (absl::Now() > call.deadline) {
      return absl::DeadlineExceededError(
          absl::StrCat("deadline passed after ", t, " of ", job.frames, " frames"));
    }
    const float* pose = &job.poses[t * kJoints * 2];
    if (job.format == LabelFormat::kClassIndex) {
      render::RenderClassIndexMap(pose, canvas, &image);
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
