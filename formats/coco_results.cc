// COCO keypoint results arrays; see coco_results.h.
#include "formats/coco_results.h"

#include <algorithm>
#include <map>
#include <vector>

#include "absl/strings/str_cat.h"
#include "formats/file_io.h"
#include "formats/json_numbers.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

constexpr size_t kNumbers = 17 * 3;

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

struct Entry {
  std::string id_text;  // the image_id as text (grouping key, natural order)
  double id_value = 0;  // the image_id when it is a number
  std::vector<float> keypoints;
  float score = 1;
};

float Clip01(float v) { return std::clamp(v, 0.f, 1.f); }

}  // namespace

bool LooksLikeCocoResults(const nlohmann::json& j) {
  return j.is_array() && !j.empty() && j.front().is_object() && j.front().contains("keypoints");
}

absl::StatusOr<std::vector<Candidates>> CocoResultFrames(const nlohmann::json& j,
                                                         const std::string& origin,
                                                         const CocoKeypointsOf& keypoints_of) {
  if (!j.is_array()) return Bad(origin, "COCO keypoint results must be a JSON array");
  std::vector<Entry> entries;
  bool numeric_ids = true;
  bool flags_only = true;  // every third value is 0, 1 or 2
  for (size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& e = j[i];
    const std::string where = absl::StrCat("entry ", i);
    if (!e.is_object()) return Bad(origin, where + " is not an object");
    if (e.contains("category_id") && e["category_id"] != 1) continue;
    if (!e.contains("image_id") || !(e["image_id"].is_number() || e["image_id"].is_string())) {
      return Bad(origin, where + " has no image_id (a number or a string)");
    }
    Entry entry;
    const nlohmann::json& id = e["image_id"];
    if (id.is_number()) {
      entry.id_value = id.get<double>();
      entry.id_text = id.dump();
    } else {
      numeric_ids = false;
      entry.id_text = id.get<std::string>();
    }
    if (e.contains("score")) {
      if (!e["score"].is_number()) return Bad(origin, where + ": score is not a number");
      entry.score = e["score"].get<float>();
    }
    absl::StatusOr<std::vector<float>> keypoints = keypoints_of(e, where);
    if (!keypoints.ok()) return Bad(origin, std::string(keypoints.status().message()));
    entry.keypoints = *std::move(keypoints);
    if (!entries.empty() && entry.keypoints.size() != entries.front().keypoints.size()) {
      return Bad(origin, absl::StrCat(where, " has ", entry.keypoints.size() / 3,
                                      " keypoints, earlier entries ",
                                      entries.front().keypoints.size() / 3));
    }
    for (size_t n = 2; n < entry.keypoints.size(); n += 3) {
      const float v = entry.keypoints[n];
      flags_only = flags_only && (v == 0.f || v == 1.f || v == 2.f);
    }
    entries.push_back(std::move(entry));
  }
  if (entries.empty()) return Bad(origin, "no person (category_id 1) entries");

  for (Entry& e : entries) {
    for (size_t n = 2; n < e.keypoints.size(); n += 3) {
      float& c = e.keypoints[n];
      c = flags_only ? (c > 0 ? Clip01(e.score) : 0.f) : Clip01(c);
    }
  }
  // Group by image_id, then order the groups.
  std::map<std::string, std::vector<size_t>> groups;
  for (size_t i = 0; i < entries.size(); ++i) groups[entries[i].id_text].push_back(i);
  std::vector<const std::vector<size_t>*> order;
  for (const auto& [text, members] : groups) order.push_back(&members);
  std::stable_sort(order.begin(), order.end(), [&](const auto* a, const auto* b) {
    const Entry& x = entries[a->front()];
    const Entry& y = entries[b->front()];
    return numeric_ids ? x.id_value < y.id_value : NaturalLess(x.id_text, y.id_text);
  });
  std::vector<Candidates> frames;
  frames.reserve(order.size());
  for (const std::vector<size_t>* members : order) {
    Candidates people;
    for (size_t i : *members) people.push_back(std::move(entries[i].keypoints));
    frames.push_back(std::move(people));
  }
  return frames;
}

absl::StatusOr<KeypointClip> ParseCocoResults(const nlohmann::json& j, const std::string& origin,
                                              const ReadOptions& options) {
  if (options.layout && *options.layout != KeypointLayout::kCoco17) {
    return Bad(origin,
               absl::StrCat("COCO keypoint results are coco17, not ", LayoutName(*options.layout)));
  }
  absl::StatusOr<std::vector<Candidates>> frames = CocoResultFrames(
      j, origin,
      [](const nlohmann::json& e, const std::string& where) -> absl::StatusOr<std::vector<float>> {
        if (!e.contains("keypoints") || !e["keypoints"].is_array()) {
          return absl::InvalidArgumentError(where + " has no keypoints array");
        }
        const nlohmann::json& k = e["keypoints"];
        if (k.size() != kNumbers) {
          return absl::InvalidArgumentError(
              absl::StrCat(where, " has ", k.size(), " keypoint numbers; COCO-17 needs 51 (17 x ",
                           "[x, y, v]; 399 numbers, 133 points, are COCO-WholeBody results)"));
        }
        return JsonNumbers(k, where, "keypoints");
      });
  if (!frames.ok()) return frames.status();
  return ClipFromCandidates(KeypointLayout::kCoco17, *frames, options);
}

}  // namespace transmomo::formats
