// libFuzzer target "coco_results": COCO keypoint results arrays (formats/coco_results.h), as
// `transmomo` reads a Detectron2 / MMPose results file. Input: an optional options line
// "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the file's bytes. An accepted file
// must give a valid coco17 clip with confidences in [0, 1]; a refused one INVALID_ARGUMENT.
#include "formats/coco_results.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace formats = transmomo::formats;
  return transmomo::fuzz::FuzzJsonKeypointReader(data, size, formats::LooksLikeCocoResults,
                                                 formats::ParseCocoResults,
                                                 formats::KeypointLayout::kCoco17);
}
