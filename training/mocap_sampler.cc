// Mocap -> 2D training batches; see mocap_sampler.h.
#include "training/mocap_sampler.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "model/perturbation.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

constexpr double kPi = 3.14159265358979323846;

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

Clip3d SyntheticClip(const BodyShape& body, const SyntheticOptions& options, std::string name,
                     const std::string& performer) {
  Clip3d c;
  c.name = std::move(name);
  c.performer = c.skeleton_id = performer;
  c.frames = options.frames;
  c.xyz = SynthesizeMotion(body, options);
  return c;
}

std::mt19937_64 BatchRng(uint64_t seed, uint64_t index) {
  return std::mt19937_64(SplitMix64(seed ^ SplitMix64(index)));
}

void DrawGroupFactors(const SamplerOptions& options, std::mt19937_64* rng, float* out) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double span = options.limb_hi - options.limb_lo;
  const double global = options.limb_lo + span * unit(*rng);
  for (int g = 0; g < kNumLimbGroups; ++g) {
    out[g] = static_cast<float>(global * (options.limb_lo + span * unit(*rng)));
  }
}

torch::Tensor StatsFramesOf(
    int64_t windows, const std::function<MocapSampler::RawBatch(int64_t, uint64_t)>& sample_raw) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> all;
  const int64_t chunk = 256;
  for (int64_t i = 0; i * chunk < windows; ++i) {
    // Indices from the top of the range, never used by training batches.
    MocapSampler::RawBatch raw =
        sample_raw(std::min(chunk, windows - i * chunk), ~static_cast<uint64_t>(i));
    torch::Tensor x, xs;
    PerturbedLocal(raw, &x, &xs, nullptr);
    all.push_back(x.flatten(0, 1));
    all.push_back(xs.flatten(0, 1));
  }
  return torch::cat(all, 0);  // [N, 15, 2]
}

TrainBatch StandardizedLocal(const MocapSampler::RawBatch& raw, const NormStats& stats,
                             bool with_targets) {
  torch::Tensor x, xs, ys, xv;
  PerturbedLocal(raw, &x, &xs, with_targets ? &ys : nullptr, with_targets ? &xv : nullptr);
  TrainBatch out;
  out.x = Standardize(x, stats);
  out.xs = Standardize(xs, stats);
  if (with_targets) {
    out.ys = Standardize(ys, stats);
    out.xv = Standardize(xv, stats);
  }
  return out;
}

NormStats StatsOfFrames(const torch::Tensor& frames) {
  NormStats stats;
  stats.mean = frames.mean(0);
  stats.std = frames.std(0).clamp_min(1e-4);
  return stats;
}

void ProjectWindow(const float* xyz, int64_t frames, double yaw, double pitch, bool mirror,
                   float* out) {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  for (int64_t t = 0; t < frames; ++t) {
    for (int j = 0; j < kNumJoints; ++j) {
      const int src = mirror ? kMirrorJoint[j] : j;
      const float* p = xyz + (t * kNumJoints + src) * 3;
      const double x = mirror ? -p[0] : p[0], y = p[1], z = p[2];
      const double x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
      const double y2 = cp * y - sp * z1;
      out[(t * kNumJoints + j) * 2 + 0] = static_cast<float>(x1);
      out[(t * kNumJoints + j) * 2 + 1] = static_cast<float>(-y2);
    }
  }
}

double WindowHeading(const float* xyz, int64_t frames, bool mirror) {
  double x = 0, z = 0;
  for (int64_t t = 0; t < frames; ++t) {
    const float* p = xyz + t * kNumJoints * 3;
    x += (p[kRShoulder * 3] - p[kLShoulder * 3]) + (p[kRHip * 3] - p[kLHip * 3]);
    z += (p[kRShoulder * 3 + 2] - p[kLShoulder * 3 + 2]) + (p[kRHip * 3 + 2] - p[kLHip * 3 + 2]);
  }
  if (mirror) z = -z;  // mirroring negates X and swaps sides: the right axis becomes (x, -z)
  return std::atan2(z, x) + kPi;
}

torch::Tensor ScaleRootTrajectory(const torch::Tensor& joints, const torch::Tensor& ratio) {
  auto root = joints.narrow(2, kMidHip, 1);  // [B, T, 1, 2]
  auto start = root.narrow(1, 0, 1);         // [B, 1, 1, 2]
  auto shift = (root - start) * (ratio.view({-1, 1, 1, 1}) - 1.0);
  return joints + shift;  // every joint moves with the root
}

MocapSampler::MocapSampler(std::vector<Clip3d> clips, SamplerOptions options, uint64_t seed)
    : options_(options), seed_(seed) {
  for (auto& c : clips) {
    if (c.frames >= options_.window) clips_.push_back(std::move(c));
  }
  int64_t acc = 0;
  std::map<std::string, std::vector<int>> by_skeleton;
  for (size_t i = 0; i < clips_.size(); ++i) {
    acc += clips_[i].frames - options_.window + 1;
    cumulative_.push_back(acc);
    total_frames_ += clips_[i].frames;
    by_skeleton[clips_[i].skeleton_id].push_back(static_cast<int>(i));
  }
  for (const auto& c : clips_) {
    same_body_.push_back(by_skeleton[c.skeleton_id]);
    mocap::SourceFrame frame;
    frame.ground_y = mocap::GroundHeight(c.xyz.data(), c.frames);
    own_bodies_.push_back(mocap::MedianBody(c.xyz.data(), c.frames));
    frame.leg_length = own_bodies_.back().LegLength();
    frames_.push_back(frame);
  }
}

MocapSampler::RawBatch MocapSampler::SampleRaw(int64_t batch, uint64_t index) const {
  TORCH_CHECK(!clips_.empty(), "no clip has at least ", options_.window, " frames");
  std::mt19937_64 rng = BatchRng(seed_, index);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int64_t t = options_.window;
  RawBatch raw;
  raw.x = torch::empty({batch, t, kNumJoints, 2});
  raw.y = torch::empty({batch, t, kNumJoints, 2});
  raw.xv = torch::empty({batch, t, kNumJoints, 2});
  auto group = torch::empty({batch, kNumLimbGroups});
  struct View {
    double yaw, pitch;  // body-relative yaw, camera pitch (radians)
  };
  auto random_view = [&] {
    const double yaw = 2 * kPi * unit(rng);
    const double pitch =
        (options_.pitch_min_deg + (options_.pitch_max_deg - options_.pitch_min_deg) * unit(rng)) *
        kPi / 180.0;
    return View{yaw, pitch};
  };
  // The window of clip `c` from `start`, on `body` (null: the clip's own).
  std::vector<float> moved(static_cast<size_t>(t * kNumJoints * 3));
  auto window = [&](size_t c, int64_t start, const mocap::Body15* body) -> const float* {
    const float* xyz = clips_[c].xyz.data() + start * kNumJoints * 3;
    if (body == nullptr) return xyz;
    mocap::TransferToBody(xyz, t, frames_[c], *body, moved.data());
    return moved.data();
  };
  auto draw = [&](const float* xyz, const View& view, bool mirror, float* out) {
    ProjectWindow(xyz, t, WindowHeading(xyz, t, mirror) + view.yaw, view.pitch, mirror, out);
  };
  // The real body of the window of clip `c`, or false for its own.
  mocap::Body15 chosen;
  auto pick_body = [&](size_t c) -> bool {
    if (options_.bodies.empty() || options_.body_fraction <= 0 ||
        unit(rng) >= options_.body_fraction) {
      return false;
    }
    const size_t k =
        static_cast<size_t>(unit(rng) * options_.bodies.size()) % options_.bodies.size();
    chosen = options_.bodies[k];
    if (options_.body_blend) {
      const double u = unit(rng);
      for (int l = 0; l < kNumLimbs; ++l) {
        chosen.limb_lengths[l] =
            std::pow(own_bodies_[c].limb_lengths[l], 1 - u) * std::pow(chosen.limb_lengths[l], u);
      }
    }
    return true;
  };
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t r = static_cast<int64_t>(unit(rng) * static_cast<double>(cumulative_.back()));
    const size_t c =
        std::upper_bound(cumulative_.begin(), cumulative_.end(), r) - cumulative_.begin();
    const int64_t start = r - (c == 0 ? 0 : cumulative_[c - 1]);
    const View view_a = random_view(), view_b = random_view();
    const bool mirror = options_.mirror && unit(rng) < 0.5;
    const mocap::Body15* body = pick_body(c) ? &chosen : nullptr;
    const float* x = window(c, start, body);
    draw(x, view_a, mirror, raw.x[b].data_ptr<float>());
    draw(x, view_b, mirror, raw.xv[b].data_ptr<float>());
    // y': another window of the same body: any clip moved onto the real body, or a clip of
    // the same skeleton.
    size_t o = 0;
    if (body != nullptr) {
      o = static_cast<size_t>(unit(rng) * clips_.size()) % clips_.size();
    } else {
      const auto& same = same_body_[c];
      o = same[static_cast<size_t>(unit(rng) * same.size()) % same.size()];
    }
    const Clip3d& other = clips_[o];
    const int64_t other_start =
        static_cast<int64_t>(unit(rng) * static_cast<double>(other.frames - t + 1));
    const bool other_mirror = options_.mirror && unit(rng) < 0.5;
    draw(window(o, std::min(other_start, other.frames - t), body), view_b, other_mirror,
         raw.y[b].data_ptr<float>());
    DrawGroupFactors(options_, &rng, group[b].data_ptr<float>());
  }
  raw.limb_factors = GroupToLimbFactors(group);
  return raw;
}

void PerturbedLocal(const MocapSampler::RawBatch& raw, torch::Tensor* x_local,
                    torch::Tensor* xs_local, torch::Tensor* ys_local, torch::Tensor* xv_local) {
  // Returns the plain sequence's height.
  auto perturb = [&](const torch::Tensor& joints, torch::Tensor* plain, torch::Tensor* scaled) {
    auto h = RobustBodyHeight(joints);
    auto s = ScaleLimbs(joints, raw.limb_factors);
    auto hs = RobustBodyHeight(s);
    s = ScaleRootTrajectory(s, hs / h);
    if (plain != nullptr) *plain = Localize(joints / h.view({-1, 1, 1, 1}));
    *scaled = Localize(s / hs.view({-1, 1, 1, 1}));
    return h;
  };
  auto h = perturb(raw.x, x_local, xs_local);
  if (ys_local != nullptr) perturb(raw.y, nullptr, ys_local);
  // The other view of the same window is in x's body heights: the decoder, given x's motion
  // and body, must produce it at x's scale.
  if (xv_local != nullptr) *xv_local = Localize(raw.xv / h.view({-1, 1, 1, 1}));
}

TrainBatch MocapSampler::Sample(int64_t batch, uint64_t index, const NormStats& stats) const {
  torch::NoGradGuard no_grad;
  return StandardizedLocal(SampleRaw(batch, index), stats, /*with_targets=*/true);
}

torch::Tensor MocapSampler::StatsFrames(int64_t windows) const {
  return StatsFramesOf(windows, [this](int64_t b, uint64_t i) { return SampleRaw(b, i); });
}

NormStats MocapSampler::ComputeStats(int64_t windows) const {
  torch::NoGradGuard no_grad;
  return StatsOfFrames(StatsFrames(windows));
}

void SplitByPerformer(const std::vector<Clip3d>& clips, double fraction, uint64_t seed,
                      std::vector<Clip3d>* train, std::vector<Clip3d>* validation) {
  std::map<std::string, int64_t> frames;
  int64_t total = 0;
  for (const auto& c : clips) {
    frames[c.performer] += c.frames;
    total += c.frames;
  }
  std::vector<std::string> names;
  for (const auto& [name, n] : frames) names.push_back(name);
  std::mt19937_64 rng(seed);
  std::shuffle(names.begin(), names.end(), rng);
  std::map<std::string, bool> held_out;
  int64_t taken = 0;
  for (const auto& name : names) {
    if (names.size() > 1 && held_out.size() + 1 >= names.size()) break;  // keep one for training
    if (!held_out.empty() && taken >= fraction * static_cast<double>(total)) break;
    held_out[name] = true;
    taken += frames[name];
  }
  for (const auto& c : clips) (held_out.count(c.performer) ? validation : train)->push_back(c);
}

}  // namespace transmomo
