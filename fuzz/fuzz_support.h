// What the libFuzzer targets of fuzz/ share: FUZZ_CHECK (an invariant of a parser's result,
// reported and aborted on, so that libFuzzer and the replay driver see a crash), the outcome of
// the last input (accepted or refused; tests/fuzz/replay_main.cc checks it against the file
// names of the regression folders), the optional "@ ..." options line of the keypoint-file
// targets, the splitting of multi-file inputs at "---" lines, and the whole body of the
// single-file JSON reader targets. Header-only: each target is
// one .cc file built twice, by fuzz/CMakeLists.txt (clang, libFuzzer) and tests/fuzz (replay).
#ifndef TRANSMOMO_FUZZ_FUZZ_SUPPORT_H_
#define TRANSMOMO_FUZZ_FUZZ_SUPPORT_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "formats/keypoint_clip.h"
#include "formats/keypoint_layouts.h"

// Every target defines this (the libFuzzer entry point; also called by the replay driver).
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

#define FUZZ_CHECK(cond, what)                                                              \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed: %s\n", __FILE__, __LINE__, #cond, \
                   std::string(what).c_str());                                              \
      std::abort();                                                                         \
    }                                                                                       \
  } while (false)

namespace transmomo::fuzz {

// What the target made of the last input.
enum class Outcome { kNone, kAccepted, kRefused };
inline Outcome last_outcome = Outcome::kNone;

inline void SetOutcome(bool accepted) {
  last_outcome = accepted ? Outcome::kAccepted : Outcome::kRefused;
}

inline std::string_view AsText(const uint8_t* data, size_t size) {
  return std::string_view(reinterpret_cast<const char*>(data), size);
}

// Debian's Abseil has its own absl::string_view (not std::string_view).
inline absl::string_view ToAbsl(std::string_view s) {
  return absl::string_view(s.data(), s.size());
}

// The reader options of an input that starts with the line
//   "@ WIDTH HEIGHT FPS PERSON LAYOUT"   (LAYOUT a layout name or "auto"; any field may be
// left off from the right), which is removed from `*input`; ReadOptions{} without the line.
// Invalid values are passed on as they are (negative person, zero fps, ...): the readers
// must refuse them.
inline formats::ReadOptions TakeOptionsLine(std::string_view* input) {
  formats::ReadOptions options;
  if (input->empty() || input->front() != '@') return options;
  const size_t eol = input->find('\n');
  const std::string_view line = input->substr(1, eol == std::string_view::npos ? eol : eol - 1);
  *input = eol == std::string_view::npos ? std::string_view() : input->substr(eol + 1);
  const std::vector<absl::string_view> fields =
      absl::StrSplit(ToAbsl(line), ' ', absl::SkipWhitespace());
  if (fields.size() > 0) (void)absl::SimpleAtoi(fields[0], &options.width);
  if (fields.size() > 1) (void)absl::SimpleAtoi(fields[1], &options.height);
  if (fields.size() > 2) (void)absl::SimpleAtod(fields[2], &options.fps);
  if (fields.size() > 3) (void)absl::SimpleAtoi(fields[3], &options.tracking.person);
  if (fields.size() > 4 && fields[4] != "auto") {
    options.layout = formats::LayoutFromName(std::string_view(fields[4].data(), fields[4].size()));
  }
  return options;
}

// The parts of `input` between lines that are exactly "---" (one part without such a line).
inline std::vector<std::string_view> SplitParts(std::string_view input) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  for (size_t at = 0; (at = input.find("---", at)) != std::string_view::npos; at += 3) {
    const bool line_start = at == 0 || input[at - 1] == '\n';
    const bool line_end = at + 3 == input.size() || input[at + 3] == '\n';
    if (!line_start || !line_end) continue;
    parts.push_back(input.substr(start, at - start));
    start = at + 3 == input.size() ? at + 3 : at + 4;
  }
  parts.push_back(input.substr(start));
  return parts;
}

// JSON the way formats::ReadJsonFile reads it (nlohmann::json::parse); false for text that is
// not JSON (the readers' "not valid JSON" refusal).
inline bool ParseJson(std::string_view text, nlohmann::json* out) {
  *out = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  return !out->is_discarded();
}

// What every accepted detector clip must be (keypoint_clip.h): ValidateClip passes, the layout
// is `layout`, the frame counters are within the clip, ToOurJoints gives 15 joints per frame.
// `confidence_01`: the reader promises confidences in [0, 1]; `min_frames`: 1 for readers that
// refuse empty files, 0 for those that give an empty clip (MediaPipe's "frames": []).
inline void CheckKeypointClip(const formats::KeypointClip& clip, formats::KeypointLayout layout,
                              bool confidence_01, int64_t min_frames = 1) {
  const absl::Status valid = formats::ValidateClip(clip);
  FUZZ_CHECK(valid.ok(), valid.ToString());
  FUZZ_CHECK(clip.layout == layout, formats::LayoutName(clip.layout));
  FUZZ_CHECK(clip.frames >= min_frames, absl::StrCat("frames ", clip.frames));
  FUZZ_CHECK(clip.untracked_frames >= 0 && clip.untracked_frames <= clip.frames,
             absl::StrCat("untracked_frames ", clip.untracked_frames));
  FUZZ_CHECK(clip.multi_person_frames >= 0 && clip.multi_person_frames <= clip.frames,
             absl::StrCat("multi_person_frames ", clip.multi_person_frames));
  if (confidence_01) {
    for (size_t i = 2; i < clip.data.size(); i += 3) {
      FUZZ_CHECK(clip.data[i] >= 0 && clip.data[i] <= 1, absl::StrCat("confidence ", clip.data[i]));
    }
  }
  const formats::KeypointClip ours = formats::ToOurJoints(clip);
  FUZZ_CHECK(ours.layout == formats::KeypointLayout::kTransmomo15, "ToOurJoints layout");
  FUZZ_CHECK(
      ours.frames == clip.frames && ours.data.size() == static_cast<size_t>(clip.frames) * 15 * 3,
      "ToOurJoints size");
}

// A refusal of a reader: INVALID_ARGUMENT (never a crash, an exception or another code; the
// messages name the file except for the tracking and options errors of ClipFromCandidates).
inline void CheckReaderRefusal(const absl::Status& s) {
  FUZZ_CHECK(s.code() == absl::StatusCode::kInvalidArgument, s.ToString());
}

// A refusal of a reader whose message starts with the name of the file it read, `origin`.
inline void CheckFileRefusal(const absl::Status& s, std::string_view origin) {
  CheckReaderRefusal(s);
  FUZZ_CHECK(s.message().substr(0, origin.size()) == ToAbsl(origin), s.ToString());
}

// The whole of a target for a reader of one JSON keypoint file (coco_results, mediapipe_json):
// the options line, then the JSON (text that is not JSON is refused), `looks_like(j)` (must
// not crash) and `parse(j, "fuzz.json", options)`, whose clip must pass CheckKeypointClip in
// `layout` with confidences in [0, 1] and at least `min_frames` frames, and whose refusal
// must pass CheckReaderRefusal.
template <typename LooksLike, typename Parse>
int FuzzJsonKeypointReader(const uint8_t* data, size_t size, LooksLike looks_like, Parse parse,
                           formats::KeypointLayout layout, int64_t min_frames = 1) {
  std::string_view input = AsText(data, size);
  const formats::ReadOptions options = TakeOptionsLine(&input);
  nlohmann::json j;
  if (!ParseJson(input, &j)) {
    SetOutcome(false);
    return 0;
  }
  (void)looks_like(j);
  absl::StatusOr<formats::KeypointClip> clip = parse(j, "fuzz.json", options);
  if (clip.ok()) {
    CheckKeypointClip(*clip, layout, /*confidence_01=*/true, min_frames);
  } else {
    CheckReaderRefusal(clip.status());
  }
  SetOutcome(clip.ok());
  return 0;
}

}  // namespace transmomo::fuzz

#endif  // TRANSMOMO_FUZZ_FUZZ_SUPPORT_H_
