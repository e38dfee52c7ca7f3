// libFuzzer target "keypoint_file": formats::ParseKeypointBytes (formats/keypoint_file.h), the
// reader of any keypoint file from its bytes: our format "transmomo.keypoints/1", the detector
// JSON formats (POSE_KEYPOINT, COCO-WholeBody, COCO, an OpenPose frame, MediaPipe), NumPy .npy
// and tar archives of OpenPose frame files, told apart by content. Input: an optional options
// line "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the file's bytes.
//
// Invariants: a refusal is INVALID_ARGUMENT; an accepted clip passes ValidateClip, keeps its
// counters within its frames and converts to our 15 joints; an accepted clip in our format
// with finite numbers survives a round trip through TransmomoJson (what `transmomo convert`
// writes) with its layout, frame count and frame.
#include <cmath>

#include "formats/keypoint_file.h"
#include "formats/transmomo_json.h"
#include "fuzz/fuzz_support.h"

namespace {

bool AllFinite(const transmomo::formats::KeypointClip& clip) {
  if (!std::isfinite(clip.fps)) return false;
  for (float v : clip.data) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace formats = transmomo::formats;
  std::string_view input = fuzz::AsText(data, size);
  const formats::ReadOptions options = fuzz::TakeOptionsLine(&input);
  absl::StatusOr<formats::KeypointClip> clip =
      formats::ParseKeypointBytes(input, "fuzz.bin", options);
  if (!clip.ok()) {
    fuzz::CheckReaderRefusal(clip.status());
    fuzz::SetOutcome(false);
    return 0;
  }
  fuzz::CheckKeypointClip(*clip, clip->layout, /*confidence_01=*/false, /*min_frames=*/0);
  nlohmann::json j;
  if (fuzz::ParseJson(input, &j) && j.is_object() && j.contains("format") && AllFinite(*clip)) {
    const std::string written = formats::TransmomoJson(*clip).dump();
    nlohmann::json again;
    FUZZ_CHECK(fuzz::ParseJson(written, &again), written);
    absl::StatusOr<formats::KeypointClip> back = formats::ParseTransmomoJson(again, "written.json");
    FUZZ_CHECK(back.ok(), back.status().ToString());
    FUZZ_CHECK(back->layout == clip->layout && back->frames == clip->frames &&
                   back->width == clip->width && back->height == clip->height,
               "round trip changed the clip");
  }
  fuzz::SetOutcome(true);
  return 0;
}
