// OpenPose JSON frames and folders; see openpose_reader.h.
#include "formats/openpose_reader.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/file_io.h"
#include "formats/keypoint_layouts.h"
#include "formats/person_parts.h"

namespace transmomo::formats {
namespace {

constexpr size_t kBody25Numbers = 75;
constexpr size_t kCoco18Numbers = 54;
constexpr double kFitThreshold = 0.1;  // of the body's bounding-box diagonal

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

bool Confident(const std::vector<float>& k, int i) {
  return !IsMissing(k[3 * i], k[3 * i + 1], k[3 * i + 2]);
}

// |p_a - mid(p_b, p_c)| / diagonal, or nullopt when a point is not confident.
std::optional<double> MidpointError(const std::vector<float>& k, int a, int b, int c,
                                    double diagonal) {
  if (!Confident(k, a) || !Confident(k, b) || !Confident(k, c)) return std::nullopt;
  const double mx = 0.5 * (k[3 * b] + k[3 * c]), my = 0.5 * (k[3 * b + 1] + k[3 * c + 1]);
  return std::hypot(k[3 * a] - mx, k[3 * a + 1] - my) / diagonal;
}

double Diagonal(const std::vector<float>& k) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int i = 0; i < 25; ++i) {
    if (!Confident(k, i)) continue;
    x0 = std::min<double>(x0, k[3 * i]), x1 = std::max<double>(x1, k[3 * i]);
    y0 = std::min<double>(y0, k[3 * i + 1]), y1 = std::max<double>(y1, k[3 * i + 1]);
  }
  return x1 >= x0 ? std::hypot(x1 - x0, y1 - y0) : 0.0;
}

}  // namespace

bool LooksLikeOpenPoseFrame(const nlohmann::json& j) {
  return j.is_object() && j.contains("people") && j["people"].is_array();
}

absl::StatusOr<OpenPoseFrame> ParseOpenPoseFrameWithParts(const nlohmann::json& j,
                                                          const std::string& origin) {
  if (!LooksLikeOpenPoseFrame(j)) {
    return Bad(origin, "not an OpenPose keypoint file (no \"people\" array)");
  }
  OpenPoseFrame frame;
  const nlohmann::json& list = j["people"];
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& person = list[i];
    if (!person.is_object() || !person.contains("pose_keypoints_2d") ||
        !person["pose_keypoints_2d"].is_array()) {
      return Bad(origin, absl::StrCat("people[", i, "] has no pose_keypoints_2d array"));
    }
    const nlohmann::json& k = person["pose_keypoints_2d"];
    if (k.empty()) continue;
    if (k.size() != kBody25Numbers && k.size() != kCoco18Numbers) {
      return Bad(origin, absl::StrCat("people[", i, "].pose_keypoints_2d has ", k.size(),
                                      " numbers; expected 75 (BODY_25, BODY_25B) or 54 (COCO-18)"));
    }
    std::vector<float> pose(k.size());
    for (size_t n = 0; n < k.size(); ++n) {
      if (!k[n].is_number()) {
        return Bad(origin,
                   absl::StrCat("people[", i, "].pose_keypoints_2d[", n, "] is not a number"));
      }
      pose[n] = k[n].get<float>();
    }
    absl::StatusOr<PersonParts> parts =
        ParseOpenPoseParts(person, origin, absl::StrCat("people[", i, "]"));
    if (!parts.ok()) return parts.status();
    frame.people.push_back(std::move(pose));
    frame.parts.push_back(*std::move(parts));
  }
  return frame;
}

absl::StatusOr<Candidates> ParseOpenPoseFrame(const nlohmann::json& j, const std::string& origin) {
  absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(j, origin);
  if (!frame.ok()) return frame.status();
  return std::move(frame->people);
}

KeypointLayout DetectBody25Variant(const std::vector<Candidates>& frames) {
  int votes25 = 0, votes25b = 0, fits25 = 0, fits25b = 0;
  for (const Candidates& people : frames) {
    for (const std::vector<float>& k : people) {
      if (k.size() != kBody25Numbers) continue;
      const double diagonal = Diagonal(k);
      if (!(diagonal >= 1.0)) continue;
      const std::optional<double> neck = MidpointError(k, 1, 2, 5, diagonal);
      const std::optional<double> hip = MidpointError(k, 8, 9, 12, diagonal);
      const std::optional<double> neck_b = MidpointError(k, 17, 5, 6, diagonal);
      std::optional<double> error25;
      if (neck && hip) {
        error25 = 0.5 * (*neck + *hip);
      } else if (neck || hip) {
        error25 = neck ? *neck : *hip;
      }
      if (error25 && *error25 < kFitThreshold) ++fits25;
      if (neck_b && *neck_b < kFitThreshold) ++fits25b;
      if (error25 && neck_b) ++(*neck_b < *error25 ? votes25b : votes25);
    }
  }
  if (votes25 + votes25b > 0) {
    return votes25b > votes25 ? KeypointLayout::kBody25B : KeypointLayout::kBody25;
  }
  return fits25b > fits25 ? KeypointLayout::kBody25B : KeypointLayout::kBody25;
}

namespace {

// The clip of `frames` with the followed person's `parts` (parallel to frames, or empty).
absl::StatusOr<KeypointClip> ClipFromBodiesAndParts(const std::vector<Candidates>& frames,
                                                    const std::vector<FrameParts>& parts,
                                                    const std::vector<std::string>& origins,
                                                    const ReadOptions& options) {
  size_t numbers = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (const std::vector<float>& pose : frames[f]) {
      if (numbers == 0) numbers = pose.size();
      if (pose.size() != numbers) {
        return Bad(f < origins.size() ? origins[f] : absl::StrCat("frame ", f),
                   absl::StrCat("pose_keypoints_2d has ", pose.size(),
                                " numbers, but earlier frames have ", numbers,
                                " (one keypoint model per folder)"));
      }
    }
  }
  const std::string where = origins.empty() ? std::string("OpenPose frames") : origins.front();
  KeypointLayout layout = KeypointLayout::kBody25;
  if (options.layout) {
    layout = *options.layout;
    const bool fits =
        numbers == 0 ? (layout == KeypointLayout::kBody25 || layout == KeypointLayout::kBody25B ||
                        layout == KeypointLayout::kCoco18)
                     : static_cast<size_t>(JointCount(layout)) * 3 == numbers &&
                           layout != KeypointLayout::kTransmomo15;
    if (!fits) {
      return Bad(where,
                 absl::StrCat("layout ", LayoutName(layout), " does not fit OpenPose's ", numbers,
                              " numbers per person (75: body25 or body25b, "
                              "54: coco18)"));
    }
  } else if (numbers == kCoco18Numbers) {
    layout = KeypointLayout::kCoco18;
  } else {
    layout = DetectBody25Variant(frames);
  }
  std::vector<int> chosen;
  std::vector<std::vector<int>> chosen_by_track;
  absl::StatusOr<KeypointClip> clip =
      ClipFromCandidates(layout, frames, options, &chosen, &chosen_by_track);
  if (!clip.ok()) return clip.status();
  SetHandsAndFace(TrackedParts(parts, chosen), &*clip);
  SetRateAndFrameSizeWithParts(options, &*clip);
  SetEveryonesHandsAndFace(parts, chosen_by_track, &*clip);
  return clip;
}

}  // namespace

absl::StatusOr<KeypointClip> ClipFromOpenPoseFrames(const std::vector<OpenPoseFrame>& files,
                                                    const std::vector<std::string>& origins,
                                                    const ReadOptions& options) {
  std::vector<Candidates> frames;
  std::vector<FrameParts> parts;
  frames.reserve(files.size());
  parts.reserve(files.size());
  for (const OpenPoseFrame& file : files) {
    frames.push_back(file.people);
    parts.push_back(file.parts);
  }
  return ClipFromBodiesAndParts(frames, parts, origins, options);
}

absl::StatusOr<KeypointClip> ClipFromOpenPoseFrames(const std::vector<Candidates>& frames,
                                                    const std::vector<std::string>& origins,
                                                    const ReadOptions& options) {
  return ClipFromBodiesAndParts(frames, {}, origins, options);
}

absl::StatusOr<KeypointClip> ReadOpenPoseFolder(const std::string& dir,
                                                const ReadOptions& options) {
  absl::StatusOr<std::vector<std::string>> files = ListFiles(dir, "_keypoints.json");
  if (!files.ok()) return files.status();
  if (files->empty()) {
    files = ListFiles(dir, ".json");
    if (!files.ok()) return files.status();
  }
  if (files->empty()) return Bad(dir, "no *.json files (an OpenPose output folder was expected)");
  std::vector<OpenPoseFrame> frames;
  frames.reserve(files->size());
  for (const std::string& file : *files) {
    absl::StatusOr<nlohmann::json> j = ReadJsonFile(file);
    if (!j.ok()) return j.status();
    absl::StatusOr<OpenPoseFrame> frame = ParseOpenPoseFrameWithParts(*j, file);
    if (!frame.ok()) return frame.status();
    frames.push_back(*std::move(frame));
  }
  return ClipFromOpenPoseFrames(frames, *files, options);
}

}  // namespace transmomo::formats
