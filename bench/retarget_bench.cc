// BM_Retarget/<T>: one retarget at batch 1 from pixels to pixels (source motion code, target
// body and view codes, decode, placement), one LibTorch thread, as the reference's measurement
// (the authors' PyTorch code: 1.2 ms at T=64, 2.9 ms at T=256, 7.8 ms at T=1024).
// BM_RetargetCached/<T>: the same with the target's codes cached (an actor profile).
// BM_RetargetLifted3d/<T>: the service's default path for the target's view: both sequences
// cleaned by the robust front end (PrepareKeypointRows with ServingPrepareOptions, as
// Engine::Prepare runs it), then the lifted 3D retarget (Retargeter::RetargetLifted3d) with the
// target encoded in the call, like BM_Retarget: the codes and reconstructions of both sequences
// in one batched pass (EncodeWithLift, as the service runs an inline target), the lift geometry
// of both and the turned projection.
// BM_RetargetLifted3dDetected/<T>: the same on clips with a detector's faults.
// BM_PrepareDetected/<T>/<refill>: the front end alone on such a clip, without (0) and with (1)
// the refill from the joints seen.
// BM_RetargetLifted3dCached/<T>: the target's lift geometry cached (an actor profile): the
// source's cleaning, its encode and the retarget.
// BM_RetargetScene/<people>: a scene of that many dancers at T = 64, each onto their own cached
// actor: every source's cleaning, the codes and reconstructions of all of them in one batched
// pass and each lifted 3D retarget on the stage (Retargeter::RetargetScene, what a scene
// retarget runs). BM_RetargetSceneOneByOne/<people>: the same people retargeted one call each
// (people x BM_RetargetLifted3dCached/64, the source view): what the batch saves.
// The side-by-side figures against the PyTorch reference: scripts/bench/bench-compare.sh.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <utility>
#include <vector>

#include "bench/bench_fixtures.h"
#include "model/keypoint_preparation.h"
#include "training/detector_noise.h"

namespace transmomo {
namespace {

const Retargeter& SharedRetargeter() {
  static const Retargeter* r = new Retargeter(BenchRetargetModel());
  return *r;
}

// `detected` [T, 15, 2] pixels (with `confidence` [T, 15], or none) as the front end takes it.
Keypoints2d AsKeypoints(const torch::Tensor& detected, const std::vector<float>& confidence) {
  auto p = detected.contiguous();
  Keypoints2d in;
  in.frames = p.size(0);
  in.xy.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  in.confidence = confidence;
  return in;
}

// `detected` [T, 15, 2] pixels (with `confidence` [T, 15], or none) cleaned as the service
// cleans a request by default.
torch::Tensor ServedClean(const torch::Tensor& detected,
                          const std::vector<float>& confidence = {}) {
  auto prepared = PrepareKeypoints(AsKeypoints(detected, confidence), ServingPrepareOptions());
  if (!prepared.ok()) std::abort();
  return std::move(prepared->joints);
}

// BenchPixels with a detector's faults (training/detector_noise.h, strength 1, seeded): the
// points [T, 15, 2] pixels and their confidences [T, 15].
std::pair<torch::Tensor, std::vector<float>> DetectedPixels(int64_t frames, SyntheticStyle style,
                                                            uint64_t seed) {
  auto clean = BenchPixels(frames, style).contiguous();
  std::vector<float> xy(clean.data_ptr<float>(), clean.data_ptr<float>() + clean.numel());
  auto noisy = AddDetectorNoise(xy, frames, /*height=*/500, seed);
  if (!noisy.ok()) std::abort();
  auto points = torch::from_blob(noisy->xy.data(), clean.sizes(), torch::kFloat32).clone();
  return {points, noisy->confidence};
}

void BM_Retarget(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  auto source = BenchPixels(state.range(0), SyntheticStyle::kDance);
  auto target = BenchPixels(state.range(0), SyntheticStyle::kWalk);
  const auto warm = r.EncodeStructure(target);
  for (int i = 0; i < 3; ++i) r.Retarget(r.Encode(source, false), warm, warm.view);
  for (auto _ : state) {
    auto src = r.Encode(source, /*with_structure=*/false);
    auto tgt = r.EncodeStructure(target);
    auto out = r.Retarget(src, tgt, tgt.view);
    benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Retarget)->Arg(64)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RetargetCached(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  auto source = BenchPixels(state.range(0), SyntheticStyle::kDance);
  const auto target = r.EncodeStructure(BenchPixels(state.range(0), SyntheticStyle::kWalk));
  for (int i = 0; i < 3; ++i) r.Retarget(r.Encode(source, false), target, target.view);
  for (auto _ : state) {
    auto out = r.Retarget(r.Encode(source, /*with_structure=*/false), target, target.view);
    benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RetargetCached)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RetargetLifted3d(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  auto source = BenchPixels(state.range(0), SyntheticStyle::kDance);
  auto target = BenchPixels(state.range(0), SyntheticStyle::kWalk);
  for (int i = 0; i < 3; ++i) {
    auto both = r.EncodeWithLift({source, target});
    r.RetargetLifted3d(source, both[0], both[1], true);
  }
  for (auto _ : state) {
    const auto clean_source = ServedClean(source), clean_target = ServedClean(target);
    // One batched pass for both sequences.
    auto both = r.EncodeWithLift({clean_source, clean_target});
    auto out = r.RetargetLifted3d(clean_source, both[0], both[1], /*turn_to_target=*/true);
    benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RetargetLifted3d)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// BM_RetargetLifted3d on detector-like input: both clips with a detector's faults (jitter,
// dropouts, outliers, swaps; strength 1), so the front end repairs as much as real input asks.
void BM_RetargetLifted3dDetected(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  const auto [source, source_confidence] =
      DetectedPixels(state.range(0), SyntheticStyle::kDance, 1);
  const auto [target, target_confidence] = DetectedPixels(state.range(0), SyntheticStyle::kWalk, 2);
  for (auto _ : state) {
    const auto clean_source = ServedClean(source, source_confidence);
    const auto clean_target = ServedClean(target, target_confidence);
    auto both = r.EncodeWithLift({clean_source, clean_target});
    auto out = r.RetargetLifted3d(clean_source, both[0], both[1], /*turn_to_target=*/true);
    benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RetargetLifted3dDetected)
    ->Arg(64)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The front end alone on a clip with a detector's faults (PrepareKeypointRows with
// ServingPrepareOptions), second argument 1 with the refill from the joints seen (the serving
// default), 0 without it: what the refill costs.
void BM_PrepareDetected(benchmark::State& state) {
  const auto [points, confidence] = DetectedPixels(state.range(0), SyntheticStyle::kDance, 1);
  const Keypoints2d in = AsKeypoints(points, confidence);
  PrepareOptions options = ServingPrepareOptions();
  options.fill_from_seen_joints = state.range(1) != 0;
  for (auto _ : state) {
    auto prepared = PrepareKeypointRows(in, options);
    if (!prepared.ok()) std::abort();
    benchmark::DoNotOptimize(prepared->xy.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PrepareDetected)
    ->Args({64, 0})
    ->Args({64, 1})
    ->Args({256, 0})
    ->Args({256, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RetargetLifted3dCached(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  auto source = BenchPixels(state.range(0), SyntheticStyle::kDance);
  const auto target = r.EncodeStructure(BenchPixels(state.range(0), SyntheticStyle::kWalk), true);
  for (int i = 0; i < 3; ++i)
    r.RetargetLifted3d(source, r.Encode(source, true, true), target, true);
  for (auto _ : state) {
    const auto clean_source = ServedClean(source);
    auto src = r.Encode(clean_source, /*with_structure=*/true, /*with_limb_lengths=*/true);
    auto out = r.RetargetLifted3d(clean_source, src, target, /*turn_to_target=*/true);
    benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RetargetLifted3dCached)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// `people` dancers of one scene (different synthetic styles and seeds' offsets) [64, 15, 2]
// pixels, and one cached actor each.
struct SceneFixture {
  std::vector<torch::Tensor> sources;
  std::vector<EncodedSequence> actors;
  SceneFixture(const Retargeter& r, int people) {
    const SyntheticStyle styles[] = {SyntheticStyle::kDance, SyntheticStyle::kWalk};
    for (int k = 0; k < people; ++k) {
      auto clip = BenchPixels(64, styles[k % 2]);
      clip.select(2, 0) += 300.0f * static_cast<float>(k);  // side by side
      sources.push_back(clip);
      actors.push_back(r.EncodeStructure(BenchPixels(64, styles[(k + 1) % 2]), true));
    }
  }
};

void BM_RetargetScene(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  const SceneFixture scene(r, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::vector<Retargeter::ScenePerson> people(scene.sources.size());
    for (size_t k = 0; k < people.size(); ++k) {
      people[k].source = ServedClean(scene.sources[k]);
      people[k].target = &scene.actors[k];
    }
    auto out = r.RetargetScene(people);
    benchmark::DoNotOptimize(out.people.back().joints2d.data_ptr<float>());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * 64);
}
BENCHMARK(BM_RetargetScene)
    ->ArgName("people")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RetargetSceneOneByOne(benchmark::State& state) {
  torch::set_num_threads(1);
  const Retargeter& r = SharedRetargeter();
  const SceneFixture scene(r, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (size_t k = 0; k < scene.sources.size(); ++k) {
      const auto clean = ServedClean(scene.sources[k]);
      auto src = r.Encode(clean, /*with_structure=*/true, /*with_limb_lengths=*/true);
      auto out = r.RetargetLifted3d(clean, src, scene.actors[k], /*turn_to_target=*/false);
      benchmark::DoNotOptimize(out.joints2d.data_ptr<float>());
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * 64);
}
BENCHMARK(BM_RetargetSceneOneByOne)
    ->ArgName("people")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace transmomo
