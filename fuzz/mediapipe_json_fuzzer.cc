// libFuzzer target "mediapipe_json": MediaPipe Pose landmark dumps (formats/mediapipe_json.h).
// Input: an optional options line "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the
// file's bytes. An accepted file must give a valid mediapipe33 clip with confidences in [0, 1]
// (no frames for an empty "frames" list); a refused one INVALID_ARGUMENT.
#include "formats/mediapipe_json.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace formats = transmomo::formats;
  std::string_view input = fuzz::AsText(data, size);
  const formats::ReadOptions options = fuzz::TakeOptionsLine(&input);
  nlohmann::json j;
  if (!fuzz::ParseJson(input, &j)) {
    fuzz::SetOutcome(false);
    return 0;
  }
  (void)formats::LooksLikeMediaPipe(j);
  absl::StatusOr<formats::KeypointClip> clip = formats::ParseMediaPipeJson(j, "fuzz.json", options);
  if (clip.ok()) {
    fuzz::CheckKeypointClip(*clip, formats::KeypointLayout::kMediaPipe33, /*confidence_01=*/true,
                            /*min_frames=*/0);
  } else {
    fuzz::CheckReaderRefusal(clip.status());
  }
  fuzz::SetOutcome(clip.ok());
  return 0;
}
