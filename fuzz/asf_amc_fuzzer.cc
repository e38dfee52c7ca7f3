// libFuzzer target "asf_amc": Acclaim ASF skeletons and AMC motions
// (mocap/asf_amc_reader.h) all the way to the training clip: ParseAsf, ParseAmc,
// AsfAmcToMotionClip and MotionClipToClip15. Input: the ASF file, a line "---", the AMC file
// (fuzz_support.h; without the line, only the ASF is read).
//
// Invariants: parse refusals are INVALID_ARGUMENT naming the file; an accepted skeleton has
// parents before children; an accepted motion has values_per_frame values per frame and one
// start column per segment within the row; later refusals are INVALID_ARGUMENT, UNIMPLEMENTED
// or NOT_FOUND; a Clip15 has 15 x 3 finite positions per frame.
#include "fuzz/fuzz_support.h"
#include "fuzz/mocap_fuzz_support.h"
#include "mocap/asf_amc_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace mocap = transmomo::mocap;
  fuzz::SetOutcome(false);
  const std::vector<std::string_view> parts = fuzz::SplitParts(fuzz::AsText(data, size));
  absl::StatusOr<mocap::AsfSkeleton> asf = mocap::ParseAsf(fuzz::ToAbsl(parts[0]), "fuzz.asf");
  if (!asf.ok()) {
    fuzz::CheckFileRefusal(asf.status(), "fuzz.asf");
    return 0;
  }
  for (size_t b = 0; b < asf->bones.size(); ++b) {
    FUZZ_CHECK(asf->bones[b].parent >= -1 && asf->bones[b].parent < static_cast<int>(b),
               absl::StrCat("bone ", b, " parent ", asf->bones[b].parent));
  }
  if (parts.size() < 2) {
    fuzz::SetOutcome(true);
    return 0;
  }
  absl::StatusOr<mocap::AmcMotion> amc = mocap::ParseAmc(fuzz::ToAbsl(parts[1]), *asf, "fuzz.amc");
  if (!amc.ok()) {
    fuzz::CheckFileRefusal(amc.status(), "fuzz.amc");
    return 0;
  }
  FUZZ_CHECK(amc->values.size() == static_cast<size_t>(amc->num_frames) * amc->values_per_frame,
             absl::StrCat(amc->values.size(), " values"));
  FUZZ_CHECK(amc->column_of_segment.size() == asf->bones.size() + 1, "segments");
  for (int column : amc->column_of_segment) {
    FUZZ_CHECK(column >= 0 && column <= amc->values_per_frame, absl::StrCat("column ", column));
  }
  absl::StatusOr<mocap::MotionClip> clip = mocap::AsfAmcToMotionClip(*asf, *amc);
  if (!clip.ok()) {
    fuzz::CheckLaterRefusal(clip.status());
    return 0;
  }
  fuzz::SetOutcome(fuzz::CheckClip15(*clip));
  return 0;
}
