// libFuzzer target "coco_results": COCO keypoint results arrays (formats/coco_results.h), as
// `transmomo` reads a Detectron2 / MMPose results file. Input: an optional options line
// "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the file's bytes. An accepted file
// must give a valid coco17 clip with confidences in [0, 1]; a refused one INVALID_ARGUMENT.
#include "formats/coco_results.h"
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
  (void)formats::LooksLikeCocoResults(j);
  absl::StatusOr<formats::KeypointClip> clip = formats::ParseCocoResults(j, "fuzz.json", options);
  if (clip.ok()) {
    fuzz::CheckKeypointClip(*clip, formats::KeypointLayout::kCoco17, /*confidence_01=*/true);
  } else {
    fuzz::CheckReaderRefusal(clip.status());
  }
  fuzz::SetOutcome(clip.ok());
  return 0;
}
