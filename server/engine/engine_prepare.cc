// Engine::Prepare: a clip's keypoints cleaned for the network (model/keypoint_preparation.h,
// whose header includes torch; no tensor operations run), and the parts of the clip it makes;
// see engine.h and server/types/clip.h.
#include <algorithm>
#include <utility>

#include "formats/keypoint_layouts.h"
#include "model/keypoint_preparation.h"
#include "model/track_repair.h"
#include "server/engine/engine.h"

namespace transmomo::server {

namespace {

// Exchanges left and right hands (arms) and feet (legs) in the frames where the cleaning undid
// a swap of the body's, so that they stay with their wrists and ankles.
void FollowExchanges(const std::vector<uint8_t>& exchanged, formats::BodyParts* parts) {
  constexpr int64_t kHand = formats::kHandPoints * 3, kFoot = formats::kFootPoints * 3;
  for (size_t f = 0; f < exchanged.size(); ++f) {
    if ((exchanged[f] & kArmsExchanged) && !parts->hand_left.empty() &&
        !parts->hand_right.empty()) {
      std::swap_ranges(parts->hand_left.begin() + f * kHand,
                       parts->hand_left.begin() + (f + 1) * kHand,
                       parts->hand_right.begin() + f * kHand);
    }
    if ((exchanged[f] & kLegsExchanged) && !parts->feet.empty()) {
      auto foot = parts->feet.begin() + f * kFoot;  // 0-2 the left foot, 3-5 the right
      std::swap_ranges(foot, foot + kFoot / 2, foot + kFoot / 2);
    }
  }
}

}  // namespace

formats::BodyParts PreparedClip::parts() const {
  formats::BodyParts parts = formats::PartsOfBody(pose.layout, pose.frames, pose.data.data());
  parts.hand_left = pose.hand_left;
  parts.hand_right = pose.hand_right;
  parts.face = pose.face;
  parts.face_points = pose.face_points;
  FollowExchanges(exchanged, &parts);
  return parts;
}

absl::StatusOr<PreparedClip> Engine::Prepare(formats::KeypointClip clip,
                                             const Cleaning& cleaning) const {
  const std::vector<float> ours =
      formats::ToTransmomo15(clip.layout, clip.frames, clip.data.data());  // [frames, 15, 3]
  Keypoints2d in;
  in.frames = clip.frames;
  in.xy.resize(static_cast<size_t>(clip.frames) * kJoints * 2);
  in.confidence.resize(static_cast<size_t>(clip.frames) * kJoints);
  for (int64_t i = 0; i < clip.frames * kJoints; ++i) {
    in.xy[2 * i] = ours[3 * i];
    in.xy[2 * i + 1] = ours[3 * i + 1];
    in.confidence[i] = ours[3 * i + 2];
  }
  PrepareOptions options = ServingPrepareOptions();
  if (cleaning.mode == Cleaning::Mode::kOff) {
    options.cleanup = PrepareOptions::Cleanup::kFillOnly;  // the points as detected
    options.fill_from_seen_joints = false;                 // gaps along each track, linearly
  } else if (cleaning.mode == Cleaning::Mode::kGaussian) {
    options.repair.lambda = 0;  // repairs and gaps only; the Gaussian smooths
    options.smoothing_sigma = cleaning.sigma;
  }
  options.min_body_height = kMinBodyHeightFraction * std::max(clip.width, clip.height);
  // Plain loops, no tensor operations; `in`'s coordinates become the result's.
  auto prepared = PrepareKeypointRows(std::move(in), options);
  if (!prepared.ok()) return prepared.status();
  PreparedClip out;
  out.pose = std::move(clip);
  out.xy = std::move(prepared->xy);
  out.cleaning.cleaning = cleaning;
  out.cleaning.filled_points = prepared->filled_points;
  out.cleaning.outliers_dropped = prepared->outliers_dropped;
  out.cleaning.swaps_undone = prepared->swaps_undone;
  out.exchanged = std::move(prepared->exchanged);
  return out;
}

}  // namespace transmomo::server
