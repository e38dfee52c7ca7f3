// The ground-truth benchmark; see benchmark.h.
#include "evaluation/benchmark.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "evaluation/baselines.h"
#include "evaluation/still_rules.h"
#include "evaluation/temporal_filters.h"
#include "mocap/clip_loader.h"
#include "model/lifting.h"
#include "model/perturbation.h"
#include "model/skeleton.h"
#include "training/detector_noise.h"
#include "training/mocap_sampler.h"

namespace transmomo {

torch::Tensor ProjectAtYaw(const torch::Tensor& positions, double yaw) {
  auto p = positions.contiguous();
  auto out = torch::empty({p.size(0), kNumJoints, 2});
  ProjectWindow(p.data_ptr<float>(), p.size(0), yaw, 0.0, false, out.data_ptr<float>());
  return out;
}

namespace {

constexpr std::pair<Protocol, absl::string_view> kProtocolNames[] = {
    {Protocol::kSourceView, "source-view"},
    {Protocol::kTargetView, "target-view"},
    {Protocol::kNovelView, "novel-view"},
    {Protocol::kReferenceStill, "reference-still"},
};

}  // namespace

absl::StatusOr<Protocol> ParseProtocol(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& [p, n] : kProtocolNames) {
    if (name == n) return p;
    names.emplace_back(n);
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown protocol '", name, "' (", absl::StrJoin(names, ", "), ")"));
}

std::string ProtocolName(Protocol protocol) {
  for (const auto& [p, n] : kProtocolNames) {
    if (p == protocol) return std::string(n);
  }
  return "?";
}

torch::Tensor OracleLimbNormalization(const torch::Tensor& source3d, const torch::Tensor& target3d,
                                      double yaw) {
  auto group_lengths = [](const torch::Tensor& j) {
    auto sum = torch::zeros({kNumLimbGroups}), count = torch::zeros({kNumLimbGroups});
    for (const auto& limb : kLimbs) {
      auto len = (j.select(1, limb.child) - j.select(1, limb.parent)).norm(2, -1).mean();
      sum[limb.group] += len;
      count[limb.group] += 1;
    }
    return sum / count;
  };
  auto ratio = group_lengths(target3d) / group_lengths(source3d).clamp_min(1e-6);
  auto scaled = ScaleLimbs(source3d.unsqueeze(0), GroupToLimbFactors(ratio.unsqueeze(0)));
  return ProjectAtYaw(scaled.squeeze(0), yaw);
}

namespace {

// Mocap positions [T, 15, 3] (x, y up, z) seen by the camera of `yaw` as (u, depth, v), the
// decoder's layout, with (u, v) = ProjectAtYaw's 2D.
torch::Tensor SourceIn3d(const torch::Tensor& p, double yaw) {
  const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
  auto x = p.select(2, 0), y = p.select(2, 1), z = p.select(2, 2);
  return torch::stack({c * x + s * z, -s * x + c * z, -y}, 2);
}

// Turns positions [T, 15, 3] about +Y by `angle` (ProjectWindow's yaw convention).
torch::Tensor RotateAboutUp(const torch::Tensor& p, double angle) {
  const float c = static_cast<float>(std::cos(angle)), s = static_cast<float>(std::sin(angle));
  auto x = p.select(2, 0), y = p.select(2, 1), z = p.select(2, 2);
  return torch::stack({c * x + s * z, y, -s * x + c * z}, 2);
}

// The rotation about +Y that makes the clip's mean facing +Z (toward the camera at yaw 0):
// its time-mean right-pointing axis ((RShoulder - LShoulder) + (RHip - LHip)) / 2, the body
// axis of the reference's get_body_basis, is turned to -X.
}  // namespace

double CanonicalHeading(const torch::Tensor& p) {
  auto right = ((p.select(1, kRShoulder) - p.select(1, kLShoulder)) +
                (p.select(1, kRHip) - p.select(1, kLHip)))
                   .mean(0) *
               0.5;
  const double x = right[0].item<double>(), z = right[2].item<double>();
  return std::atan2(z, x) + 3.14159265358979323846;
}

int64_t StillFrameIndex(BenchmarkOptions::StillFrame how, int64_t frames, uint64_t seed,
                        int motion) {
  if (how == BenchmarkOptions::StillFrame::kMiddle) return frames / 2;
  std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(motion));
  return std::uniform_int_distribution<int64_t>(0, frames - 1)(rng);
}

torch::Tensor TruthFor(Protocol protocol, const std::vector<BenchmarkMotion>& motions, int c2,
                       int i, int j, double extra_yaw, bool on_target_body) {
  const bool source_view =
      protocol == Protocol::kSourceView || protocol == Protocol::kReferenceStill;
  const bool same_body = !on_target_body || motions[i].skeleton_id == motions[j].skeleton_id;
  if (source_view && extra_yaw == 0 && same_body) return motions[i].views[c2];
  const double yaw = (source_view ? motions[i].yaw : motions[j].yaw) + extra_yaw;
  if (same_body) return ProjectAtYaw(motions[i].positions[c2], yaw);
  auto ratio = motions[j].group_lengths[c2] / motions[i].group_lengths[c2];
  auto moved =
      ScaleLimbs(motions[i].positions[c2].unsqueeze(0), GroupToLimbFactors(ratio.unsqueeze(0)));
  return ProjectAtYaw(moved.squeeze(0), yaw);
}

absl::StatusOr<std::vector<BenchmarkMotion>> BuildBenchmark(
    const std::vector<std::string>& clip_paths, const std::vector<CharacterShape>& characters,
    uint64_t seed, std::vector<std::string>* failures, double fps) {
  std::vector<BenchmarkMotion> motions;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> yaw_dist(0, 2 * 3.14159265358979323846);
  for (const auto& path : clip_paths) {
    const double yaw = yaw_dist(rng);  // drawn for every listed clip: stable if one fails
    auto clip = mocap::LoadMotionClip(path);
    if (!clip.ok()) {
      failures->push_back(absl::StrCat(path, ": ", clip.status().message()));
      continue;
    }
    BenchmarkMotion m;
    m.name = path;
    m.fps = fps;
    m.performer = clip->info.performer;
    m.yaw = yaw;
    bool ok = true;
    double heading = 0;  // shared by all characters: the same root rotations
    for (const auto& shape : characters) {
      auto c = PlayOnCharacter(*clip, shape, fps);
      if (!c.ok()) {
        failures->push_back(absl::StrCat(path, " (", shape.name, "): ", c.status().message()));
        ok = false;
        break;
      }
      auto positions =
          torch::from_blob(c->positions.data(), {c->num_frames, kNumJoints, 3}).clone();
      // Clips come with arbitrary world headings; yaws are relative to the body's mean facing,
      // so that "the view of clip j" means the same thing for every motion.
      if (m.positions.empty()) heading = CanonicalHeading(positions);
      positions = RotateAboutUp(positions, heading);
      m.views.push_back(ProjectAtYaw(positions, yaw));
      m.positions.push_back(positions);
      m.heights.push_back(c->ankle_to_head_m);
      if (m.skeleton_id.empty()) m.skeleton_id = c->skeleton_id;
      if (m.family.empty()) m.family = shape.body.has_value() ? "real_bodies" : clip->info.family;
      m.group_lengths.push_back(MedianGroupLengths(positions.unsqueeze(0)).squeeze(0));
    }
    if (ok && !m.views.empty() && m.views[0].size(0) > 0) motions.push_back(std::move(m));
  }
  if (motions.empty()) return absl::NotFoundError("no benchmark clip could be loaded");
  return motions;
}

double BenchmarkResult::LengthErrors::mean() const {
  double total = 0;
  for (int g = 0; g < 8; ++g) total += group_mean(g);
  return total / 8;
}

double BenchmarkResult::LengthErrors::proportions_mean() const {
  double total = 0;
  for (double v : proportions_sum) total += v;
  return clips > 0 ? total / (8.0 * static_cast<double>(clips)) : 0;
}

torch::Tensor PredictPair(const Retargeter& retargeter, const BenchmarkMotion& source_motion,
                          int c1, const BenchmarkMotion& target_motion, int c2) {
  auto src = retargeter.Encode(source_motion.views[c1]);
  auto tgt = retargeter.EncodeStructure(target_motion.views[c2]);
  return retargeter.Retarget(src, tgt, src.view).joints2d;
}

Keypoints2d ObservedByDetector(const torch::Tensor& view, double height, double strength,
                               uint64_t seed, double fps) {
  auto v = view.contiguous();
  Keypoints2d k;
  k.frames = v.size(0);
  k.xy.assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
  if (strength > 0) {
    DetectorNoiseOptions options;
    options.strength = strength;
    options.fps = fps;
    auto noisy = AddDetectorNoise(k.xy, k.frames, height, seed, options);
    TORCH_CHECK(noisy.ok(), std::string(noisy.status().message()));
    k.xy = std::move(noisy->xy);
    k.confidence = std::move(noisy->confidence);
  }
  return k;
}

namespace {

// Frame `frame` of `clip` alone.
Keypoints2d OneFrame(const Keypoints2d& clip, int64_t frame) {
  Keypoints2d k;
  k.frames = 1;
  k.xy.assign(clip.xy.begin() + frame * kNumJoints * 2,
              clip.xy.begin() + (frame + 1) * kNumJoints * 2);
  if (!clip.confidence.empty()) {
    k.confidence.assign(clip.confidence.begin() + frame * kNumJoints,
                        clip.confidence.begin() + (frame + 1) * kNumJoints);
  }
  return k;
}

// The first frame at or after `from` (wrapping) in which the 13 detected joints all have a
// confidence of at least `min_confidence` and are not (0, 0): the still a user would pick.
int64_t WellSeenFrame(const Keypoints2d& clip, int64_t from, float min_confidence) {
  for (int64_t k = 0; k < clip.frames; ++k) {
    const int64_t f = (from + k) % clip.frames;
    bool ok = true;
    for (int j = 0; j < kNumJoints && ok; ++j) {
      if (j == kNeck || j == kMidHip) continue;
      const float c = clip.confidence.empty() ? 1.0f : clip.confidence[f * kNumJoints + j];
      const float* p = &clip.xy[(f * kNumJoints + j) * 2];
      ok = c >= min_confidence && !(p[0] == 0 && p[1] == 0);
    }
    if (ok) return f;
  }
  return from;
}

// One clip as the methods see it: prepared as the service does (the learned methods), and
// filled, then filtered (the rules); each unset where its preparation refuses the clip.
struct ClipInputs {
  std::optional<torch::Tensor> learned;  // [T, 15, 2]
  struct Rules {
    torch::Tensor raw, savitzky_golay, one_euro;  // [T, 15, 2] each
  };
  std::optional<Rules> rules;
};

}  // namespace

namespace {

using Scored = std::vector<std::tuple<std::string, torch::Tensor, torch::Tensor>>;
using CodeCache = std::map<std::pair<int, int>, EncodedSequence>;

// Every (c1, c2, i, j) with c1 != c2: the motion of motion i on character c1 onto the body of
// character c2 (in motion j), sampled down to `max_pairs` with `seed`, in order.
std::vector<std::array<int, 4>> BenchmarkPairs(int characters, int motions, int64_t max_pairs,
                                               uint64_t seed) {
  std::vector<std::array<int, 4>> pairs;
  for (int c1 = 0; c1 < characters; ++c1)
    for (int c2 = 0; c2 < characters; ++c2)
      if (c1 != c2)
        for (int i = 0; i < motions; ++i)
          for (int j = 0; j < motions; ++j) pairs.push_back({c1, c2, i, j});
  std::mt19937_64 rng(seed);
  if (static_cast<int64_t>(pairs.size()) > max_pairs) {
    std::shuffle(pairs.begin(), pairs.end(), rng);
    pairs.resize(max_pairs);
    std::sort(pairs.begin(), pairs.end());
  }
  return pairs;
}

// One pair as the methods see it.
struct PairView {
  int c1, c2, i, j;
  const torch::Tensor* source;  // the learned methods' clips, [T, 15, 2]
  const torch::Tensor* target;
  const ClipInputs::Rules* source_rules;
  const ClipInputs::Rules* target_rules;
  const NetworkRate* source_rate;
  const EncodedSequence* src = nullptr;  // codes, with a model
  const EncodedSequence* tgt = nullptr;
  int truth_body = 0;  // the motion whose c2 body the truth has
  // A network-rate result of the source back at the source's frames.
  torch::Tensor Back(const torch::Tensor& x) const { return source_rate->FromNetwork(x); }
};

// One benchmark run: the clips as the methods see them and the codes, each made on first use,
// the pairs scored into the result.
class BenchmarkRun {
 public:
  BenchmarkRun(const std::vector<BenchmarkMotion>& motions, const Retargeter* retargeter,
               const BenchmarkOptions& options)
      : motions_(motions),
        retargeter_(retargeter),
        o_(options),
        novel_(options.protocol == Protocol::kNovelView),
        still_(options.protocol == Protocol::kReferenceStill),
        target_view_(options.protocol == Protocol::kTargetView || novel_),
        lifted_(retargeter != nullptr),
        diagnose_(lifted_ && options.diagnostics && !target_view_ && !still_) {}

  BenchmarkResult Run() {
    torch::InferenceMode guard;
    const int nc = static_cast<int>(motions_[0].views.size());
    const int nm = static_cast<int>(motions_.size());
    for (const auto& [c1, c2, i, j] : BenchmarkPairs(nc, nm, o_.max_pairs, o_.seed)) {
      ScorePair(c1, c2, i, j);
    }
    if (result_.pairs > 0) result_.truth_limb_cv /= static_cast<double>(result_.pairs);
    AddLengthErrors();
    return std::move(result_);
  }

 private:
  static constexpr double kDeg = 3.14159265358979323846 / 180.0;

  // Clips as the methods see them, per (character, motion, as a still), made on first use from
  // the detector's output (noisy or clean; a still: its best-seen frame).
  const ClipInputs& InputsOf(int c, int m, bool as_still) {
    auto key = std::make_tuple(c, m, as_still);
    auto it = inputs_.find(key);
    if (it != inputs_.end()) return it->second;
    const uint64_t seed = o_.seed * 7919ull + static_cast<uint64_t>(c) * 104729ull +
                          static_cast<uint64_t>(m) * 15485863ull;
    Keypoints2d clip = ObservedByDetector(motions_[m].views[c], motions_[m].heights[c],
                                          o_.input_noise, seed, motions_[m].fps);
    if (as_still) {
      const int64_t f = WellSeenFrame(
          clip, StillFrameIndex(o_.still_frame, clip.frames, o_.seed, m), o_.rule_min_confidence);
      clip = OneFrame(clip, f);
    }
    ClipInputs in;
    if (auto prepared = PrepareKeypoints(clip, o_.prepare); prepared.ok()) {
      in.learned = std::move(prepared->joints);
      result_.filled_points += prepared->filled_points;
      result_.outliers_dropped += prepared->outliers_dropped;
      result_.swaps_undone += prepared->swaps_undone;
      ++result_.prepared_clips;
    } else if (result_.refusals.size() < 5) {
      result_.refusals.push_back(
          absl::StrCat(motions_[m].name, " on character ", c, ": ", prepared.status().message()));
    }
    PrepareOptions fill;
    fill.min_confidence = o_.rule_min_confidence;
    if (auto filled = PrepareKeypoints(clip, fill); filled.ok()) {
      ClipInputs::Rules r;
      r.raw = std::move(filled->joints);
      r.savitzky_golay = SavitzkyGolay(r.raw);
      OneEuroOptions euro;
      euro.fps = motions_[m].fps;
      r.one_euro = OneEuro(r.raw, motions_[m].heights[c], euro);
      in.rules = std::move(r);
    }
    return inputs_.emplace(key, std::move(in)).first->second;
  }

  // The codes of `joints` (at the network rate) under `key`, encoded on first use; the lifted
  // methods need the limb lengths and lift geometry of sources and targets.
  const EncodedSequence& Encoded(CodeCache* cache, std::pair<int, int> key, const NetworkRate& rate,
                                 const torch::Tensor& joints) {
    auto it = cache->find(key);
    if (it == cache->end()) {
      it = cache->emplace(key, retargeter_->Encode(rate.ToNetwork(joints), true, lifted_)).first;
    }
    return it->second;
  }

  void ScorePair(int c1, int c2, int i, int j) {
    const ClipInputs& source_in = InputsOf(c1, i, false);
    const ClipInputs& target_in = InputsOf(c2, j, still_);
    if (!source_in.learned || !target_in.learned || !source_in.rules || !target_in.rules) {
      ++result_.refused_pairs;
      return;
    }
    ++result_.pairs;
    // Slow clips go through the network at its training rate (network_rate.h).
    const NetworkRate source_rate(source_in.learned->size(0), motions_[i].fps, o_.min_native_fps);
    const NetworkRate target_rate(target_in.learned->size(0), motions_[j].fps, o_.min_native_fps);
    PairView p{c1,
               c2,
               i,
               j,
               &*source_in.learned,
               &*target_in.learned,
               &*source_in.rules,
               &*target_in.rules,
               &source_rate};
    p.truth_body = o_.truth_on_target_body ? j : i;
    if (retargeter_ != nullptr) {
      p.src = &Encoded(&sources_, {c1, i}, source_rate, *p.source);
      p.tgt = &Encoded(&targets_, {c2, j}, target_rate, *p.target);
    }
    Scored scored;
    if (novel_) {
      ScoreNovelViews(p, &scored);
    } else {
      const auto truth = TruthFor(o_.protocol, motions_, c2, i, j, 0, o_.truth_on_target_body);
      ScoreLearned(p, truth, &scored);
      if (diagnose_) ScoreDiagnostics(p, truth, &scored);
      ScoreRules(p, truth, &scored);
      result_.truth_limb_cv += LimbLengthVariation(truth);
    }
    Tally(scored, i, j, motions_[p.truth_body].heights[c2], motions_[p.truth_body].family);
  }

  // The network's methods in the source's or the target's view, or from a still.
  void ScoreLearned(const PairView& p, const torch::Tensor& truth, Scored* scored) const {
    if (p.src == nullptr) return;
    const Retargeter& r = *retargeter_;
    const auto& view = target_view_ ? p.tgt->view : p.src->view;
    scored->emplace_back("transmomo", p.Back(r.Retarget(*p.src, *p.tgt, view).joints2d), truth);
    if (!lifted_) return;
    const torch::Tensor source = p.source_rate->ToNetwork(*p.source);
    if (!target_view_) {
      scored->emplace_back("transmomo_lifted",
                           p.Back(r.RetargetLiftedLimbs(source, *p.src, *p.tgt).joints2d), truth);
    }
    // The service's default method: the source's 2D lifted with the network's depth.
    const auto lifted3d = [&](double extra_yaw) {
      return p.Back(r.RetargetLifted3d(source, *p.src, *p.tgt, target_view_, extra_yaw).joints2d);
    };
    scored->emplace_back("transmomo_lifted3d", lifted3d(0), truth);
    if (target_view_ && o_.diagnostics) {
      // The lifted-3D retarget turned by the true view difference instead of the facings'.
      const double turn = YawBetweenFacings(p.src->lift.facing, p.tgt->lift.facing);
      const double true_turn = motions_[p.i].yaw - motions_[p.j].yaw;
      scored->emplace_back("diag_lifted3d_true_turn", lifted3d(true_turn - turn), truth);
    }
  }

  // Which input of the lifted limb normalization carries its error: the decoded source (its 3D
  // directions) with the target's true lengths, and the true source 3D with the decoded target
  // lengths.
  void ScoreDiagnostics(const PairView& p, const torch::Tensor& truth, Scored* scored) const {
    const double t_scale = p.tgt->placement.scale;
    auto project = [](const torch::Tensor& j3) {
      return torch::stack({j3.select(2, 0), j3.select(2, 2)}, 2);
    };
    auto with_lengths = [&](const torch::Tensor& j3, const torch::Tensor& lengths) {
      return project(SetLimbLengths(j3.unsqueeze(0), lengths.unsqueeze(0)).squeeze(0));
    };
    const BenchmarkMotion& mi = motions_[p.i];
    auto true_lengths = MedianGroupLengths(motions_[p.j].positions[p.c2].unsqueeze(0)).squeeze(0);
    auto true_source = MedianGroupLengths(mi.positions[p.c1].unsqueeze(0)).squeeze(0);
    scored->emplace_back("diag_true_ratio",
                         ScaleLimbs(mi.views[p.c1].unsqueeze(0),
                                    GroupToLimbFactors((true_lengths / true_source).unsqueeze(0)))
                             .squeeze(0),
                         truth);
    scored->emplace_back("diag_decoded_source_true_lengths",
                         p.Back(with_lengths(p.src->lift.recon3d, true_lengths)), truth);
    scored->emplace_back(
        "diag_true_source_decoded_lengths",
        with_lengths(SourceIn3d(mi.positions[p.c1], mi.yaw), p.tgt->limb_lengths * t_scale), truth);
  }

  // The per-limb rules (raw and filtered), the still rules and the oracle.
  void ScoreRules(const PairView& p, const torch::Tensor& truth, Scored* scored) const {
    const auto& rs = *p.source_rules;
    const auto& rt = *p.target_rules;
    scored->emplace_back("limb_norm", LimbNormalization(rs.raw, rt.raw), truth);
    scored->emplace_back("limb_norm_sg", LimbNormalization(rs.savitzky_golay, rt.savitzky_golay),
                         truth);
    scored->emplace_back("limb_norm_euro", LimbNormalization(rs.one_euro, rt.one_euro), truth);
    scored->emplace_back("edn_global", EdnGlobalNormalization(rs.raw, rt.raw), truth);
    scored->emplace_back("identity", rs.raw, truth);
    if (still_) {
      scored->emplace_back("musepose_rule", MusePoseAlign(rs.raw, rt.raw[0]), truth);
      scored->emplace_back("unianimate_rule", UniAnimateAlign(rs.raw, rt.raw[0]), truth);
      scored->emplace_back("musepose_rule_sg", MusePoseAlign(rs.savitzky_golay, rt.raw[0]), truth);
      scored->emplace_back("unianimate_rule_sg", UniAnimateAlign(rs.savitzky_golay, rt.raw[0]),
                           truth);
    }
    if (target_view_) {
      scored->emplace_back(
          "oracle_ln",
          OracleLimbNormalization(motions_[p.i].positions[p.c1],
                                  motions_[p.truth_body].positions[p.c2], motions_[p.j].yaw),
          truth);
    }
  }

  // The novel-view protocol: every method at each of kNovelViewDegrees from the target's view,
  // per angle ("NAME@DEG") and over all of them ("NAME").
  void ScoreNovelViews(const PairView& p, Scored* scored) const {
    for (double deg : kNovelViewDegrees) {
      const double yaw = motions_[p.j].yaw + deg * kDeg;
      const auto truth =
          TruthFor(o_.protocol, motions_, p.c2, p.i, p.j, deg * kDeg, o_.truth_on_target_body);
      const std::string suffix = absl::StrCat("@", static_cast<int>(deg));
      if (p.src != nullptr) {
        const Retargeter& r = *retargeter_;
        auto pred = p.Back(r.Retarget(*p.src, *p.tgt, p.tgt->view, deg * kDeg).joints2d);
        scored->emplace_back("transmomo" + suffix, pred, truth);
        scored->emplace_back("transmomo", pred, truth);
        auto lifted3d = p.Back(r.RetargetLifted3d(p.source_rate->ToNetwork(*p.source), *p.src,
                                                  *p.tgt, true, deg * kDeg)
                                   .joints2d);
        scored->emplace_back("transmomo_lifted3d" + suffix, lifted3d, truth);
        scored->emplace_back("transmomo_lifted3d", lifted3d, truth);
      }
      auto oracle = OracleLimbNormalization(motions_[p.i].positions[p.c1],
                                            motions_[p.truth_body].positions[p.c2], yaw);
      scored->emplace_back("oracle_ln" + suffix, oracle, truth);
      scored->emplace_back("oracle_ln", oracle, truth);
      scored->emplace_back("limb_norm" + suffix,
                           LimbNormalization(p.source_rules->raw, p.target_rules->raw), truth);
      scored->emplace_back(
          "limb_norm_sg" + suffix,
          LimbNormalization(p.source_rules->savitzky_golay, p.target_rules->savitzky_golay), truth);
    }
  }

  // The errors of a pair's predictions, in the truth body's heights, into every group they
  // count in.
  void Tally(const Scored& scored, int i, int j, double height, const std::string& family) {
    for (const auto& [name, pred, truth] : scored) {
      if (name.rfind("diag_", 0) != 0 && name != "identity") {
        TORCH_CHECK(pred.sizes() == truth.sizes(), name, ": prediction and truth differ");
      }
      const ErrorSums e = HipAlignedErrors(pred, truth, height);
      auto& r = result_.methods[name];
      r.all.Add(e);
      (i == j ? r.same_motion : r.different_motion).Add(e);
      r.by_family[family].Add(e);
    }
  }

  // The targets' per-group 3D length estimates against their truth (each target once).
  void AddLengthErrors() {
    for (const auto& [key, tgt] : targets_) {
      const auto& [c2, j] = key;
      const auto& truth = motions_[j].group_lengths[c2];
      auto add = [&](const std::string& name, const torch::Tensor& estimate) {
        auto& e = result_.length_errors[name];
        const auto errors = LengthErrors(estimate, truth);
        const auto proportions = ProportionErrors(estimate, truth);
        for (int g = 0; g < 8; ++g) {
          e.sum[g] += errors[g];
          e.proportions_sum[g] += proportions[g];
        }
        ++e.clips;
      };
      // In the clip's units: body heights times its placement's scale.
      const double scale = tgt.placement.scale;
      add("transmomo_floored", tgt.lift.lengths * scale);
      add("transmomo_fused", tgt.lift.depth_lengths * scale);
      add("transmomo_decoded", tgt.limb_lengths * scale);
      const auto& rules = InputsOf(c2, j, still_).rules;
      add("limb_norm", MaxGroupLengths2d(rules->raw));
    }
  }

  const std::vector<BenchmarkMotion>& motions_;
  const Retargeter* retargeter_;
  const BenchmarkOptions& o_;
  const bool novel_, still_, target_view_, lifted_, diagnose_;
  BenchmarkResult result_;
  std::map<std::tuple<int, int, bool>, ClipInputs> inputs_;
  CodeCache sources_, targets_;
};

}  // namespace

BenchmarkResult RunBenchmark(const std::vector<BenchmarkMotion>& motions,
                             const Retargeter* retargeter, const BenchmarkOptions& options) {
  return BenchmarkRun(motions, retargeter, options).Run();
}

}  // namespace transmomo
