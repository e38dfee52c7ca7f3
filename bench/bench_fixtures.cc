// Shared benchmark inputs; see bench_fixtures.h.
#include "bench/bench_fixtures.h"

#include <string>

#include "model/skeleton.h"

namespace transmomo {
namespace {

std::vector<Clip3d> BenchClips() {
  std::vector<Clip3d> clips;
  int i = 0;
  for (auto style : {SyntheticStyle::kWalk, SyntheticStyle::kWave, SyntheticStyle::kDance}) {
    SyntheticOptions o;
    o.style = style;
    o.frames = 300;
    clips.push_back(SyntheticClip(BodyShape{}, o, "bench" + std::to_string(i++), "bench"));
  }
  return clips;
}

}  // namespace

torch::Tensor BenchPixels(int64_t frames, SyntheticStyle style) {
  SyntheticOptions o;
  o.style = style;
  o.frames = frames;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  auto t = torch::from_blob(xyz.data(), {frames, kNumJoints, 3}).clone();
  return torch::stack({t.select(2, 0) * 300 + 640, 600 - t.select(2, 1) * 300}, 2);
}

ModelBundle BenchRetargetModel() {
  ModelBundle m = NewModel(1);
  m.stats.std = torch::full({15, 2}, 0.2);
  return m;
}

TrainFixture::TrainFixture(bool extra_losses, int64_t batch)
    : sampler(BenchClips(), SamplerOptions{}, 1), model(NewModel(1)) {
  model.stats = sampler.ComputeStats(512);
  TrainOptions options;
  options.total_steps = 200000;
  options.use_cross_motion = options.use_cross_view = extra_losses;
  trainer = std::make_unique<Trainer>(&model, options, 1);
  for (int i = 0; i < 4; ++i) batches.push_back(sampler.Sample(batch, i, model.stats));
}

}  // namespace transmomo
