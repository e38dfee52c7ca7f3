// source_rules.cc: family detection and the documented dataset rules.
#include "mocap/source_rules.h"

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "mocap/file_util.h"

namespace transmomo::mocap {
namespace {

bool HasAll(const Skeleton& s, std::initializer_list<absl::string_view> names) {
  for (absl::string_view n : names) {
    if (s.FindJoint(n) < 0) return false;
  }
  return true;
}

// True if a folder component of `path` contains `word` (case-insensitive).
bool FolderContains(const std::string& path, absl::string_view word) {
  const std::filesystem::path p(path);
  for (const auto& part : p.parent_path()) {
    if (absl::StrContains(absl::AsciiStrToLower(part.string()), word)) return true;
  }
  return false;
}

constexpr double kCmuMetersPerUnit = 0.0254 / 0.45;

}  // namespace

absl::string_view FamilyName(SkeletonFamily family) {
  static constexpr std::pair<SkeletonFamily, absl::string_view> kNames[] = {
      {SkeletonFamily::kAcclaimAsf, "acclaim_asf"},
      {SkeletonFamily::kCgspeedMotionBuilder, "cgspeed_motionbuilder"},
      {SkeletonFamily::kCmuDaz, "cmu_daz"},
      {SkeletonFamily::kCharacterCreator, "character_creator"},
      {SkeletonFamily::kBandaiNamco, "bandai_namco"},
  };
  for (const auto& [f, name] : kNames) {
    if (f == family) return name;
  }
  return "unknown";
}

SkeletonFamily DetectFamily(const Skeleton& skeleton, bool from_asf) {
  if (from_asf) return SkeletonFamily::kAcclaimAsf;
  if (HasAll(skeleton, {"hip", "abdomen", "chest", "lShldr", "rShldr"})) {
    return SkeletonFamily::kCmuDaz;
  }
  if (HasAll(skeleton, {"joint_Root", "Hips", "UpperArm_L", "UpperArm_R"})) {
    return SkeletonFamily::kBandaiNamco;
  }
  if (HasAll(skeleton, {"Hips", "LHipJoint", "RHipJoint", "LowerBack", "LeftUpLeg"})) {
    return SkeletonFamily::kCgspeedMotionBuilder;
  }
  for (const Joint& j : skeleton.joints) {
    if (absl::StartsWith(j.name, "CC_Base_")) return SkeletonFamily::kCharacterCreator;
  }
  return SkeletonFamily::kUnknown;
}

double DefaultMetersPerUnit(SkeletonFamily family, double ankle_to_head_units,
                            double asf_meters_per_unit) {
  switch (family) {
    case SkeletonFamily::kAcclaimAsf:
      return asf_meters_per_unit;
    case SkeletonFamily::kCgspeedMotionBuilder:
      return kCmuMetersPerUnit;
    case SkeletonFamily::kCmuDaz:
      return ankle_to_head_units < 10.0 ? 1.28 : 0.01;
    case SkeletonFamily::kCharacterCreator:
    case SkeletonFamily::kBandaiNamco:
      return 0.01;
    case SkeletonFamily::kUnknown:
      break;
  }
  constexpr double kCandidates[] = {1.0, 0.01, 0.001, 0.0254, kCmuMetersPerUnit};
  double best = 1.0;
  double best_error = 1e300;
  for (double c : kCandidates) {
    const double height = ankle_to_head_units * c;
    if (height <= 0) continue;
    const double error = std::abs(std::log(height / 1.45));
    if (error < best_error) {
      best_error = error;
      best = c;
    }
  }
  return best;
}

std::optional<CmuTrial> CmuTrialFromPath(const std::string& path) {
  if (!FolderContains(path, "cmu")) return std::nullopt;
  const std::vector<absl::string_view> parts = absl::StrSplit(FileStem(path), '_');
  if (parts.size() < 2) return std::nullopt;
  CmuTrial t;
  if (!absl::SimpleAtoi(parts[0], &t.subject) || !absl::SimpleAtoi(parts[1], &t.trial)) {
    return std::nullopt;
  }
  if (t.subject <= 0 || t.trial <= 0) return std::nullopt;
  return t;
}

double CmuCaptureFps(const CmuTrial& t) {
  static constexpr int k60FpsSubjects[] = {33, 34, 42, 60, 61, 62, 74, 75, 77, 79, 80, 87, 88, 89};
  for (int s : k60FpsSubjects) {
    if (t.subject == s) return 60.0;
  }
  if (t.subject == 136 && t.trial == 19) return 60.0;
  return 120.0;
}

double SnapFrameRate(double fps) {
  const double nearest = std::round(fps);
  return std::abs(fps - nearest) <= 2e-4 * fps ? nearest : fps;
}

double DefaultSourceFps(const std::string& path, double file_fps) {
  if (std::optional<CmuTrial> t = CmuTrialFromPath(path);
      t.has_value() && std::abs(file_fps - 120.0) < 1.0 && CmuCaptureFps(*t) == 60.0) {
    return 60.0;
  }
  return file_fps;
}

int DefaultLeadingFramesToDrop(const std::string& path, const Skeleton& skeleton,
                               SkeletonFamily family) {
  switch (family) {
    case SkeletonFamily::kCmuDaz:
      return 5;
    case SkeletonFamily::kCgspeedMotionBuilder:
      return FolderContains(path, "cmu") || skeleton.FindJoint("LFingers") >= 0 ? 1 : 0;
    case SkeletonFamily::kCharacterCreator:
      return FolderContains(path, "cmu") ? 1 : 0;
    default:
      return 0;
  }
}

std::string PerformerFromPath(const std::string& path) {
  if (std::optional<CmuTrial> t = CmuTrialFromPath(path); t.has_value()) {
    return t->subject < 10 ? absl::StrCat("cmu/0", t->subject) : absl::StrCat("cmu/", t->subject);
  }
  const std::string stem = FileStem(path);
  const std::vector<absl::string_view> parts = absl::StrSplit(stem, '_');
  if (absl::StartsWith(stem, "dataset-") && parts.size() >= 4) {
    return absl::StrCat("bandai/", parts[2]);
  }
  if (FolderContains(path, "xia")) return "xia";
  const std::string folder = std::filesystem::path(path).parent_path().filename().string();
  return folder.empty() ? "unknown" : folder;
}

}  // namespace transmomo::mocap
