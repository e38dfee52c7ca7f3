// Our JSON clip format; see transmomo_json.h.
#include "formats/transmomo_json.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

constexpr char kLayoutNames[] =
    "\"transmomo15\", \"body25\", \"body25b\", \"coco18\", \"coco17\" or \"mediapipe33\"";

double Round(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

// The optional part `key` of our JSON format: frames x points x [x, y, c], `points` one of
// `allowed` and the same in every frame, into `out` ([frames, points, 3]); absent or null
// leaves it empty.
absl::Status ParsePart(const nlohmann::json& j, const char* key, int64_t frames,
                       std::initializer_list<int> allowed, const std::string& origin,
                       std::vector<float>* out, int* points) {
  if (!j.contains(key) || j[key].is_null()) return absl::OkStatus();
  const nlohmann::json& part = j[key];
  if (!part.is_array() || static_cast<int64_t>(part.size()) != frames) {
    return Bad(origin, absl::StrCat("\"", key, "\" must be an array of ", frames,
                                    " frames (one per frame of \"frames\"), got ",
                                    part.is_array() ? absl::StrCat(part.size(), " frames")
                                                    : std::string(part.type_name())));
  }
  *points = 0;
  out->reserve(static_cast<size_t>(frames) * *std::max_element(allowed.begin(), allowed.end()) * 3);
  for (size_t f = 0; f < part.size(); ++f) {
    const nlohmann::json& fr = part[f];
    const int n = fr.is_array() ? static_cast<int>(fr.size()) : -1;
    if (f == 0 && std::find(allowed.begin(), allowed.end(), n) != allowed.end()) *points = n;
    if (n != *points || n <= 0) {
      std::string expected;
      for (int a : allowed) absl::StrAppend(&expected, expected.empty() ? "" : " or ", a);
      return Bad(origin, absl::StrCat("\"", key, "\" frame ", f, " has ",
                                      n < 0 ? std::string(fr.type_name()) : absl::StrCat(n),
                                      " points; expected ", expected,
                                      " [x, y, c], the same in every frame"));
    }
    for (size_t k = 0; k < fr.size(); ++k) {
      const nlohmann::json& p = fr[k];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number()) {
        return Bad(origin,
                   absl::StrCat("\"", key, "\" frame ", f, " point ", k, " must be [x, y, c]"));
      }
      for (int d = 0; d < 3; ++d) out->push_back(p[d].get<float>());
    }
  }
  return absl::OkStatus();
}

// A part [frames, points, 3] as our JSON: frames x points x [x, y, c], missing points
// [0, 0, 0].
nlohmann::json PartToJson(const std::vector<float>& part, int64_t frames, int points,
                          int decimals) {
  nlohmann::json out = nlohmann::json::array();
  for (int64_t f = 0; f < frames; ++f) {
    nlohmann::json row = nlohmann::json::array();
    for (int k = 0; k < points; ++k) {
      const float* p = &part[(f * points + k) * 3];
      if (IsMissing(p[0], p[1], p[2])) {
        row.push_back({0, 0, 0});
      } else {
        row.push_back({Round(p[0], decimals), Round(p[1], decimals), Round(p[2], 3)});
      }
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace

absl::StatusOr<KeypointClip> ParseTransmomoJson(const nlohmann::json& j,
                                                const std::string& origin) {
  try {
    if (!j.is_object()) return Bad(origin, "not a JSON object");
    if (j.value("format", "") != kTransmomoJsonFormat) {
      return Bad(origin, absl::StrCat("\"format\" must be \"", kTransmomoJsonFormat, "\""));
    }
    KeypointClip c;
    const std::optional<KeypointLayout> layout = LayoutFromName(j.value("layout", ""));
    if (!layout) return Bad(origin, absl::StrCat("\"layout\" must be ", kLayoutNames));
    c.layout = *layout;
    const int joints = JointCount(c.layout);
    for (auto [key, out] : {std::pair{"width", &c.width}, std::pair{"height", &c.height}}) {
      // Checked first: nlohmann's get<int>() of a number beyond int is undefined behaviour.
      const nlohmann::json& v = j.at(key);
      const double d = v.is_number() ? v.get<double>() : std::nan("");
      if (!(d >= 1 && d <= std::numeric_limits<int>::max())) {
        return Bad(origin, absl::StrCat("\"", key, "\" must be a positive number of pixels, got ",
                                        v.is_number() ? v.dump() : v.type_name()));
      }
      *out = static_cast<int>(d);
    }
    const nlohmann::json& fps = j.at("fps");
    c.fps = fps.is_number() ? fps.get<double>() : std::nan("");
    if (!(std::isfinite(c.fps) && c.fps > 0)) {
      return Bad(origin,
                 absl::StrCat("\"fps\" must be a finite number of frames per second > 0, got ",
                              fps.is_number() ? fps.dump() : fps.type_name()));
    }
    const auto& frames = j.at("frames");
    if (!frames.is_array()) return Bad(origin, "\"frames\" must be an array");
    c.frames = static_cast<int64_t>(frames.size());
    c.data.reserve(c.frames * joints * 3);
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto& fr = frames[f];
      if (!fr.is_array() || static_cast<int>(fr.size()) != joints) {
        return Bad(origin, absl::StrCat("frame ", f, " must have ", joints, " joints (",
                                        LayoutName(c.layout), ")"));
      }
      for (size_t k = 0; k < fr.size(); ++k) {
        const auto& p = fr[k];
        if (!p.is_array() || p.size() != 3) {
          return Bad(origin, absl::StrCat("frame ", f, " joint ", k, " must be [x, y, c]"));
        }
        for (int d = 0; d < 3; ++d) c.data.push_back(p[d].get<float>());
      }
    }
    int hand_points = 0;
    for (auto [key, out] :
         {std::pair{"hand_left", &c.hand_left}, std::pair{"hand_right", &c.hand_right}}) {
      if (absl::Status s = ParsePart(j, key, c.frames, {kHandPoints}, origin, out, &hand_points);
          !s.ok()) {
        return s;
      }
    }
    if (absl::Status s = ParsePart(j, "face", c.frames, {kFacePoints, kFacePointsWithPupils},
                                   origin, &c.face, &c.face_points);
        !s.ok()) {
      return s;
    }
    if (c.face.empty()) c.face_points = 0;
    if (j.contains("normalized_input")) {
      const nlohmann::json& n = j["normalized_input"];
      if (!n.is_boolean()) {
        return Bad(origin,
                   absl::StrCat("\"normalized_input\" must be true or false, got ", n.type_name()));
      }
      c.normalized_input = n.get<bool>();
    }
    return c;
  } catch (const std::exception& e) {
    return Bad(origin, e.what());
  }
}

nlohmann::json TransmomoJson(const KeypointClip& clip, int decimals) {
  const int count = JointCount(clip.layout);
  nlohmann::json frames = nlohmann::json::array();
  for (int64_t f = 0; f < clip.frames; ++f) {
    nlohmann::json joints = nlohmann::json::array();
    for (int k = 0; k < count; ++k) {
      const float* p = &clip.data[(f * count + k) * 3];
      joints.push_back({Round(p[0], decimals), Round(p[1], decimals), Round(p[2], 3)});
    }
    frames.push_back(std::move(joints));
  }
  nlohmann::json j{{"format", kTransmomoJsonFormat},
                   {"layout", LayoutName(clip.layout)},
                   {"width", clip.width},
                   {"height", clip.height},
                   {"fps", clip.fps},
                   {"frames", std::move(frames)}};
  const size_t hand = static_cast<size_t>(std::max<int64_t>(clip.frames, 0)) * kHandPoints * 3;
  for (auto [key, part] :
       {std::pair{"hand_left", &clip.hand_left}, std::pair{"hand_right", &clip.hand_right}}) {
    if (!part->empty() && part->size() == hand) {
      j[key] = PartToJson(*part, clip.frames, kHandPoints, decimals);
    }
  }
  if (!clip.face.empty() && clip.face_points > 0 &&
      clip.face.size() == static_cast<size_t>(clip.frames) * clip.face_points * 3) {
    j["face"] = PartToJson(clip.face, clip.frames, clip.face_points, decimals);
  }
  if (clip.normalized_input) j["normalized_input"] = true;
  return j;
}

}  // namespace transmomo::formats
