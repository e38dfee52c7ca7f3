// A body of our 15 joints as its 14 limb lengths, and a motion moved onto another body: each
// frame keeps its limb directions, every limb takes the body's length, the pose is rebuilt from
// the mid-hip outward, and the root travels in proportion to the legs, the lowest ankle kept at
// its height above the ground scaled the same way (feet on the floor stay on it).
//
// Plain C++ (no LibTorch). Positions [frames, 15, 3] in metres, Y up, our joint order
// (model/skeleton.h); limb lengths in metres, in kLimbs order.
#ifndef TRANSMOMO_MOCAP_BODY_TRANSFER_H_
#define TRANSMOMO_MOCAP_BODY_TRANSFER_H_

#include <array>
#include <cstdint>
#include <vector>

#include "model/skeleton.h"

namespace transmomo::mocap {

struct Body15 {
  // Metres, kLimbs order. The two shoulder halves are equal, as are the two pelvis halves:
  // the neck and the mid-hip are the midpoints of the shoulders and of the hips.
  std::array<double, kNumLimbs> limb_lengths{};

  // Ankle-to-head path length (shin + thigh + pelvis half + spine + neck, sides averaged),
  // metres: the size measure of mocap::Clip15::ankle_to_head_m on our 15 joints.
  double AnkleToHead() const;
  // Thigh + shin, sides averaged, metres.
  double LegLength() const;
};

// The body of one pose [15, 3]: its limb lengths, the shoulder halves and the pelvis halves
// each set to the mean of the two sides.
Body15 BodyOfPose(const float* xyz);

// The body of a sequence [frames, 15, 3]: the median over frames of each limb's length, halves
// averaged as in BodyOfPose. frames >= 1.
Body15 MedianBody(const float* xyz, int64_t frames);

// The height of the ground under a sequence [frames, 15, 3]: its lowest ankle height (Y), metres.
double GroundHeight(const float* xyz, int64_t frames);

// Where a sequence stands and how it is sized, for TransferToBody.
struct SourceFrame {
  double ground_y = 0;    // GroundHeight of the whole clip
  double leg_length = 1;  // MedianBody(...).LegLength() of the whole clip
};

// `frames` poses of `xyz` [frames, 15, 3] on `body`, written to `out` [frames, 15, 3] (may not
// alias `xyz`): per frame, every limb direction kept and its length set to the body's, rebuilt
// from the mid-hip; the mid-hip's horizontal path from the first frame scaled by
// ratio = body leg length / source leg length; each frame lifted so that its lowest ankle is
// ratio x its height above `source.ground_y` (the ground stays where it was). A zero-length
// limb in the source keeps a zero direction (the child lands on its parent).
void TransferToBody(const float* xyz, int64_t frames, const SourceFrame& source, const Body15& body,
                    float* out);

// TransferToBody of a whole clip, its SourceFrame measured on the clip itself.
std::vector<float> TransferClipToBody(const std::vector<float>& xyz, int64_t frames,
                                      const Body15& body);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_BODY_TRANSFER_H_
