// POSE_KEYPOINT JSON in and out; see pose_keypoint.h.
#include "formats/pose_keypoint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/file_io.h"
#include "formats/keypoint_layouts.h"
#include "formats/person_parts.h"

namespace transmomo::formats {
namespace {

constexpr float kQuirkLimit = 1.0f / 64;  // the OpenPose node's missing points lie within

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

// The OpenPose node's missing hand / face point (-1/W', -1/H', 1), normalized coordinates.
bool IsQuirkPoint(const float* p) {
  return p[0] < 0 && p[1] < 0 && p[0] >= -kQuirkLimit && p[1] >= -kQuirkLimit;
}

// A frame's people as read: bodies [18, 3] and their parts, before the coordinate decision.
struct Frame {
  Candidates bodies;
  FrameParts parts;
};

// The canvas side `key` of frame object `frame`: a positive integer.
absl::StatusOr<int> CanvasSide(const nlohmann::json& frame, const char* key,
                               const std::string& where) {
  if (!frame.contains(key)) return absl::InvalidArgumentError(where + " has no " + key);
  const nlohmann::json& v = frame[key];
  const double d = v.is_number() ? v.get<double>() : std::nan("");
  if (!(d >= 1 && d <= std::numeric_limits<int>::max() && d == std::floor(d))) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", key, " must be a positive whole number of pixels, got ",
                     v.is_number() ? v.dump() : v.type_name()));
  }
  return static_cast<int>(d);
}

// Every point of a frame's people (bodies and parts), for `visit(point, is_part)`.
template <typename Visit>
void ForEachPoint(Frame& frame, Visit visit) {
  for (std::vector<float>& body : frame.bodies) {
    for (size_t i = 0; i + 2 < body.size(); i += 3) visit(&body[i], false);
  }
  for (PersonParts& p : frame.parts) {
    for (std::vector<float>* part : {&p.hand_left, &p.hand_right, &p.face}) {
      for (size_t i = 0; i + 2 < part->size(); i += 3) visit(&(*part)[i], true);
    }
  }
}

absl::StatusOr<Frame> ParseFrame(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return absl::InvalidArgumentError(where + " is not an object");
  if (!j.contains("people") && j.contains("animals")) {
    return absl::InvalidArgumentError(
        where +
        " holds \"animals\" (an AnimalPose / AP10K pose), not \"people\": animal poses "
        "are not read; give the human pose (DWPose or OpenPose node) instead");
  }
  if (!j.contains("people") || !j["people"].is_array()) {
    return absl::InvalidArgumentError(where + " has no \"people\" array");
  }
  Frame frame;
  const nlohmann::json& people = j["people"];
  for (size_t i = 0; i < people.size(); ++i) {
    const nlohmann::json& person = people[i];
    const std::string who = absl::StrCat("people[", i, "]");
    if (!person.is_object()) {
      return absl::InvalidArgumentError(where + ": " + who + " is not an object");
    }
    const nlohmann::json none;  // a missing body reads as null: no body
    absl::StatusOr<std::vector<float>> body =
        ParsePartArray(person.contains("pose_keypoints_2d") ? person["pose_keypoints_2d"] : none,
                       where, who + ".pose_keypoints_2d", {kCoco18Joints});
    if (!body.ok()) return body.status();
    if (body->empty()) continue;
    absl::StatusOr<PersonParts> parts = ParseOpenPoseParts(person, where, who);
    if (!parts.ok()) return parts.status();
    frame.bodies.push_back(*std::move(body));
    frame.parts.push_back(*std::move(parts));
  }
  return frame;
}

double Round(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

// Appends `points` points of `from` ([points, 3]) to `out` as POSE_KEYPOINT numbers; true when
// one was found. Normalized: divided by the canvas, and written missing outside [-1, 1].
bool AppendPoints(const float* from, int points, bool normalized, int width, int height,
                  std::vector<double>* out) {
  bool any = false;
  for (int i = 0; i < points; ++i) {
    const float* p = from + 3 * i;
    double x = p[0], y = p[1];
    bool present = !IsMissing(p[0], p[1], p[2]);
    if (present && normalized) {
      x /= width, y /= height;
      present = std::abs(x) <= 1 && std::abs(y) <= 1;
    }
    if (!present) {
      out->insert(out->end(), {0.0, 0.0, 0.0});
      continue;
    }
    const int decimals = normalized ? 6 : 3;
    out->insert(out->end(), {Round(x, decimals), Round(y, decimals), 1.0});
    any = true;
  }
  return any;
}

// A part of frame f ([frames, points, 3] or empty) as `points` numbers triples, or null when
// the clip has none or this frame has no point of it.
nlohmann::json PartJson(const std::vector<float>& part, int part_points, int write_points,
                        int64_t f, bool normalized, int width, int height, bool* any) {
  if (part.empty()) return nullptr;
  std::vector<double> numbers;
  numbers.reserve(static_cast<size_t>(write_points) * 3);
  const bool found = AppendPoints(part.data() + f * part_points * 3, part_points, normalized, width,
                                  height, &numbers);
  if (!found) return nullptr;
  numbers.resize(static_cast<size_t>(write_points) * 3, 0.0);  // a 68-point face's pupils
  *any = true;
  return numbers;
}

}  // namespace

bool LooksLikePoseKeypoint(const nlohmann::json& j) {
  const nlohmann::json* frame = &j;
  if (j.is_array()) {
    if (j.empty()) return false;
    frame = &j.front();
  }
  return frame->is_object() && frame->contains("canvas_width") &&
         (frame->contains("people") || frame->contains("animals"));
}

absl::StatusOr<KeypointClip> ParsePoseKeypoint(const nlohmann::json& j, const std::string& origin,
                                               const ReadOptions& options) {
  if (options.layout && *options.layout != KeypointLayout::kCoco18) {
    return Bad(origin,
               absl::StrCat("POSE_KEYPOINT bodies are coco18, not ", LayoutName(*options.layout)));
  }
  const nlohmann::json one = nlohmann::json::array({j});
  const nlohmann::json& list = j.is_array() ? j : one;
  if (list.empty()) return Bad(origin, "a POSE_KEYPOINT list without frames");
  std::vector<Frame> frames;
  frames.reserve(list.size());
  int width = 0, height = 0;
  for (size_t f = 0; f < list.size(); ++f) {
    const std::string where = absl::StrCat(origin, ": frame ", f);
    absl::StatusOr<Frame> frame = ParseFrame(list[f], where);
    if (!frame.ok()) return frame.status();
    absl::StatusOr<int> w = CanvasSide(list[f], "canvas_width", where);
    if (!w.ok()) return w.status();
    absl::StatusOr<int> h = CanvasSide(list[f], "canvas_height", where);
    if (!h.ok()) return h.status();
    if (f == 0) {
      width = *w, height = *h;
    } else if (*w != width || *h != height) {
      return Bad(origin, absl::StrCat("frame ", f, " has canvas ", *w, "x", *h, ", frame 0 ", width,
                                      "x", height, " (one canvas size per clip)"));
    }
    frames.push_back(*std::move(frame));
  }
  // Normalized or pixels: decided over every present point of the clip.
  bool any_present = false, all_within_one = true;
  for (Frame& frame : frames) {
    ForEachPoint(frame, [&](float* p, bool) {
      if (IsMissing(p[0], p[1], p[2])) return;
      any_present = true;
      all_within_one = all_within_one && std::abs(p[0]) <= 1 && std::abs(p[1]) <= 1;
    });
  }
  const bool normalized = any_present && all_within_one;
  std::vector<Candidates> bodies;
  std::vector<FrameParts> parts;
  bodies.reserve(frames.size());
  parts.reserve(frames.size());
  for (Frame& frame : frames) {
    ForEachPoint(frame, [&](float* p, bool is_part) {
      if (normalized && is_part && IsQuirkPoint(p)) {
        p[0] = p[1] = p[2] = 0;
        return;
      }
      p[2] = std::clamp(p[2], 0.f, 1.f);
      if (normalized) p[0] *= width, p[1] *= height;
    });
    bodies.push_back(std::move(frame.bodies));
    parts.push_back(std::move(frame.parts));
  }
  ReadOptions sized = options;
  sized.width = width, sized.height = height;
  std::vector<int> chosen;
  std::vector<std::vector<int>> chosen_by_track;
  absl::StatusOr<KeypointClip> clip =
      ClipFromCandidates(KeypointLayout::kCoco18, bodies, sized, &chosen, &chosen_by_track);
  if (!clip.ok()) return clip.status();
  SetHandsAndFace(TrackedParts(parts, chosen), &*clip);
  clip->normalized_input = normalized;
  SetEveryonesHandsAndFace(parts, chosen_by_track, &*clip);
  for (KeypointClip& one : clip->everyone) one.normalized_input = normalized;
  return clip;
}

absl::StatusOr<nlohmann::json> PoseKeypointJson(const KeypointClip& clip,
                                                const PoseKeypointWriteOptions& options) {
  if (absl::Status s = ValidateClip(clip); !s.ok()) return s;
  absl::StatusOr<std::vector<PersonToWrite>> everyone = PeopleToWrite(clip);
  if (!everyone.ok()) return everyone.status();
  const bool normalized = options.normalized.value_or(clip.normalized_input);
  std::vector<std::vector<float>> coco18;
  for (const PersonToWrite& p : *everyone) {
    const KeypointClip& c = *p.clip;
    const std::vector<float> body =
        c.layout == KeypointLayout::kBody25 ? c.data : ToBody25(c.layout, c.frames, c.data.data());
    coco18.push_back(Body25ToCoco18(c.frames, body.data()));
  }
  nlohmann::json frames = nlohmann::json::array();
  for (int64_t f = 0; f < clip.frames; ++f) {
    nlohmann::json people = nlohmann::json::array();
    for (size_t k = 0; k < everyone->size(); ++k) {
      const KeypointClip& c = *(*everyone)[k].clip;
      const int64_t i = f - (*everyone)[k].first_frame;
      if (i < 0 || i >= c.frames) continue;
      std::vector<double> pose;
      pose.reserve(kCoco18Joints * 3);
      bool any = AppendPoints(coco18[k].data() + i * kCoco18Joints * 3, kCoco18Joints, normalized,
                              clip.width, clip.height, &pose);
      nlohmann::json person = {{"pose_keypoints_2d", pose}};
      person["face_keypoints_2d"] = PartJson(c.face, c.face_points, kFacePointsWithPupils, i,
                                             normalized, clip.width, clip.height, &any);
      person["hand_left_keypoints_2d"] = PartJson(c.hand_left, kHandPoints, kHandPoints, i,
                                                  normalized, clip.width, clip.height, &any);
      person["hand_right_keypoints_2d"] = PartJson(c.hand_right, kHandPoints, kHandPoints, i,
                                                   normalized, clip.width, clip.height, &any);
      if (any) people.push_back(std::move(person));
    }
    frames.push_back({{"people", std::move(people)},
                      {"canvas_width", clip.width},
                      {"canvas_height", clip.height}});
  }
  return frames;
}

absl::Status WritePoseKeypointFile(const KeypointClip& clip, const std::string& path,
                                   const PoseKeypointWriteOptions& options) {
  absl::StatusOr<nlohmann::json> j = PoseKeypointJson(clip, options);
  if (!j.ok()) return j.status();
  return WriteFileAtomically(path, j->dump());
}

}  // namespace transmomo::formats
