// What the mocap libFuzzer targets (bvh, asf_amc) share beyond fuzz_support.h: the invariants of
// the steps after parsing, from a MotionClip to the training clip (MotionClipToClip15).
#ifndef TRANSMOMO_FUZZ_MOCAP_FUZZ_SUPPORT_H_
#define TRANSMOMO_FUZZ_MOCAP_FUZZ_SUPPORT_H_

#include <cmath>
#include <cstddef>

#include "absl/status/status.h"
#include "fuzz/fuzz_support.h"
#include "mocap/clip_loader.h"

namespace transmomo::fuzz {

// A refusal after parsing (skeleton setup, joint mapping): INVALID_ARGUMENT, UNIMPLEMENTED or
// NOT_FOUND (joints that cannot be mapped).
inline void CheckLaterRefusal(const absl::Status& s) {
  FUZZ_CHECK(absl::IsInvalidArgument(s) || absl::IsUnimplemented(s) || absl::IsNotFound(s),
             s.ToString());
}

// MotionClipToClip15 of an accepted clip: a later refusal, or 15 x 3 finite positions per frame.
// True for an accepted Clip15.
inline bool CheckClip15(const mocap::MotionClip& clip) {
  absl::StatusOr<mocap::Clip15> clip15 = mocap::MotionClipToClip15(clip);
  if (!clip15.ok()) {
    CheckLaterRefusal(clip15.status());
    return false;
  }
  FUZZ_CHECK(clip15->num_frames >= 0 &&
                 clip15->positions.size() == static_cast<size_t>(clip15->num_frames) * 15 * 3,
             "Clip15 size");
  for (float v : clip15->positions) FUZZ_CHECK(std::isfinite(v), "Clip15 position not finite");
  return true;
}

}  // namespace transmomo::fuzz

#endif  // TRANSMOMO_FUZZ_MOCAP_FUZZ_SUPPORT_H_
