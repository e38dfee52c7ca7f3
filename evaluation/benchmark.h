// The ground-truth retargeting benchmark (the paper's Table 1 protocol on our mocap):
// every motion is played on every benchmark character (characters.h), turned so that the body's
// mean facing is +Z (toward the camera at yaw 0), and seen from one random yaw per motion,
// shared by all characters (orthographic, no pitch). For characters c1 != c2 and
// motions i, j: source = c1 doing i, target = c2 doing j. Protocols:
//   source-view (the paper's): prediction = retarget(motion of the source, body of the target,
//     view of the source); truth = c2 doing i in i's view;
//   target-view (what the service returns by default): the prediction uses the target's view
//     code; truth = c2 doing i in j's view; the rule-based baselines keep the source's view;
//   novel-view: the target-view retarget turned by 0, 45, 90, 135, 180 degrees (Decode's yaw)
//     against the truth at j's yaw plus that angle;
//   reference-still (what people who animate a photo have): the target is one frame of c2
//     doing j (BenchmarkOptions::still_frame), the truth as in source-view; the still rules of
//     video pipelines (still_rules.h) are scored beside LN from the still.
// An "oracle_ln" ceiling is reported in the view-changing protocols: the source's 3D limbs
// rescaled to the target's true 3D lengths and projected at the true yaw (it knows the answer's
// camera and the true lengths, so it is not a method). Full-length clips, every frame.
// Errors: metrics.h. Baselines: baselines.h.
#ifndef TRANSMOMO_EVALUATION_BENCHMARK_H_
#define TRANSMOMO_EVALUATION_BENCHMARK_H_

#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "evaluation/characters.h"
#include "evaluation/metrics.h"
#include "model/keypoint_preparation.h"
#include "model/network_rate.h"
#include "model/retargeter.h"

namespace transmomo {

struct BenchmarkMotion {
  std::string name;  // clip path
  std::string performer;
  double fps = 30;                       // the rate the clip is played at (BuildBenchmark's fps)
  double yaw = 0;                        // radians, the view of this motion
  std::vector<torch::Tensor> positions;  // per character: [T, 15, 3], metres, Y up, facing +Z
  std::vector<torch::Tensor> views;      // per character: [T, 15, 2] seen at `yaw`, metres, y down
  std::vector<double> heights;           // per character: rest ankle-to-head height, metres
  // Equal for motions whose performers have the same skeleton (mocap::Clip15::skeleton_id of
  // the original character).
  std::string skeleton_id;
  // The skeleton family of the bodies it is played on: the performer's (mocap::ClipInfo::family,
  // e.g. "cmu_daz", "bandai_namco"), or "real_bodies" for characters that are real bodies.
  std::string family;
  std::vector<torch::Tensor> group_lengths;  // per character: [8] median 3D lengths, metres
};

// [T, 15, 3] (metres, Y up) seen at `yaw` (ProjectWindow, no pitch): [T, 15, 2].
torch::Tensor ProjectAtYaw(const torch::Tensor& positions, double yaw);

enum class Protocol { kSourceView, kTargetView, kNovelView, kReferenceStill };
absl::StatusOr<Protocol> ParseProtocol(const std::string& name);  // "source-view", ...
std::string ProtocolName(Protocol protocol);

// The novel-view protocol's offsets from the target's yaw, degrees.
inline constexpr double kNovelViewDegrees[] = {0, 45, 90, 135, 180};

// Loads each clip, plays it on every character at `fps` (30, the model's training rate, by
// default), projects it at a seeded yaw per motion. Clips that fail to load are reported in
// `failures` and skipped.
absl::StatusOr<std::vector<BenchmarkMotion>> BuildBenchmark(
    const std::vector<std::string>& clip_paths, const std::vector<CharacterShape>& characters,
    uint64_t seed, std::vector<std::string>* failures, double fps = 30.0);

struct MethodResult {
  ErrorSums all, same_motion, different_motion;
  // By the skeleton family of the truth's body (BenchmarkMotion::family).
  std::map<std::string, ErrorSums> by_family;
};

struct BenchmarkResult {
  int64_t pairs = 0;
  // Pairs left out because the service's preparation refuses a clip (e.g. too few points seen),
  // with the first reasons.
  int64_t refused_pairs = 0;
  std::vector<std::string> refusals;
  // What the learned methods' preparation repaired, summed over the clips it prepared.
  int64_t filled_points = 0, outliers_dropped = 0, swaps_undone = 0, prepared_clips = 0;
  double truth_limb_cv = 0;  // the truth's mean limb-length variation (metrics.h), per pair
  // "transmomo", "limb_norm", "edn_global", "identity", and "oracle_ln" in the view-changing
  // protocols; in novel-view, "transmomo@45" etc. per offset ("transmomo" is their mean).
  // The filtered rules: "limb_norm_sg" and "limb_norm_euro" (the rule on inputs filtered by
  // Savitzky-Golay 7/2 or One-Euro, temporal_filters.h), and in reference-still
  // "musepose_rule_sg", "unianimate_rule_sg" (the dance filtered; a still cannot be).
  std::map<std::string, MethodResult> methods;
  // How well each method knows the target's body: the LengthErrors (metrics.h) of its
  // per-limb-group length estimate of each target clip (or still), in the clip's units (body
  // heights x Placement::scale), against the target character's median 3D lengths, and their
  // ProportionErrors (the common scale removed), summed over the distinct targets of the pairs.
  //   "transmomo_floored": Lift::lengths (the rescale in the source's view),
  //   "transmomo_fused": Lift::depth_lengths (the lift's depth, the rescale when it turns),
  //   "transmomo_decoded": EncodedSequence::limb_lengths (the network's 3D reconstruction),
  //   "limb_norm": LN's, the maximum over frames of each group's 2D length (MaxGroupLengths2d).
  struct LengthErrors {
    std::array<double, 8> sum{}, proportions_sum{};
    int64_t clips = 0;
    double group_mean(int g) const { return clips > 0 ? sum[g] / clips : 0; }
    double mean() const;              // over the groups
    double proportions_mean() const;  // over the groups
  };
  std::map<std::string, LengthErrors> length_errors;
};

struct BenchmarkOptions {
  int64_t max_pairs = 2000;  // pairs sampled (seeded) when there are more
  uint64_t seed = 123;
  Protocol protocol = Protocol::kSourceView;
  // Source-view protocol: also score diagnostics of the lifted limb normalization
  // ("transmomo_lifted", Retargeter::RetargetLiftedLimbs, always scored there): "diag_*" rows
  // that swap one of its inputs for the truth (see benchmark.cc).
  bool diagnostics = false;
  // Clips slower than this go through the network at its training rate, as the service runs
  // them (network_rate.h); 0 runs every clip at its own rate.
  double min_native_fps = kMinNativeFps;
  // Reference-still protocol: which frame of the target clip is the still.
  enum class StillFrame { kMiddle, kRandom };
  StillFrame still_frame = StillFrame::kMiddle;
  // The truth on the target's body (TruthFor); false: on the source performer's skeleton with
  // the target character's changes, which no method can see when the performers differ.
  bool truth_on_target_body = true;
  // Detector faults (training/detector_noise.h) of this strength added to every clip the
  // methods see, sources and targets alike, seeded per character and motion (one detector run
  // per video); the truth stays clean. 0: the clean clips.
  double input_noise = 0;
  // How the learned methods prepare what they see, as the service does by default.
  PrepareOptions prepare = ServingPrepareOptions();
  // The rules' preparation: points under this confidence are missing (DWPose draws only points
  // above 0.3), filled by linear interpolation.
  float rule_min_confidence = 0.3f;
};

// The still's frame index in a clip of `frames` frames (kRandom: seeded by seed and the clip).
int64_t StillFrameIndex(BenchmarkOptions::StillFrame how, int64_t frames, uint64_t seed,
                        int motion);

// Clip `view` [T, 15, 2] (float, in `height`'s units) as a detector gives it: with faults of
// `strength` (training/detector_noise.h, seeded) and their confidences, or as it is (no
// confidences) at strength 0.
Keypoints2d ObservedByDetector(const torch::Tensor& view, double height, double strength,
                               uint64_t seed, double fps);

// The oracle-view limb normalization: [T, 15, 3] source positions rescaled per limb group to
// the target's time-mean 3D lengths (left and right averaged), then seen at `yaw`.
torch::Tensor OracleLimbNormalization(const torch::Tensor& source3d, const torch::Tensor& target3d,
                                      double yaw);

// One evaluated pair, for figures.
struct PairPrediction {
  int c1, c2, i, j;
  torch::Tensor source, target, prediction, truth;  // [T, 15, 2]
};

// The truth of pair (c2 doing i; target motion j) under `protocol`, turned further by
// `extra_yaw` radians (novel-view offsets): [T_i, 15, 2], on the target's body.
// With on_target_body false: c2 doing i as it is (the source performer's proportions).
torch::Tensor TruthFor(Protocol protocol, const std::vector<BenchmarkMotion>& motions, int c2,
                       int i, int j, double extra_yaw = 0, bool on_target_body = true);

// Rotation about +Y that makes positions [T, 15, 3] face +Z on average (see benchmark.cc).
double CanonicalHeading(const torch::Tensor& positions);

// Runs the benchmark; `retargeter` may be null (baselines only).
BenchmarkResult RunBenchmark(const std::vector<BenchmarkMotion>& motions,
                             const Retargeter* retargeter, const BenchmarkOptions& options);

// The learned prediction for one pair (for figures and tests).
torch::Tensor PredictPair(const Retargeter& retargeter, const BenchmarkMotion& source_motion,
                          int c1, const BenchmarkMotion& target_motion, int c2);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_BENCHMARK_H_
