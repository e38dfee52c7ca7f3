// The ground-truth benchmark; see benchmark.h.
#include "model/evaluation/benchmark.h"

#include <algorithm>
#include <random>

#include "absl/strings/str_cat.h"
#include "model/evaluation/baselines.h"
#include "model/mocap/clip_loader.h"
#include "model/skeleton.h"
#include "model/training/mocap_sampler.h"

namespace transmomo {

absl::StatusOr<std::vector<BenchmarkMotion>> BuildBenchmark(
    const std::vector<std::string>& clip_paths, const std::vector<CharacterShape>& characters,
    uint64_t seed, std::vector<std::string>* failures) {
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
    m.performer = clip->info.performer;
    m.yaw = yaw;
    bool ok = true;
    for (const auto& shape : characters) {
      auto c = PlayOnCharacter(*clip, shape);
      if (!c.ok()) {
        failures->push_back(absl::StrCat(path, " (", shape.name, "): ", c.status().message()));
        ok = false;
        break;
      }
      auto view = torch::empty({c->num_frames, kNumJoints, 2});
      ProjectWindow(c->positions.data(), c->num_frames, yaw, 0.0, false, view.data_ptr<float>());
      m.views.push_back(view);
      m.heights.push_back(c->ankle_to_head_m);
    }
    if (ok && !m.views.empty() && m.views[0].size(0) > 0) motions.push_back(std::move(m));
  }
  if (motions.empty()) return absl::NotFoundError("no benchmark clip could be loaded");
  return motions;
}

torch::Tensor PredictPair(const Retargeter& retargeter, const BenchmarkMotion& source_motion,
                          int c1, const BenchmarkMotion& target_motion, int c2) {
  auto src = retargeter.Encode(source_motion.views[c1]);
  auto tgt = retargeter.EncodeStructure(target_motion.views[c2]);
  return retargeter.Retarget(src, tgt, src.view).joints2d;
}

BenchmarkResult RunBenchmark(const std::vector<BenchmarkMotion>& motions,
                             const Retargeter* retargeter, const BenchmarkOptions& options) {
  const int nc = static_cast<int>(motions[0].views.size());
  const int nm = static_cast<int>(motions.size());
  // All (c1, c2, i, j) with c1 != c2, sampled down to max_pairs.
  std::vector<std::array<int, 4>> pairs;
  for (int c1 = 0; c1 < nc; ++c1)
    for (int c2 = 0; c2 < nc; ++c2)
      if (c1 != c2)
        for (int i = 0; i < nm; ++i)
          for (int j = 0; j < nm; ++j) pairs.push_back({c1, c2, i, j});
  std::mt19937_64 rng(options.seed);
  if (static_cast<int64_t>(pairs.size()) > options.max_pairs) {
    std::shuffle(pairs.begin(), pairs.end(), rng);
    pairs.resize(options.max_pairs);
    std::sort(pairs.begin(), pairs.end());
  }
  // Codes are computed once per (character, motion).
  std::map<std::pair<int, int>, EncodedSequence> sources, targets;
  BenchmarkResult result;
  result.pairs = static_cast<int64_t>(pairs.size());
  torch::InferenceMode guard;
  for (const auto& [c1, c2, i, j] : pairs) {
    const auto& source = motions[i].views[c1];
    const auto& target = motions[j].views[c2];
    const auto& truth = motions[i].views[c2];
    const double height = motions[i].heights[c2];
    std::map<std::string, torch::Tensor> predictions;
    if (retargeter != nullptr) {
      auto s = sources.find({c1, i});
      if (s == sources.end()) s = sources.emplace(std::make_pair(c1, i), retargeter->Encode(source)).first;
      auto t = targets.find({c2, j});
      if (t == targets.end()) {
        t = targets.emplace(std::make_pair(c2, j), retargeter->EncodeStructure(target)).first;
      }
      predictions["transmomo"] = retargeter->Retarget(s->second, t->second, s->second.view).joints2d;
    }
    predictions["limb_norm"] = LimbNormalization(source, target);
    predictions["edn_global"] = EdnGlobalNormalization(source, target);
    predictions["identity"] = source;
    for (const auto& [name, pred] : predictions) {
      const ErrorSums e = HipAlignedErrors(pred, truth, height);
      auto& r = result.methods[name];
      r.all.Add(e);
      (i == j ? r.same_motion : r.different_motion).Add(e);
    }
  }
  return result;
}

}  // namespace transmomo
