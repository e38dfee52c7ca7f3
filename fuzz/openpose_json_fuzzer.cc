// libFuzzer target "openpose_json": OpenPose JSON frame files (formats/openpose_reader.h), the
// way ReadOpenPoseFolder reads a folder: each file through ParseOpenPoseFrame, then all frames
// through ClipFromOpenPoseFrames (BODY_25 / BODY_25B detection, person tracking, frame size).
// Input: an optional options line "@ WIDTH HEIGHT FPS PERSON LAYOUT", then one or more frame
// files separated by lines "---" (fuzz_support.h). An accepted folder must give a valid clip of
// one frame per file in BODY_25, BODY_25B or COCO-18; a refusal is INVALID_ARGUMENT, and one
// of ParseOpenPoseFrame names the file.
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "formats/openpose_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = transmomo::fuzz;
  namespace formats = transmomo::formats;
  std::string_view input = fuzz::AsText(data, size);
  const formats::ReadOptions options = fuzz::TakeOptionsLine(&input);
  std::vector<formats::Candidates> frames;
  std::vector<std::string> origins;
  for (std::string_view part : fuzz::SplitParts(input)) {
    const std::string origin = absl::StrCat("f", origins.size(), "_keypoints.json");
    nlohmann::json j;
    if (!fuzz::ParseJson(part, &j)) {
      fuzz::SetOutcome(false);
      return 0;
    }
    (void)formats::LooksLikeOpenPoseFrame(j);
    absl::StatusOr<formats::Candidates> people = formats::ParseOpenPoseFrame(j, origin);
    if (!people.ok()) {
      fuzz::CheckFileRefusal(people.status(), origin);
      fuzz::SetOutcome(false);
      return 0;
    }
    for (const std::vector<float>& pose : *people) {
      FUZZ_CHECK(pose.size() == 75 || pose.size() == 54, absl::StrCat("pose of ", pose.size()));
    }
    frames.push_back(*std::move(people));
    origins.push_back(origin);
  }
  const formats::KeypointLayout variant = formats::DetectBody25Variant(frames);
  FUZZ_CHECK(
      variant == formats::KeypointLayout::kBody25 || variant == formats::KeypointLayout::kBody25B,
      formats::LayoutName(variant));
  absl::StatusOr<formats::KeypointClip> clip =
      formats::ClipFromOpenPoseFrames(frames, origins, options);
  if (clip.ok()) {
    FUZZ_CHECK(clip->frames == static_cast<int64_t>(frames.size()),
               absl::StrCat(clip->frames, " frames of ", frames.size(), " files"));
    const formats::KeypointLayout layout = clip->layout;
    FUZZ_CHECK(layout == formats::KeypointLayout::kBody25 ||
                   layout == formats::KeypointLayout::kBody25B ||
                   layout == formats::KeypointLayout::kCoco18,
               formats::LayoutName(layout));
    fuzz::CheckKeypointClip(*clip, layout, /*confidence_01=*/false);
  } else {
    fuzz::CheckReaderRefusal(clip.status());
  }
  fuzz::SetOutcome(clip.ok());
  return 0;
}
