// Benchmark characters; see characters.h.
#include "evaluation/characters.h"

#include <random>

#include "absl/strings/str_cat.h"
#include "mocap/bone_chains.h"
#include "mocap/joint_mapping.h"

namespace transmomo {
namespace {

int LowestCommonAncestor(const mocap::Skeleton& s, int a, int b) {
  for (int x = a; x >= 0; x = s.joints[x].parent) {
    if (x == b || s.IsAncestor(x, b)) return x;
  }
  return 0;
}

}  // namespace

std::vector<CharacterShape> BenchmarkCharacters(uint64_t seed) {
  //                     neck  shld  arm   fore  spine pelv  thigh shin
  std::vector<CharacterShape> presets = {
      {"original", {1, 1, 1, 1, 1, 1, 1, 1}, std::nullopt},
      {"long_legs", {1, 1, 1, 1, 0.95, 1, 1.3, 1.3}, std::nullopt},
      {"short_arms", {1, 1, 0.7, 0.7, 1, 1, 1, 1}, std::nullopt},
      {"child", {1.15, 0.8, 0.75, 0.75, 0.75, 0.8, 0.7, 0.7}, std::nullopt},
      {"tall_thin", {1.05, 0.8, 1.1, 1.1, 1.15, 0.8, 1.2, 1.2}, std::nullopt},
      {"short_broad", {0.9, 1.35, 0.9, 0.9, 0.85, 1.3, 0.8, 0.8}, std::nullopt},
      {"long_torso", {1.1, 1.05, 1, 1, 1.3, 1.1, 0.9, 0.9}, std::nullopt},
      {"long_arms", {1, 1.1, 1.3, 1.3, 1, 1, 1, 1}, std::nullopt},
      {"extreme", {1.3, 1.25, 1.45, 1.4, 1.2, 0.7, 0.6, 0.65}, std::nullopt},
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(0.95, 1.05);
  for (size_t i = 1; i < presets.size(); ++i) {
    for (auto& f : presets[i].factors) f *= jitter(rng);
  }
  return presets;
}

std::vector<CharacterShape> LimbGroupCharacters() {
  //                     neck  shld  arm   fore  spine pelv  thigh shin
  return {
      {"original", {1, 1, 1, 1, 1, 1, 1, 1}, std::nullopt},
      {"legs_long", {1, 1, 1, 1, 1, 1, 1.35, 1.35}, std::nullopt},
      {"arms_short", {1, 1, 0.65, 0.65, 1, 1, 1, 1}, std::nullopt},
      {"torso_long", {1, 1, 1, 1, 1.4, 1, 1, 1}, std::nullopt},
      {"head_big", {1.5, 1, 1, 1, 1, 1, 1, 1}, std::nullopt},
      {"shoulders_broad_hips_narrow", {1, 1.45, 1, 1, 1, 0.7, 1, 1}, std::nullopt},
      {"legs_short_arms_long", {1, 1, 1.3, 1.3, 1, 1, 0.7, 0.7}, std::nullopt},
      {"hips_wide_torso_short", {1, 1, 1, 1, 0.75, 1.4, 1, 1}, std::nullopt},
      {"child", {1.2, 0.75, 0.7, 0.7, 0.7, 0.8, 0.65, 0.65}, std::nullopt},
  };
}

std::vector<CharacterShape> SubjectCharacters(const std::vector<mocap::SubjectBody>& bodies) {
  std::vector<CharacterShape> out;
  for (const auto& b : bodies) {
    if (b.calibration != b.subject) continue;  // counted once, as its first subject
    CharacterShape c;
    c.name = absl::StrCat("cmu/", b.subject);
    c.body = b.body;
    out.push_back(std::move(c));
  }
  return out;
}

absl::StatusOr<std::vector<CharacterShape>> CharacterSet(const std::string& name, uint64_t seed,
                                                         const SubjectSetOptions& subjects) {
  if (name == "default") return BenchmarkCharacters(seed);
  if (name == "limb-groups") return LimbGroupCharacters();
  if (name == "cmu-subjects") {
    auto bodies = mocap::LoadSubjectBodies(subjects.folder);
    if (!bodies.ok()) return bodies.status();
    auto side = mocap::SplitBodies(*bodies, subjects.split, mocap::kBodyValidationFraction,
                                   mocap::kBodySplitSeed);
    auto set = SubjectCharacters(side);
    if (set.size() < 2) {
      return absl::InvalidArgumentError(absl::StrCat(
          "cmu-subjects: ", set.size(), " distinct bodies on that side of the split, need 2"));
    }
    return set;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown character set '", name, "' (default, limb-groups, cmu-subjects)"));
}

absl::StatusOr<mocap::Clip15> PlayOnCharacter(const mocap::MotionClip& clip,
                                              const CharacterShape& shape, double fps) {
  if (shape.body.has_value()) {
    mocap::LoadOptions options;
    options.target_fps = fps;
    auto c = mocap::MotionClipToClip15(clip, options);
    if (!c.ok()) return c.status();
    c->positions = mocap::TransferClipToBody(c->positions, c->num_frames, *shape.body);
    c->skeleton_id = absl::StrCat("body:", shape.name);
    c->ankle_to_head_m = shape.body->AnkleToHead();
    return c;
  }
  auto map = mocap::MapJoints15(clip.skeleton);
  if (!map.ok()) return map.status();
  mocap::MotionClip scaled = clip;
  const auto& f = shape.factors;
  mocap::LimbScales limbs;
  limbs.neck_head = f[0];
  limbs.r_upper_arm = limbs.l_upper_arm = f[2];
  limbs.r_forearm = limbs.l_forearm = f[3];
  limbs.spine = f[4];
  limbs.r_thigh = limbs.l_thigh = f[6];
  limbs.r_shin = limbs.l_shin = f[7];
  std::vector<mocap::ChainScale> chains;
  for (const auto& c : mocap::ChainScalesFor(limbs)) {
    // Spine and neck chains need mapped neck / mid-hip source joints; skip when absent.
    if (map->source[c.from15] < 0 || map->source[c.to15] < 0) continue;
    if (c.factor != 1.0) chains.push_back(c);
  }
  if (auto s = mocap::ScaleBoneChains(*map, chains, &scaled); !s.ok()) return s;
  const auto& sk = scaled.skeleton;
  auto widen = [&](int right15, int left15, double factor) -> absl::Status {
    const int r = map->source[right15], l = map->source[left15];
    const int lca = LowestCommonAncestor(sk, r, l);
    for (int j : {r, l}) {
      if (lca == j) continue;
      if (auto s = mocap::ScaleSourceChain(lca, j, factor, &scaled); !s.ok()) return s;
    }
    return absl::OkStatus();
  };
  if (f[1] != 1.0) {
    if (auto s = widen(mocap::kRShoulder, mocap::kLShoulder, f[1]); !s.ok()) return s;
  }
  if (f[5] != 1.0) {
    if (auto s = widen(mocap::kRHip, mocap::kLHip, f[5]); !s.ok()) return s;
  }
  mocap::LoadOptions options;
  options.target_fps = fps;
  return mocap::MotionClipToClip15(scaled, options);
}

}  // namespace transmomo
