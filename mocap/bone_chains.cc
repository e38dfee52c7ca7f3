// bone_chains.cc: chain lookup and per-joint translation scaling.
#include "mocap/bone_chains.h"

#include "absl/strings/str_cat.h"

namespace transmomo::mocap {

std::vector<ChainScale> ChainScalesFor(const LimbScales& s) {
  return {{kRShoulder, kRElbow, s.r_upper_arm},
          {kRElbow, kRWrist, s.r_forearm},
          {kLShoulder, kLElbow, s.l_upper_arm},
          {kLElbow, kLWrist, s.l_forearm},
          {kRHip, kRKnee, s.r_thigh},
          {kRKnee, kRAnkle, s.r_shin},
          {kLHip, kLKnee, s.l_thigh},
          {kLKnee, kLAnkle, s.l_shin},
          {kMidHip, kNeck, s.spine},
          {kNeck, kNose, s.neck_head}};
}

absl::Status ScaleBoneChains(const JointMap15& map, const std::vector<ChainScale>& scales,
                             MotionClip* clip) {
  // Validate everything first so the clip is untouched on error.
  std::vector<double> factor(clip->num_joints(), 1.0);
  for (const ChainScale& s : scales) {
    if (s.from15 < 0 || s.from15 >= kNumJoints15 || s.to15 < 0 || s.to15 >= kNumJoints15) {
      return absl::InvalidArgumentError("chain endpoint is not one of our 15 joints");
    }
    if (!(s.factor > 0)) {
      return absl::InvalidArgumentError(absl::StrCat("chain ", Joint15Name(s.from15), "->",
                                                     Joint15Name(s.to15), ": factor ", s.factor,
                                                     " is not > 0"));
    }
    if (s.factor == 1.0) continue;
    const int from = map.source[s.from15];
    const int to = map.source[s.to15];
    if (from < 0 || to < 0) {
      return absl::InvalidArgumentError(absl::StrCat("chain ", Joint15Name(s.from15), "->",
                                                     Joint15Name(s.to15),
                                                     ": endpoint has no source joint"));
    }
    std::vector<int> chain = clip->skeleton.ChainBelow(from, to);
    if (chain.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("chain ", Joint15Name(s.from15), "->", Joint15Name(s.to15), ": '",
                       clip->skeleton.joints[from].name, "' is not an ancestor of '",
                       clip->skeleton.joints[to].name, "'"));
    }
    for (int j : chain) factor[j] *= s.factor;
  }
  for (int j = 1; j < clip->num_joints(); ++j) {
    if (factor[j] != 1.0) ScaleJointTranslations(j, factor[j], clip);
  }
  return absl::OkStatus();
}

absl::Status ScaleSourceChain(int ancestor, int descendant, double factor, MotionClip* clip) {
  if (!(factor > 0)) return absl::InvalidArgumentError("factor must be > 0");
  std::vector<int> chain = clip->skeleton.ChainBelow(ancestor, descendant);
  if (chain.empty()) return absl::InvalidArgumentError("ancestor is not above descendant");
  for (int j : chain) ScaleJointTranslations(j, factor, clip);
  return absl::OkStatus();
}

}  // namespace transmomo::mocap
