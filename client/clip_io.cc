// Clip files; see clip_io.h.
#include "client/clip_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace transmomo::client {
namespace fs = std::filesystem;

namespace {

double Round(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

absl::Status Bad(const std::string& origin, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(origin, ": ", what));
}

}  // namespace

int LayoutJoints(const std::string& layout) {
  if (layout == "transmomo15") return 15;
  if (layout == "body25") return 25;
  if (layout == "coco17") return 17;
  return 0;
}

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", path));
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not valid JSON: ", e.what()));
  }
}

absl::Status WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return absl::UnavailableError(absl::StrCat("cannot write ", path));
  return absl::OkStatus();
}

absl::StatusOr<ClipFile> ParseClipJson(const nlohmann::json& j, const std::string& origin) {
  try {
    if (!j.is_object()) return Bad(origin, "not a JSON object");
    if (j.value("format", "") != kClipFormat) {
      return Bad(origin, absl::StrCat("\"format\" must be \"", kClipFormat, "\""));
    }
    ClipFile c;
    c.layout = j.value("layout", "");
    c.joints = LayoutJoints(c.layout);
    if (c.joints == 0) {
      return Bad(origin, "\"layout\" must be \"transmomo15\", \"body25\" or \"coco17\"");
    }
    c.width = j.at("width").get<int>();
    c.height = j.at("height").get<int>();
    c.fps = j.at("fps").get<double>();
    const auto& frames = j.at("frames");
    if (!frames.is_array()) return Bad(origin, "\"frames\" must be an array");
    c.frames = static_cast<int64_t>(frames.size());
    c.data.reserve(c.frames * c.joints * 3);
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto& fr = frames[f];
      if (!fr.is_array() || static_cast<int>(fr.size()) != c.joints) {
        return Bad(origin,
                   absl::StrCat("frame ", f, " must have ", c.joints, " joints (", c.layout, ")"));
      }
      for (size_t k = 0; k < fr.size(); ++k) {
        const auto& p = fr[k];
        if (!p.is_array() || p.size() != 3) {
          return Bad(origin, absl::StrCat("frame ", f, " joint ", k, " must be [x, y, c]"));
        }
        for (int d = 0; d < 3; ++d) c.data.push_back(p[d].get<float>());
      }
    }
    return c;
  } catch (const std::exception& e) {
    return Bad(origin, e.what());
  }
}

absl::StatusOr<ClipFile> LoadOpenPoseFolder(const std::string& dir, const OpenPoseOptions& o) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && absl::EndsWith(name, ".json")) files.push_back(entry.path());
  }
  if (ec) return absl::NotFoundError(absl::StrCat("cannot list ", dir, ": ", ec.message()));
  // Prefer OpenPose's own naming when both kinds are present.
  std::vector<fs::path> keypoint_files;
  for (const auto& f : files) {
    if (absl::EndsWith(f.filename().string(), "_keypoints.json")) keypoint_files.push_back(f);
  }
  if (!keypoint_files.empty()) files = keypoint_files;
  std::sort(files.begin(), files.end());
  if (files.empty()) return Bad(dir, "no *.json files (an OpenPose output folder was expected)");

  ClipFile c;
  c.layout = "body25";
  c.joints = 25;
  c.fps = o.fps;
  c.frames = static_cast<int64_t>(files.size());
  c.data.assign(c.frames * 25 * 3, 0.f);
  float max_x = 0, max_y = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    auto j = ReadJsonFile(files[f].string());
    if (!j.ok()) return j.status();
    try {
      const auto& people = j->at("people");
      double best_area = -1;
      const nlohmann::json* best = nullptr;
      for (const auto& person : people) {
        const auto& k = person.at("pose_keypoints_2d");
        if (k.size() != 75) {
          return Bad(files[f].string(), absl::StrCat("pose_keypoints_2d has ", k.size(),
                                                     " numbers; only BODY_25 (75) is supported"));
        }
        float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
        for (int i = 0; i < 25; ++i) {
          if (k[3 * i + 2].get<float>() <= 0) continue;
          const float x = k[3 * i].get<float>(), y = k[3 * i + 1].get<float>();
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        const double area = x1 >= x0 ? double(x1 - x0) * (y1 - y0) : 0;
        if (area > best_area) best_area = area, best = &k;
      }
      if (best == nullptr) continue;  // no people: every point missing
      for (int i = 0; i < 75; ++i) c.data[f * 75 + i] = (*best)[i].get<float>();
      for (int i = 0; i < 25; ++i) {
        if (c.data[f * 75 + 3 * i + 2] <= 0) continue;
        max_x = std::max(max_x, c.data[f * 75 + 3 * i]);
        max_y = std::max(max_y, c.data[f * 75 + 3 * i + 1]);
      }
    } catch (const std::exception& e) {
      return Bad(files[f].string(), e.what());
    }
  }
  c.width = o.width, c.height = o.height;
  if (c.width <= 0 || c.height <= 0) {
    static constexpr int kSizes[][2] = {{640, 480}, {1280, 720}, {1920, 1080}, {3840, 2160}};
    c.width = static_cast<int>(std::ceil(max_x)) + 1;
    c.height = static_cast<int>(std::ceil(max_y)) + 1;
    for (const auto& s : kSizes) {
      if (max_x < s[0] && max_y < s[1]) {
        c.width = s[0], c.height = s[1];
        break;
      }
    }
  }
  return c;
}

absl::StatusOr<ClipFile> LoadClip(const std::string& path, const OpenPoseOptions& openpose) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return LoadOpenPoseFolder(path, openpose);
  auto j = ReadJsonFile(path);
  if (!j.ok()) return j.status();
  return ParseClipJson(*j, path);
}

nlohmann::json ClipToJson(const ClipFile& clip, int decimals) {
  nlohmann::json frames = nlohmann::json::array();
  for (int64_t f = 0; f < clip.frames; ++f) {
    nlohmann::json joints = nlohmann::json::array();
    for (int k = 0; k < clip.joints; ++k) {
      const float* p = &clip.data[(f * clip.joints + k) * 3];
      joints.push_back({Round(p[0], decimals), Round(p[1], decimals), Round(p[2], 3)});
    }
    frames.push_back(std::move(joints));
  }
  return nlohmann::json{{"format", kClipFormat}, {"layout", clip.layout},
                        {"width", clip.width},   {"height", clip.height},
                        {"fps", clip.fps},       {"frames", std::move(frames)}};
}

}  // namespace transmomo::client
