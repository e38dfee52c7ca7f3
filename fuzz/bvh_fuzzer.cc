// libFuzzer target "bvh": Biovision BVH files (mocap/bvh_reader.h) all the way to the
// training clip: ParseBvh, BvhToMotionClip (FK setup, position-channel mode detection) and
// MotionClipToClip15 (15-joint mapping, FK of every frame, resampling to 30 fps). Input: the
// file's bytes.
//
// Invariants: a parse refusal is INVALID_ARGUMENT naming the file; an accepted file has one
// row of num_channels values per declared frame, parents before children and channel columns
// within the row; later refusals are INVALID_ARGUMENT, UNIMPLEMENTED or NOT_FOUND (joints that
// cannot be mapped); a Clip15 has 15 x 3 finite positions per frame.
#include <cmath>

#include "fuzz/fuzz_support.h"
#include "fuzz/mocap_fuzz_support.h"
#include "mocap/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace mocap = transmomo::mocap;
  fuzz::SetOutcome(false);
  absl::StatusOr<mocap::BvhData> bvh =
      mocap::ParseBvh(fuzz::ToAbsl(fuzz::AsText(data, size)), "fuzz.bvh");
  if (!bvh.ok()) {
    fuzz::CheckFileRefusal(bvh.status(), "fuzz.bvh");
    return 0;
  }
  FUZZ_CHECK(bvh->values.size() == static_cast<size_t>(bvh->num_frames) * bvh->num_channels,
             absl::StrCat(bvh->values.size(), " values"));
  FUZZ_CHECK(bvh->frame_time_s > 0 && std::isfinite(bvh->frame_time_s), "frame time");
  FUZZ_CHECK(!bvh->joints.empty() && bvh->joints[0].parent == -1, "root");
  for (size_t i = 0; i < bvh->joints.size(); ++i) {
    const mocap::BvhJoint& joint = bvh->joints[i];
    FUZZ_CHECK(i == 0 || (joint.parent >= 0 && static_cast<size_t>(joint.parent) < i),
               absl::StrCat("joint ", i, " parent ", joint.parent));
    FUZZ_CHECK(joint.first_channel >= 0 && joint.first_channel + joint.channels.size() <=
                                               static_cast<size_t>(bvh->num_channels),
               absl::StrCat("joint ", i, " channels"));
  }
  absl::StatusOr<mocap::MotionClip> clip = mocap::BvhToMotionClip(*bvh);
  if (!clip.ok()) {
    fuzz::CheckLaterRefusal(clip.status());
    return 0;
  }
  FUZZ_CHECK(clip->num_frames == bvh->num_frames, "MotionClip frames");
  fuzz::SetOutcome(fuzz::CheckClip15(*clip));
  return 0;
}
