// libFuzzer target "clip_json": the JSON keypoint files of the `transmomo` CLI
// (client/cli/clip_io.h): ParseAnyClipJson, the step of LoadClip after the file is read, which
// takes our format "transmomo.keypoints/1" and dispatches COCO results, OpenPose frames and
// MediaPipe dumps to formats/. Input: an optional options line "@ WIDTH HEIGHT FPS PERSON LAYOUT"
// (fuzz_support.h), then the file's bytes.
//
// Invariants: a refusal is INVALID_ARGUMENT; an accepted clip passes ValidateClip and converts
// to our 15 joints; an accepted clip in our format with finite numbers survives a round trip
// through ClipToJson (what `transmomo convert` writes) with its layout, frame count and frame.
#include <cmath>

#include "client/cli/clip_io.h"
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
  namespace client = transmomo::client;
  std::string_view input = fuzz::AsText(data, size);
  const transmomo::formats::ReadOptions read = fuzz::TakeOptionsLine(&input);
  client::LoadOptions options;
  options.width = read.width, options.height = read.height, options.fps = read.fps;
  options.person = read.tracking.person;
  if (read.layout) options.layout = transmomo::formats::LayoutName(*read.layout);
  nlohmann::json j;
  if (!fuzz::ParseJson(input, &j)) {
    fuzz::SetOutcome(false);
    return 0;
  }
  absl::StatusOr<transmomo::formats::KeypointClip> clip =
      client::ParseAnyClipJson(j, "fuzz.json", options);
  if (!clip.ok()) {
    fuzz::CheckReaderRefusal(clip.status());
    fuzz::SetOutcome(false);
    return 0;
  }
  const absl::Status valid = transmomo::formats::ValidateClip(*clip);
  FUZZ_CHECK(valid.ok(), valid.ToString());
  const transmomo::formats::KeypointClip ours = transmomo::formats::ToOurJoints(*clip);
  FUZZ_CHECK(ours.layout == transmomo::formats::KeypointLayout::kTransmomo15 &&
                 ours.frames == clip->frames &&
                 ours.data.size() == static_cast<size_t>(clip->frames) * 15 * 3,
             "ToOurJoints");
  if (j.is_object() && j.contains("format") && AllFinite(*clip)) {
    const std::string written = client::ClipToJson(*clip).dump();
    nlohmann::json again;
    FUZZ_CHECK(fuzz::ParseJson(written, &again), written);
    absl::StatusOr<transmomo::formats::KeypointClip> back =
        client::ParseClipJson(again, "written.json");
    FUZZ_CHECK(back.ok(), back.status().ToString());
    FUZZ_CHECK(back->layout == clip->layout && back->frames == clip->frames &&
                   back->width == clip->width && back->height == clip->height,
               "round trip changed the clip");
  }
  fuzz::SetOutcome(true);
  return 0;
}
