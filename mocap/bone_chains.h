// bone_chains.h: "the same motion on another body": scale the bones along the
// chain between two mapped joints (e.g. hip -> knee = the thigh) while keeping
// every joint rotation and the root translation.
//
// Scaling a chain multiplies the local translation (rest OFFSET and every
// frame's animated translation) of each joint strictly below `from` down to
// and including `to` by the factor, so each bone keeps its direction and the
// distance from->to (measured along the chain) is multiplied by the factor.
// Everything hanging below `to` moves rigidly with it. Where several chains
// share joints, their factors multiply. Lengths stay in file units.
#ifndef TRANSMOMO_MOCAP_BONE_CHAINS_H_
#define TRANSMOMO_MOCAP_BONE_CHAINS_H_

#include <vector>

#include "absl/status/status.h"
#include "mocap/joint_mapping.h"
#include "mocap/motion_clip.h"

namespace transmomo::mocap {

struct ChainScale {
  int from15 = kLHip;   // our joint at the top of the chain (Joint15)
  int to15 = kLKnee;    // our joint at the bottom; its source must descend from from15's
  double factor = 1.0;  // > 0
};

// The usual limb groups: {RShoulder->RElbow, RElbow->RWrist, LShoulder->LElbow,
// LElbow->LWrist, RHip->RKnee, RKnee->RAnkle, LHip->LKnee, LKnee->LAnkle}
// (upper arm, forearm, thigh, shin per side), plus MidHip->Neck (spine) and
// Neck->Nose (neck + head) when those source joints are mapped.
struct LimbScales {
  double r_upper_arm = 1.0, r_forearm = 1.0, l_upper_arm = 1.0, l_forearm = 1.0;
  double r_thigh = 1.0, r_shin = 1.0, l_thigh = 1.0, l_shin = 1.0;
  double spine = 1.0;      // MidHip -> Neck source joints
  double neck_head = 1.0;  // Neck -> Nose (head) source joints
};
std::vector<ChainScale> ChainScalesFor(const LimbScales& scales);

// InvalidArgument if a factor is not > 0, a joint is unmapped (Neck/MidHip
// source -1), or `from` is not an ancestor of `to`. The clip is unchanged on error.
absl::Status ScaleBoneChains(const JointMap15& map, const std::vector<ChainScale>& scales,
                             MotionClip* clip);

// Same on raw skeleton indices: scales joints in (ancestor, descendant].
absl::Status ScaleSourceChain(int ancestor, int descendant, double factor, MotionClip* clip);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_BONE_CHAINS_H_
