// Whole-body parts of detected people and the tracked person's; see person_parts.h.
#include "formats/person_parts.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "formats/frame_size.h"
#include "formats/json_numbers.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

// Copies `from` ([n, 3]) into `to` ([n, 3], n = from.size() / 3 <= to's), missing points
// (0, 0, 0). True when a point was found.
bool CopyFound(const std::vector<float>& from, float* to) {
  bool any = false;
  for (size_t i = 0; i + 2 < from.size(); i += 3) {
    if (IsMissing(from[i], from[i + 1], from[i + 2])) continue;
    to[i] = from[i], to[i + 1] = from[i + 1], to[i + 2] = from[i + 2];
    any = true;
  }
  return any;
}

// One part of the chosen person over all frames: [frames, points, 3], or empty when no frame
// has a found point of it.
template <typename Field>
std::vector<float> Gather(const std::vector<FrameParts>& parts, const std::vector<int>& chosen,
                          int points, Field field) {
  const size_t frame_size = static_cast<size_t>(points) * 3;
  std::vector<float> out(chosen.size() * frame_size, 0.f);
  bool any = false;
  for (size_t f = 0; f < chosen.size() && f < parts.size(); ++f) {
    const int c = chosen[f];
    if (c < 0 || static_cast<size_t>(c) >= parts[f].size()) continue;
    const std::vector<float>& part = field(parts[f][c]);
    if (part.size() > frame_size) continue;  // a 70-point face never lands in a 68-point one
    any = CopyFound(part, out.data() + f * frame_size) || any;
  }
  if (!any) out.clear();
  return out;
}

}  // namespace

absl::StatusOr<std::vector<float>> ParsePartArray(const nlohmann::json& array,
                                                  const std::string& origin,
                                                  const std::string& field,
                                                  const std::vector<int>& point_counts) {
  if (array.is_null()) return std::vector<float>();
  if (!array.is_array()) {
    return absl::InvalidArgumentError(
        absl::StrCat(origin, ": ", field, " is ", array.type_name(), ", not an array of numbers"));
  }
  if (array.empty()) return std::vector<float>();
  const bool fits = std::any_of(point_counts.begin(), point_counts.end(),
                                [&](int n) { return array.size() == static_cast<size_t>(n) * 3; });
  if (!fits) {
    std::vector<std::string> expected;
    for (int n : point_counts) expected.push_back(absl::StrCat(n * 3, " (", n, " points)"));
    return absl::InvalidArgumentError(
        absl::StrCat(origin, ": ", field, " has ", array.size(), " numbers; expected ",
                     absl::StrJoin(expected, " or "), " of [x, y, c], or [] / null for none"));
  }
  return JsonNumbers(array, origin, field);
}

absl::StatusOr<PersonParts> ParseOpenPoseParts(const nlohmann::json& person,
                                               const std::string& origin, const std::string& who) {
  PersonParts parts;
  const struct {
    const char* key;
    std::vector<float>* out;
    std::vector<int> points;
  } fields[] = {{"hand_left_keypoints_2d", &parts.hand_left, {kHandPoints}},
                {"hand_right_keypoints_2d", &parts.hand_right, {kHandPoints}},
                {"face_keypoints_2d", &parts.face, {kFacePointsWithPupils, kFacePoints}}};
  for (const auto& field : fields) {
    if (!person.is_object() || !person.contains(field.key)) continue;
    absl::StatusOr<std::vector<float>> part =
        ParsePartArray(person[field.key], origin, absl::StrCat(who, ".", field.key), field.points);
    if (!part.ok()) return part.status();
    *field.out = *std::move(part);
  }
  return parts;
}

BodyParts TrackedParts(const std::vector<FrameParts>& parts, const std::vector<int>& chosen) {
  BodyParts out;
  out.frames = static_cast<int64_t>(chosen.size());
  int face_points = 0;
  for (size_t f = 0; f < chosen.size() && f < parts.size(); ++f) {
    const int c = chosen[f];
    if (c < 0 || static_cast<size_t>(c) >= parts[f].size()) continue;
    face_points = std::max(face_points, static_cast<int>(parts[f][c].face.size() / 3));
  }
  out.feet = Gather(
      parts, chosen, kFootPoints, [](const PersonParts& p) -> const auto& { return p.feet; });
  out.hand_left = Gather(
      parts, chosen, kHandPoints, [](const PersonParts& p) -> const auto& { return p.hand_left; });
  out.hand_right = Gather(
      parts, chosen, kHandPoints, [](const PersonParts& p) -> const auto& { return p.hand_right; });
  if (face_points > 0) {
    out.face = Gather(
        parts, chosen, face_points, [](const PersonParts& p) -> const auto& { return p.face; });
    out.face_points = out.face.empty() ? 0 : face_points;
  }
  return out;
}

std::vector<FrameParts> PartsOfFrames(const std::vector<FrameParts>& parts, int64_t first,
                                      int64_t count) {
  const int64_t size = static_cast<int64_t>(parts.size());
  const int64_t begin = std::clamp<int64_t>(first, 0, size);
  const int64_t end = std::clamp<int64_t>(first + count, begin, size);
  return std::vector<FrameParts>(parts.begin() + begin, parts.begin() + end);
}

void SetEveryonesHandsAndFace(const std::vector<FrameParts>& parts,
                              const std::vector<std::vector<int>>& chosen_by_track,
                              KeypointClip* clip) {
  for (size_t k = 0; k < clip->everyone.size() && k < chosen_by_track.size(); ++k) {
    KeypointClip& one = clip->everyone[k];
    const PersonSpan& span = clip->people[k];
    SetHandsAndFace(
        TrackedParts(PartsOfFrames(parts, span.first_frame, one.frames), chosen_by_track[k]), &one);
    one.width = clip->width, one.height = clip->height, one.fps = clip->fps;
  }
}

void SetHandsAndFace(const BodyParts& parts, KeypointClip* clip) {
  clip->hand_left = parts.hand_left;
  clip->hand_right = parts.hand_right;
  clip->face = parts.face;
  clip->face_points = parts.face.empty() ? 0 : parts.face_points;
}

void SetRateAndFrameSizeWithParts(const ReadOptions& options, KeypointClip* clip) {
  SetRateAndFrameSize(options, clip);
  if ((options.width > 0 && options.height > 0) ||
      (clip->hand_left.empty() && clip->hand_right.empty() && clip->face.empty())) {
    return;
  }
  std::vector<float> all = clip->data;
  for (const std::vector<float>* part : {&clip->hand_left, &clip->hand_right, &clip->face}) {
    all.insert(all.end(), part->begin(), part->end());
  }
  const FrameSize size = InferFrameSize(all.data(), static_cast<int64_t>(all.size() / 3), 1);
  clip->width = size.width, clip->height = size.height;
}

}  // namespace transmomo::formats
