// RenderView's work on plain C++ types, without gRPC or protobuf: the poses to draw (a clip's,
// or a retarget's, optionally turned per frame), then the frame loop: one label map per frame
// drawn and PNG-encoded, handed to the caller's writer in order, with the call's cancellation
// and deadline checked before every frame.
#ifndef TRANSMOMO_SERVER_HANDLERS_RENDER_FRAMES_H_
#define TRANSMOMO_SERVER_HANDLERS_RENDER_FRAMES_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/engine/engine.h"
#include "server/handlers/retarget_runner.h"

namespace transmomo::server {

// The label map's format (transmomo.v1.LabelFormat without UNSPECIFIED; render/label_map.h,
// render/openpose_drawing.h).
enum class LabelFormat { kEdn, kClassIndex, kOpenPose };

// What RenderView draws, frame by frame: a clip's own cleaned 2D, or the result of a
// retarget plan, and with turntable `yaws` (radians, spread over the frames: TurntableYaw) the
// 3D of either (a clip's own reconstruction) turned per frame and projected.
struct RenderPoses {
  std::vector<float> poses;        // (frames, 15, 2), pixels of the clip's or target's frame
  std::vector<double> frame_yaws;  // per frame: the projection's yaw in radians
  double fps = 0;
  CleaningReport cleaning;  // of the clip (the retarget's source)
  // The eyes, ears, feet, hands and face of the clip (or the retarget's source) carried onto
  // `poses` (pose/part_transfer.h); every part empty when it has none.
  formats::BodyParts parts;
};
// Exactly one of `sequence` and `plan` is set; at most one yaw per frame.
absl::StatusOr<RenderPoses> PosesToDraw(const Engine& engine, const PreparedClip* sequence,
                                        const RetargetPlan* plan, const std::vector<double>& yaws,
                                        const CallContext& call);

// One person of a scene to draw: their poses from `first_frame` on.
struct ScenePersonPoses {
  int64_t first_frame = 0;
  int64_t frames = 0;
  std::vector<float> poses;  // (frames, 15, 2), pixels of the job's frame
  formats::BodyParts parts;  // beside `poses`; drawn by kOpenPose only
};

struct RenderJob {
  std::vector<float> poses;  // (frames, 15, 2), pixels of a frame_w x frame_h frame
  formats::BodyParts parts;  // beside `poses`, same pixels; drawn by kOpenPose only
  // A scene instead of `poses`: everyone in each frame they are in, back to front (the one
  // whose lower ankle is higher in the frame first), person k of `scene` in EDN colour set k or
  // class values 14 k + i + 1 (render/label_map.h), OpenPose in DWPose's order.
  std::vector<ScenePersonPoses> scene;
  int64_t frames = 0;
  int frame_w = 0, frame_h = 0;  // the poses' frame
  int out_w = 0, out_h = 0;      // the PNGs' size (the frame scaled to fit, centred)
  LabelFormat format = LabelFormat::kEdn;
};

// Draws and encodes frame t into *png, then calls write(t); a false return means the reader
// went away: CANCELLED ("the client went away after t of N frames"). CANCELLED or
// DEADLINE_EXCEEDED when `call` says so before a frame. One image and one PNG buffer serve the
// whole stream (no per-frame allocation of an out_w x out_h image).
absl::Status RenderFrames(const RenderJob& job, const CallContext& call, std::string* png,
                          const std::function<bool(int64_t t)>& write);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_RENDER_FRAMES_H_
