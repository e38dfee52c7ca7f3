// OpenPose BODY_25 JSON folder writer; see openpose_writer.h.
#include "formats/openpose_writer.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "formats/body_parts.h"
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
  const std::vector<float> body25 = AssembleBody25(1, joints15, BodyParts());
  return OpenPoseBody25FrameJson(body25.data(), nullptr, nullptr, nullptr, 0);
}

std::optional<nlohmann::json> OpenPosePersonJson(const float* body25, const float* hand_left,
                                                 const float* hand_right, const float* face,
                                                 int face_points) {
  bool any = false;
  // `points` points of `from` (nullptr: none, written []) as `write_points` triples.
  auto part = [&](const float* from, int points, int write_points) {
    if (from == nullptr) return std::vector<double>();
    std::vector<double> out(static_cast<size_t>(write_points) * 3, 0.0);
    for (int k = 0; k < points; ++k) {
      const float* p = from + 3 * k;
      if (IsMissing(p[0], p[1], p[2])) continue;
      any = true;
      out[3 * k] = Round(p[0], 3);
      out[3 * k + 1] = Round(p[1], 3);
      out[3 * k + 2] = Round(p[2], 6);
    }
    return out;
  };
  const std::vector<double> pose = part(body25, kBody25Joints, kBody25Joints);
  const std::vector<double> left = part(hand_left, kHandPoints, kHandPoints);
  const std::vector<double> right = part(hand_right, kHandPoints, kHandPoints);
  const std::vector<double> face70 = part(face, face_points, kFacePointsWithPupils);
  if (!any) return std::nullopt;
  const nlohmann::json empty = nlohmann::json::array();
  return nlohmann::json{{"person_id", {-1}},
                        {"pose_keypoints_2d", pose},
                        {"face_keypoints_2d", face70},
                        {"hand_left_keypoints_2d", left},
                        {"hand_right_keypoints_2d", right},
                        {"pose_keypoints_3d", empty},
                        {"face_keypoints_3d", empty},
                        {"hand_left_keypoints_3d", empty},
                        {"hand_right_keypoints_3d", empty}};
}

nlohmann::json OpenPoseBody25FrameJson(const float* body25, const float* hand_left,
                                       const float* hand_right, const float* face,
                                       int face_points) {
  nlohmann::json people = nlohmann::json::array();
  if (auto person = OpenPosePersonJson(body25, hand_left, hand_right, face, face_points)) {
    people.push_back(*std::move(person));
  }
  return {{"version", 1.3}, {"people", std::move(people)}};
}

absl::Status WriteOpenPoseFolder(const KeypointClip& clip, const std::string& dir,
                                 const OpenPoseWriteOptions& options) {
  // Every person of a scene, or the clip; the frame size and rate are not this writer's
  // business.
  KeypointClip sized = clip;
  sized.width = sized.height = 1, sized.fps = 1;
  for (KeypointClip& one : sized.everyone) one.width = one.height = 1, one.fps = 1;
  if (absl::Status s = ValidateClip(sized); !s.ok()) return s;
  absl::StatusOr<std::vector<PersonToWrite>> people = PeopleToWrite(sized);
  if (!people.ok()) return people.status();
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

  std::vector<std::vector<float>> body25;
  for (const PersonToWrite& p : *people) {
    const KeypointClip& c = *p.clip;
    body25.push_back(
        c.layout == KeypointLayout::kBody25 ? c.data : ToBody25(c.layout, c.frames, c.data.data()));
  }
  // Frame f of a part [frames, points, 3], or nullptr when the clip has none.
  auto at = [&](const std::vector<float>& part, int points, int64_t f) -> const float* {
    return part.empty() ? nullptr : part.data() + f * points * 3;
  };
  for (int64_t f = 0; f < clip.frames; ++f) {
    const std::string name = absl::StrFormat("%s_%012d%s", prefix, f, kSuffix);
    nlohmann::json persons = nlohmann::json::array();
    for (size_t k = 0; k < people->size(); ++k) {
      const KeypointClip& c = *(*people)[k].clip;
      const int64_t i = f - (*people)[k].first_frame;
      if (i < 0 || i >= c.frames) continue;
      auto person = OpenPosePersonJson(
          body25[k].data() + i * kBody25Joints * 3, at(c.hand_left, kHandPoints, i),
          at(c.hand_right, kHandPoints, i), at(c.face, c.face_points, i), c.face_points);
      if (person) persons.push_back(*std::move(person));
    }
    const nlohmann::json j = {{"version", 1.3}, {"people", std::move(persons)}};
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
