// OpenPose BODY_25 JSON folder writer; see openpose_writer.h.
#include "formats/openpose_writer.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "formats/file_io.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace fs = std::filesystem;

namespace {

constexpr char kSuffix[] = "_keypoints.json";

double Round(double v, int decimals) {
  const double k = std::pow(10.0, decimals);
  return std::round(v * k) / k;
}

// True for "<prefix>_<one or more digits>_keypoints.json".
bool IsFrameFile(const std::string& name, const std::string& prefix) {
  const std::string head = prefix + "_";
  if (!absl::StartsWith(name, head) || !absl::EndsWith(name, kSuffix)) return false;
  if (name.size() <= head.size() + sizeof(kSuffix) - 1) return false;
  const std::string digits =
      name.substr(head.size(), name.size() - head.size() - (sizeof(kSuffix) - 1));
  for (char c : digits) {
    if (!absl::ascii_isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

}  // namespace

nlohmann::json OpenPoseFrameJson(const float* joints15) {
  std::vector<double> pose(75, 0.0);
  bool any = false;
  for (int k = 0; k < kOurJoints; ++k) {
    const float* p = joints15 + 3 * k;
    if (IsMissing(p[0], p[1], p[2])) continue;
    any = true;
    pose[3 * k] = Round(p[0], 3);
    pose[3 * k + 1] = Round(p[1], 3);
    pose[3 * k + 2] = Round(p[2], 6);
  }
  nlohmann::json people = nlohmann::json::array();
  if (any) {
    const nlohmann::json empty = nlohmann::json::array();
    people.push_back({{"person_id", {-1}},
                      {"pose_keypoints_2d", pose},
                      {"face_keypoints_2d", empty},
                      {"hand_left_keypoints_2d", empty},
                      {"hand_right_keypoints_2d", empty},
                      {"pose_keypoints_3d", empty},
                      {"face_keypoints_3d", empty},
                      {"hand_left_keypoints_3d", empty},
                      {"hand_right_keypoints_3d", empty}});
  }
  return {{"version", 1.3}, {"people", std::move(people)}};
}

absl::Status WriteOpenPoseFolder(const KeypointClip& clip, const std::string& dir,
                                 const OpenPoseWriteOptions& options) {
  const int joints = JointCount(clip.layout);
  if (clip.frames < 0 || clip.data.size() != static_cast<size_t>(clip.frames) * joints * 3) {
    return absl::InvalidArgumentError(absl::StrCat("clip data holds ", clip.data.size(),
                                                   " numbers, not ", clip.frames, " frames of ",
                                                   joints, " joints"));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    return absl::UnavailableError(absl::StrCat("cannot create folder ", dir, ": ", ec.message()));
  }
  std::string prefix = options.prefix;
  if (prefix.empty()) prefix = fs::absolute(dir).lexically_normal().filename().string();
  if (prefix.empty() || prefix == "." || prefix == "..") {
    prefix = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  }
  if (prefix.empty()) prefix = "frame";

  std::set<std::string> existing;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (IsFrameFile(name, prefix)) existing.insert(name);
  }
  if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", dir, ": ", ec.message()));
  if (!existing.empty() && !options.overwrite) {
    return absl::AlreadyExistsError(absl::StrCat(dir, " already holds ", existing.size(),
                                                 " frame files (", *existing.begin(),
                                                 ", ...); refusing to overwrite them"));
  }

  const std::vector<float> ours = ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  for (int64_t f = 0; f < clip.frames; ++f) {
    const std::string name = absl::StrFormat("%s_%012d%s", prefix, f, kSuffix);
    const nlohmann::json j = OpenPoseFrameJson(ours.data() + f * kOurJoints * 3);
    if (absl::Status s = WriteFileAtomically((fs::path(dir) / name).string(), j.dump()); !s.ok()) {
      return s;
    }
    existing.erase(name);
  }
  for (const std::string& stale : existing) {
    fs::remove(fs::path(dir) / stale, ec);
    if (ec)
      return absl::UnavailableError(absl::StrCat("cannot remove ", stale, ": ", ec.message()));
  }
  return absl::OkStatus();
}

}  // namespace transmomo::formats
