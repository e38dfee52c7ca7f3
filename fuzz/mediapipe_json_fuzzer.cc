// libFuzzer target "mediapipe_json": MediaPipe Pose landmark dumps (formats/mediapipe_json.h).
// Input: an optional options line "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the
// file's bytes. An accepted file must give a valid mediapipe33 clip with confidences in [0, 1]
// (no frames for an empty "frames" list); a refused one INVALID_ARGUMENT.
#include "formats/mediapipe_json.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace formats = transmomo::formats;
  return transmomo::fuzz::FuzzJsonKeypointReader(
      data, size, formats::LooksLikeMediaPipe, formats::ParseMediaPipeJson,
      formats::KeypointLayout::kMediaPipe33, /*min_frames=*/0);
}
