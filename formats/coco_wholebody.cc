// COCO-WholeBody results arrays; see coco_wholebody.h.
#include "formats/coco_wholebody.h"

#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/coco_results.h"
#include "formats/json_numbers.h"
#include "formats/keypoint_layouts.h"
#include "formats/person_parts.h"

namespace transmomo::formats {
namespace {

constexpr int kBodyPoints = 17;
constexpr size_t kAllNumbers = kWholeBodyPoints * 3;

// The parts in WholeBody order after the body, with their keys in the split form.
struct PartRange {
  const char* key;
  int first, points;
};
constexpr PartRange kParts[] = {{"foot_kpts", 17, kFootPoints},
                                {"face_kpts", 23, kFacePoints},
                                {"lefthand_kpts", 91, kHandPoints},
                                {"righthand_kpts", 112, kHandPoints}};

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

// An entry's 133 points (399 numbers), from "keypoints" alone or from the split form.
absl::StatusOr<std::vector<float>> WholeBodyNumbers(const nlohmann::json& e,
                                                    const std::string& where) {
  if (!e.contains("keypoints") || !e["keypoints"].is_array()) {
    return absl::InvalidArgumentError(where + " has no keypoints array");
  }
  const nlohmann::json& k = e["keypoints"];
  if (k.size() == kAllNumbers) return JsonNumbers(k, where, "keypoints");
  if (k.size() != kBodyPoints * 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        where, " has ", k.size(),
        " keypoint numbers; COCO-WholeBody needs 399 (133 x [x, y, c]), or 51 (the body) with "
        "foot_kpts, face_kpts, lefthand_kpts and righthand_kpts"));
  }
  absl::StatusOr<std::vector<float>> out = JsonNumbers(k, where, "keypoints");
  if (!out.ok()) return out.status();
  for (const PartRange& part : kParts) {
    if (!e.contains(part.key) || !e[part.key].is_array()) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, " has 51 keypoint numbers (the body) but no ", part.key,
          " array; COCO-WholeBody needs 399 numbers in keypoints, or all of foot_kpts, "
          "face_kpts, lefthand_kpts and righthand_kpts beside the body"));
    }
    const nlohmann::json& a = e[part.key];
    if (a.size() != static_cast<size_t>(part.points) * 3) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": ", part.key, " has ", a.size(),
                                                     " numbers; expected ", part.points * 3, " (",
                                                     part.points, " x [x, y, c])"));
    }
    absl::StatusOr<std::vector<float>> numbers = JsonNumbers(a, where, part.key);
    if (!numbers.ok()) return numbers.status();
    out->insert(out->end(), numbers->begin(), numbers->end());
  }
  return out;
}

std::vector<float> Slice(const std::vector<float>& all, int first, int points) {
  return std::vector<float>(all.begin() + first * 3, all.begin() + (first + points) * 3);
}

// A COCO-17 clip of one person as BODY_25 with its feet, hands and face: parts[f][chosen[f]].
KeypointClip WholeBody(KeypointClip coco17, const std::vector<FrameParts>& parts,
                       const std::vector<int>& chosen) {
  BodyParts tracked = TrackedParts(parts, chosen);
  tracked.head = PartsOfBody(KeypointLayout::kCoco17, coco17.frames, coco17.data.data()).head;
  const std::vector<float> ours =
      ToTransmomo15(KeypointLayout::kCoco17, coco17.frames, coco17.data.data());
  KeypointClip clip = std::move(coco17);
  clip.layout = KeypointLayout::kBody25;
  clip.data = AssembleBody25(clip.frames, ours.data(), tracked);
  SetHandsAndFace(tracked, &clip);
  return clip;
}

}  // namespace

bool LooksLikeCocoWholeBody(const nlohmann::json& j) {
  if (!j.is_array() || j.empty() || !j.front().is_object()) return false;
  const nlohmann::json& e = j.front();
  if (!e.contains("keypoints") || !e["keypoints"].is_array()) return false;
  if (e["keypoints"].size() == kAllNumbers) return true;
  for (const PartRange& part : kParts) {
    if (e.contains(part.key)) return true;
  }
  return false;
}

absl::StatusOr<KeypointClip> ParseCocoWholeBody(const nlohmann::json& j, const std::string& origin,
                                                const ReadOptions& options) {
  if (options.layout && *options.layout != KeypointLayout::kBody25) {
    return Bad(origin, absl::StrCat("COCO-WholeBody results are read as body25 (with hands and "
                                    "face), not ",
                                    LayoutName(*options.layout)));
  }
  absl::StatusOr<std::vector<Candidates>> frames = CocoResultFrames(j, origin, WholeBodyNumbers);
  if (!frames.ok()) return frames.status();
  // Tracking follows the body; the parts go with the body chosen.
  std::vector<Candidates> bodies(frames->size());
  std::vector<FrameParts> parts(frames->size());
  for (size_t f = 0; f < frames->size(); ++f) {
    for (const std::vector<float>& all : (*frames)[f]) {
      bodies[f].push_back(Slice(all, 0, kBodyPoints));
      PersonParts p;
      p.feet = Slice(all, kParts[0].first, kParts[0].points);
      p.face = Slice(all, kParts[1].first, kParts[1].points);
      p.hand_left = Slice(all, kParts[2].first, kParts[2].points);
      p.hand_right = Slice(all, kParts[3].first, kParts[3].points);
      parts[f].push_back(std::move(p));
    }
  }
  std::vector<int> chosen;
  std::vector<std::vector<int>> chosen_by_track;
  absl::StatusOr<KeypointClip> coco17 =
      ClipFromCandidates(KeypointLayout::kCoco17, bodies, options, &chosen, &chosen_by_track);
  if (!coco17.ok()) return coco17.status();
  KeypointClip clip = WholeBody(*std::move(coco17), parts, chosen);
  SetRateAndFrameSizeWithParts(options, &clip);
  for (size_t k = 0; k < clip.everyone.size(); ++k) {
    KeypointClip& one = clip.everyone[k];
    one = WholeBody(std::move(one), PartsOfFrames(parts, clip.people[k].first_frame, one.frames),
                    chosen_by_track[k]);
    one.width = clip.width, one.height = clip.height;
  }
  return clip;
}

}  // namespace transmomo::formats
