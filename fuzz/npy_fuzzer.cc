// libFuzzer target "npy": NumPy .npy joint arrays (formats/npy_reader.h). Input: an optional
// options line "@ WIDTH HEIGHT FPS PERSON LAYOUT" (fuzz_support.h), then the file's bytes.
// Runs ParseNpyArray (an accepted array holds exactly the product of its shape values) and
// ParseNpyClip (an accepted file gives a valid transmomo15 clip); refusals are INVALID_ARGUMENT
// naming the file.
#include <cstdint>

#include "formats/npy_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace formats = transmomo::formats;
  std::string_view input = fuzz::AsText(data, size);
  const formats::ReadOptions options = fuzz::TakeOptionsLine(&input);
  absl::StatusOr<formats::NpyArray> array = formats::ParseNpyArray(input, "fuzz.npy");
  if (array.ok()) {
    uint64_t count = 1;
    for (int64_t d : array->shape) {
      FUZZ_CHECK(d >= 0, absl::StrCat("dimension ", d));
      count *= static_cast<uint64_t>(d);
    }
    FUZZ_CHECK(array->values.size() == count,
               absl::StrCat(array->values.size(), " values for ", count));
  } else {
    fuzz::CheckReaderRefusal(array.status());
  }
  absl::StatusOr<formats::KeypointClip> clip = formats::ParseNpyClip(input, "fuzz.npy", options);
  if (clip.ok()) {
    FUZZ_CHECK(array.ok(), "a clip from an array ParseNpyArray refused");
    fuzz::CheckKeypointClip(*clip, formats::KeypointLayout::kTransmomo15,
                            /*confidence_01=*/false);
  } else {
    fuzz::CheckReaderRefusal(clip.status());
  }
  fuzz::SetOutcome(clip.ok());
  return 0;
}
