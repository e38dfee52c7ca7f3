// Real subjects' bodies; see subject_bodies.h.
#include "mocap/subject_bodies.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "mocap/clip_loader.h"

namespace transmomo::mocap {
namespace {

namespace fs = std::filesystem;

// The offsets of every joint, in order: equal strings are identical calibrations.
std::string OffsetsKey(const Skeleton& skeleton) {
  std::string key;
  for (const auto& j : skeleton.joints) {
    absl::StrAppend(&key, j.name,
                    absl::StrFormat(":%.17g,%.17g,%.17g;", j.offset.x, j.offset.y, j.offset.z));
  }
  return key;
}

absl::StatusOr<std::string> FirstSkeletonFile(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".bvh") {
      files.push_back(entry.path().string());
    }
  }
  if (files.empty()) return absl::NotFoundError(absl::StrCat(dir.string(), ": no .bvh file"));
  std::sort(files.begin(), files.end());
  return files.front();
}

std::set<std::string> CalibrationsOf(const std::vector<SubjectBody>& bodies) {
  std::set<std::string> ids;
  for (const auto& b : bodies) ids.insert(b.calibration);
  return ids;
}

}  // namespace

absl::StatusOr<std::vector<SubjectBody>> LoadSubjectBodies(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return absl::NotFoundError(absl::StrCat(folder, ": not a folder of subject skeletons"));
  }
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_directory()) dirs.push_back(entry.path());
  }
  std::sort(dirs.begin(), dirs.end());
  std::vector<SubjectBody> bodies;
  std::map<std::string, std::string> first_with_offsets;
  for (const auto& dir : dirs) {
    auto path = FirstSkeletonFile(dir);
    if (!path.ok()) return path.status();
    auto with_path = [&](const absl::Status& s) {
      return absl::Status(s.code(), absl::StrCat(*path, ": ", s.message()));
    };
    auto clip = LoadMotionClip(*path);
    if (!clip.ok()) return with_path(clip.status());
    LoadOptions options;
    options.target_fps = 0;  // the rest frame as it is
    auto c15 = MotionClipToClip15(*clip, options);
    if (!c15.ok()) return with_path(c15.status());
    if (c15->num_frames < 1) return absl::InvalidArgumentError(absl::StrCat(*path, ": no frame"));
    SubjectBody b;
    b.subject = dir.filename().string();
    b.path = *path;
    b.body = BodyOfPose(c15->positions.data());
    b.calibration = first_with_offsets.emplace(OffsetsKey(clip->skeleton), b.subject).first->second;
    bodies.push_back(std::move(b));
  }
  if (bodies.empty()) return absl::NotFoundError(absl::StrCat(folder, ": no subject folder"));
  return bodies;
}

int CountCalibrations(const std::vector<SubjectBody>& bodies) {
  return static_cast<int>(CalibrationsOf(bodies).size());
}

std::vector<SubjectBody> SplitBodies(const std::vector<SubjectBody>& bodies, BodySplit side,
                                     double validation_fraction, uint64_t seed) {
  if (side == BodySplit::kAll) return bodies;
  const std::set<std::string> ids = CalibrationsOf(bodies);
  std::vector<std::string> order(ids.begin(), ids.end());
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  const size_t n = order.size();
  size_t held = static_cast<size_t>(std::lround(validation_fraction * static_cast<double>(n)));
  held = std::max<size_t>(held, 1);
  if (n >= 2) held = std::min(held, n - 1);
  const std::set<std::string> validation(order.begin(), order.begin() + std::min(held, n));
  std::vector<SubjectBody> out;
  for (const auto& b : bodies) {
    if ((validation.count(b.calibration) > 0) == (side == BodySplit::kValidation)) out.push_back(b);
  }
  return out;
}

}  // namespace transmomo::mocap
