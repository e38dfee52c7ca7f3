// MediaPipe Pose landmark dumps; see mediapipe_json.h.
#include "formats/mediapipe_json.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

constexpr int kLandmarks = 33;

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

bool IsLandmark(const nlohmann::json& j) { return j.is_object() && j.contains("x"); }

// A pose: 33 landmarks, bare or wrapped in {"landmark": [...]}.
bool IsPose(const nlohmann::json& j) {
  if (j.is_object()) return j.contains("landmark");
  return j.is_array() && !j.empty() && IsLandmark(j.front());
}

class Parser {
 public:
  Parser(const std::string& origin, int width, int height)
      : origin_(origin), width_(width), height_(height) {}

  // The poses of one frame (see the grammar in the header).
  absl::StatusOr<Candidates> Frame(const nlohmann::json& frame, size_t f) const {
    const nlohmann::json* poses = &frame;
    if (frame.is_object()) {
      if (frame.contains("pose_landmarks")) {
        poses = &frame["pose_landmarks"];
      } else if (frame.contains("landmarks")) {
        poses = &frame["landmarks"];
      } else if (!frame.contains("landmark")) {
        return Bad(origin_,
                   absl::StrCat("frame ", f, " has neither \"pose_landmarks\" nor \"landmarks\""));
      }
    }
    Candidates out;
    if (poses->is_null() || (poses->is_array() && poses->empty())) return out;
    if (IsPose(*poses)) {
      absl::StatusOr<std::vector<float>> pose = Pose(*poses, f, 0);
      if (!pose.ok()) return pose.status();
      out.push_back(std::move(*pose));
      return out;
    }
    if (!poses->is_array()) {
      return Bad(origin_, absl::StrCat("frame ", f, " is not a list of landmarks or of poses"));
    }
    for (size_t p = 0; p < poses->size(); ++p) {
      if (!IsPose((*poses)[p])) {
        return Bad(origin_, absl::StrCat("frame ", f, " pose ", p,
                                         " is not a list of landmarks {\"x\", \"y\", ...}"));
      }
      absl::StatusOr<std::vector<float>> pose = Pose((*poses)[p], f, p);
      if (!pose.ok()) return pose.status();
      out.push_back(std::move(*pose));
    }
    return out;
  }

 private:
  absl::StatusOr<std::vector<float>> Pose(const nlohmann::json& pose, size_t f, size_t p) const {
    const nlohmann::json& list = pose.is_object() ? pose["landmark"] : pose;
    const std::string where = absl::StrCat("frame ", f, " pose ", p);
    if (!list.is_array() || list.size() != kLandmarks) {
      return Bad(origin_, absl::StrCat(where, " has ", list.is_array() ? list.size() : 0,
                                       " landmarks; MediaPipe Pose has 33"));
    }
    std::vector<float> out(kLandmarks * 3);
    for (int k = 0; k < kLandmarks; ++k) {
      const nlohmann::json& m = list[k];
      if (!IsLandmark(m) || !m.contains("y") || !m["x"].is_number() || !m["y"].is_number()) {
        return Bad(origin_, absl::StrCat(where, " landmark ", k, " needs numbers \"x\" and \"y\""));
      }
      float c = 1;
      for (const char* key : {"presence", "visibility"}) {  // visibility wins when both
        if (!m.contains(key)) continue;
        if (!m[key].is_number()) {
          return Bad(origin_, absl::StrCat(where, " landmark ", k, ": ", key, " is not a number"));
        }
        c = m[key].get<float>();
      }
      out[3 * k] = m["x"].get<float>() * static_cast<float>(width_);
      out[3 * k + 1] = m["y"].get<float>() * static_cast<float>(height_);
      out[3 * k + 2] = std::clamp(c, 0.f, 1.f);
    }
    return out;
  }

  const std::string& origin_;
  int width_, height_;
};

// 0 when absent, not a number or beyond int (get<int>() of such a number is undefined).
int IntField(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return 0;
  const double v = j[key].get<double>();
  return v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()
             ? static_cast<int>(v)
             : 0;
}

}  // namespace

bool LooksLikeMediaPipe(const nlohmann::json& j) {
  if (j.is_object()) {
    return !j.contains("format") && j.contains("frames") && j["frames"].is_array();
  }
  if (!j.is_array() || j.empty()) return false;
  const nlohmann::json& first = j.front();
  return first.is_null() || first.is_array() ||
         (first.is_object() && (first.contains("pose_landmarks") || first.contains("landmarks")));
}

absl::StatusOr<KeypointClip> ParseMediaPipeJson(const nlohmann::json& j, const std::string& origin,
                                                const ReadOptions& options) {
  if (options.layout && *options.layout != KeypointLayout::kMediaPipe33) {
    return Bad(origin, absl::StrCat("MediaPipe Pose landmarks are mediapipe33, not ",
                                    LayoutName(*options.layout)));
  }
  const nlohmann::json* frames = &j;
  if (j.is_object()) {
    if (!j.contains("frames") || !j["frames"].is_array()) {
      return Bad(origin, "a MediaPipe landmark object needs a \"frames\" array");
    }
    frames = &j["frames"];
  } else if (!j.is_array()) {
    return Bad(origin, "MediaPipe landmarks must be an array of frames or {\"frames\": [...]}");
  }
  ReadOptions resolved = options;
  const int width = IntField(j, "width"), height = IntField(j, "height");
  if (width > 0 && height > 0) resolved.width = width, resolved.height = height;
  if (j.is_object() && j.contains("fps") && j["fps"].is_number() && j["fps"].get<double>() > 0) {
    resolved.fps = j["fps"].get<double>();
  }
  if (resolved.width <= 0 || resolved.height <= 0) {
    return Bad(origin,
               "MediaPipe landmarks are normalized to the frame, so its size is needed: give "
               "\"width\" and \"height\" in the file or as options (the CLI's --clip_width, "
               "--clip_height)");
  }
  const Parser parser(origin, resolved.width, resolved.height);
  std::vector<Candidates> poses;
  poses.reserve(frames->size());
  for (size_t f = 0; f < frames->size(); ++f) {
    absl::StatusOr<Candidates> people = parser.Frame((*frames)[f], f);
    if (!people.ok()) return people.status();
    poses.push_back(std::move(*people));
  }
  return ClipFromCandidates(KeypointLayout::kMediaPipe33, poses, resolved);
}

}  // namespace transmomo::formats
