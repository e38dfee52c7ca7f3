// joint_mapping.cc: name normalization, per-convention candidate names and the
// structural checks of MapJoints15.
#include "mocap/joint_mapping.h"

#include <algorithm>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace transmomo::mocap {
namespace {

// A body part's base names (already normalized), best first. A base marked
// `needs_child` is only accepted when the next joint of the limb (elbow for
// the shoulder, knee for the hip) is its direct child: classic BVH
// "LeftShoulder"/"LeftHip" are the shoulder/hip joints, but MotionBuilder's
// "LeftShoulder" is the clavicle.
struct Base {
  absl::string_view name;
  bool needs_child = false;
};

constexpr Base kShoulderBases[] = {{"arm"},     {"uparm"},         {"upperarm"},
                                   {"shldr"},   {"shldrbend"},     {"shoulderbend"},
                                   {"humerus"}, {"shoulder", true}};
constexpr Base kElbowBases[] = {{"forearm"},     {"lowarm"}, {"lowerarm"},
                                {"forearmbend"}, {"radius"}, {"elbow"}};
constexpr Base kWristBases[] = {{"wrist"}, {"hand"}};
constexpr Base kHipBases[] = {{"upleg"},     {"upperleg"}, {"thigh"},
                              {"thighbend"}, {"femur"},    {"hip", true}};
constexpr Base kKneeBases[] = {{"leg"},  {"lowleg"}, {"lowerleg"}, {"shin"},
                               {"calf"}, {"knee"},   {"tibia"},    {"shinbend"}};
constexpr Base kAnkleBases[] = {{"foot"}, {"ankle"}};
constexpr absl::string_view kHeadNames[] = {"head"};
constexpr absl::string_view kNeckNames[] = {"neck",        "lowerneck", "necklower",
                                            "necktwist01", "neck01",    "neck1"};
constexpr absl::string_view kMidHipNames[] = {"hips", "hip", "pelvis", "root"};

// Joint indices (non End Site) whose normalized name equals `name`.
int FindNormalized(const std::vector<std::string>& normalized, const Skeleton& sk,
                   absl::string_view name, int required_child) {
  for (size_t i = 0; i < normalized.size(); ++i) {
    if (sk.joints[i].is_end_site || normalized[i] != name) continue;
    if (required_child >= 0 && sk.joints[required_child].parent != static_cast<int>(i)) continue;
    return static_cast<int>(i);
  }
  return -1;
}

// Sided lookup: for each base (in order) tries "left<base>", "l<base>",
// "<base>left", "<base>l" (right: "right"/"r").
template <size_t N>
int FindSided(const std::vector<std::string>& normalized, const Skeleton& sk,
              const Base (&bases)[N], bool left, int child) {
  const absl::string_view word = left ? "left" : "right";
  const absl::string_view letter = left ? "l" : "r";
  for (const Base& base : bases) {
    if (base.needs_child && child < 0) continue;
    const std::string forms[] = {absl::StrCat(word, base.name), absl::StrCat(letter, base.name),
                                 absl::StrCat(base.name, word), absl::StrCat(base.name, letter)};
    for (const std::string& form : forms) {
      const int j = FindNormalized(normalized, sk, form, base.needs_child ? child : -1);
      if (j >= 0) return j;
    }
  }
  return -1;
}

template <size_t N>
int FindAny(const std::vector<std::string>& normalized, const Skeleton& sk,
            const absl::string_view (&names)[N]) {
  for (absl::string_view n : names) {
    const int j = FindNormalized(normalized, sk, n, -1);
    if (j >= 0) return j;
  }
  return -1;
}

}  // namespace

absl::string_view Joint15Name(int joint15) {
  if (joint15 < 0 || joint15 >= kNumJoints15) return "?";
  const std::string_view name = ::transmomo::kJointNames[joint15];
  return absl::string_view(name.data(), name.size());
}

std::string NormalizeJointName(absl::string_view name) {
  if (const size_t colon = name.rfind(':'); colon != absl::string_view::npos) {
    name = name.substr(colon + 1);
  }
  std::string out;
  out.reserve(name.size());
  for (char c : name) {
    if (c == ' ' || c == '_' || c == '-' || c == '.' || c == '|' || c == '\t') continue;
    out.push_back(absl::ascii_tolower(static_cast<unsigned char>(c)));
  }
  for (absl::string_view prefix : {"ccbase", "bip001", "bip01", "mixamorig"}) {
    if (absl::StartsWith(out, prefix)) {
      out.erase(0, prefix.size());
      break;
    }
  }
  return out;
}

absl::StatusOr<JointMap15> MapJoints15(const Skeleton& skeleton) {
  std::vector<std::string> normalized;
  normalized.reserve(skeleton.joints.size());
  for (const Joint& j : skeleton.joints) normalized.push_back(NormalizeJointName(j.name));

  JointMap15 map;
  map.source.fill(-1);
  map.source[kNose] = FindAny(normalized, skeleton, kHeadNames);
  map.source[kNeck] = FindAny(normalized, skeleton, kNeckNames);
  map.source[kMidHip] = FindAny(normalized, skeleton, kMidHipNames);
  for (bool left : {false, true}) {
    const int wrist = left ? kLWrist : kRWrist;
    const int elbow = left ? kLElbow : kRElbow;
    const int shoulder = left ? kLShoulder : kRShoulder;
    const int ankle = left ? kLAnkle : kRAnkle;
    const int knee = left ? kLKnee : kRKnee;
    const int hip = left ? kLHip : kRHip;
    map.source[wrist] = FindSided(normalized, skeleton, kWristBases, left, -1);
    map.source[elbow] = FindSided(normalized, skeleton, kElbowBases, left, -1);
    map.source[shoulder] = FindSided(normalized, skeleton, kShoulderBases, left, map.source[elbow]);
    map.source[ankle] = FindSided(normalized, skeleton, kAnkleBases, left, -1);
    map.source[knee] = FindSided(normalized, skeleton, kKneeBases, left, -1);
    map.source[hip] = FindSided(normalized, skeleton, kHipBases, left, map.source[knee]);
  }

  std::vector<absl::string_view> missing;
  for (int k = 0; k < kNumJoints15; ++k) {
    if (k == kNeck || k == kMidHip) continue;
    if (map.source[k] < 0) missing.push_back(Joint15Name(k));
  }
  if (!missing.empty()) {
    return absl::NotFoundError(absl::StrCat(
        "cannot map the skeleton to our 15 joints; missing: ", absl::StrJoin(missing, ", "),
        ". The file's joints: ", skeleton.JointNamesForError()));
  }
  // Each limb must run down the hierarchy, and no source joint may serve twice.
  constexpr int kChains[][3] = {{kRShoulder, kRElbow, kRWrist},
                                {kLShoulder, kLElbow, kLWrist},
                                {kRHip, kRKnee, kRAnkle},
                                {kLHip, kLKnee, kLAnkle}};
  for (const auto& chain : kChains) {
    for (int k = 0; k + 1 < 3; ++k) {
      const int a = map.source[chain[k]];
      const int b = map.source[chain[k + 1]];
      if (!skeleton.IsAncestor(a, b)) {
        return absl::InvalidArgumentError(
            absl::StrCat("joint mapping is not a chain: ", Joint15Name(chain[k]), " <- '",
                         skeleton.joints[a].name, "' is not an ancestor of ",
                         Joint15Name(chain[k + 1]), " <- '", skeleton.joints[b].name, "'"));
      }
    }
  }
  for (int a = 0; a < kNumJoints15; ++a) {
    for (int b = a + 1; b < kNumJoints15; ++b) {
      if (map.source[a] >= 0 && map.source[a] == map.source[b]) {
        return absl::InvalidArgumentError(
            absl::StrCat("joint mapping uses '", skeleton.joints[map.source[a]].name, "' for both ",
                         Joint15Name(a), " and ", Joint15Name(b)));
      }
    }
  }
  return map;
}

std::array<Vec3, kNumJoints15> Extract15(const JointMap15& map, const std::vector<Vec3>& global,
                                         CenterJointMode mode) {
  std::array<Vec3, kNumJoints15> out;
  for (int k = 0; k < kNumJoints15; ++k) {
    if (map.source[k] >= 0) out[k] = global[map.source[k]];
  }
  const Vec3 mid_shoulders = 0.5 * (out[kRShoulder] + out[kLShoulder]);
  const Vec3 mid_hips = 0.5 * (out[kRHip] + out[kLHip]);
  if (mode == CenterJointMode::kMidpoints || map.source[kNeck] < 0) out[kNeck] = mid_shoulders;
  if (mode == CenterJointMode::kMidpoints || map.source[kMidHip] < 0) out[kMidHip] = mid_hips;
  return out;
}

}  // namespace transmomo::mocap
