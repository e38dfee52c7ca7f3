// transmomo-bench-compare: our half of the side-by-side comparison with the eager-PyTorch
// reference network (bench/reference/transmomo_reference.py). scripts/bench/bench-compare.sh runs
// both on the same inputs, the same thread settings and the same timing protocol, and merges
// their JSON. Two modes:
//   --write_inputs=FILE  writes the inputs both sides time (a safetensors file: pixel clips for
//                        every T, the batch of learning-space windows, one training batch and
//                        the statistics) and exits;
//   --inputs=FILE        times our path on them and prints one JSON object on stdout.
// Timing protocol (identical in the reference): `warmup` untimed calls, then timed calls until
// at least `min_reps` calls and `min_time_s` seconds (at most `max_reps` calls); the JSON gives
// the median and the fastest call, in milliseconds.
#include <ATen/Parallel.h>
#include <ATen/Version.h>
#include <torch/torch.h>
#include <torch/version.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "bench/bench_fixtures.h"
#include "common/program_usage.h"
#include "model/learning_space.h"
#include "model/perturbation.h"
#include "model/safetensors.h"
#include "model/skeleton.h"
#include "model/time_major_network.h"
#include "nlohmann/json.hpp"
#include "training/heap_settings.h"

ABSL_FLAG(std::string, write_inputs, "", "write the shared inputs to this safetensors file, exit");
ABSL_FLAG(std::string, inputs, "", "time our path on the inputs in this file (--write_inputs)");
ABSL_FLAG(std::vector<std::string>, frames, std::vector<std::string>({"64", "256", "1024", "4096"}),
          "retarget lengths T (batch 1)");
ABSL_FLAG(std::vector<std::string>, threads, std::vector<std::string>({"1", "2"}),
          "LibTorch thread counts for the retarget and batch cases");
ABSL_FLAG(int64_t, batch, 64, "sequences in the throughput case (T = 64, the training window)");
ABSL_FLAG(int64_t, train_batch, 64, "windows per training batch (T = 64)");
ABSL_FLAG(int64_t, train_threads, 2, "LibTorch threads for the training step (BM_TrainStep: 2)");
ABSL_FLAG(int32_t, warmup, 3, "untimed calls before each timed case");
ABSL_FLAG(int32_t, min_reps, 10, "timed calls per case, at least");
ABSL_FLAG(int32_t, max_reps, 200, "timed calls per case, at most");
ABSL_FLAG(double, min_time_s, 1.0, "seconds of timed calls per case, at least");
ABSL_FLAG(int32_t, train_warmup, 1, "untimed training steps");
ABSL_FLAG(int32_t, train_reps, 5, "timed training steps");
ABSL_FLAG(bool, flush_denormal, false, "set flush-denormal (as torch.set_flush_denormal)");
ABSL_FLAG(double, video_height, 720, "frame height of the pixel clips (the reference's unit)");

namespace transmomo {
namespace {

using Json = nlohmann::ordered_json;

struct Protocol {
  int warmup, min_reps, max_reps;
  double min_time_s;
};

// Runs fn `warmup` times, then times it per the protocol.
Json TimeCalls(const std::function<void()>& fn, const Protocol& p) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < p.warmup; ++i) fn();
  std::vector<double> ms;
  const auto begin = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - begin).count(); };
  while (static_cast<int>(ms.size()) < std::max(1, p.max_reps) &&
         (static_cast<int>(ms.size()) < std::max(1, p.min_reps) || elapsed() < p.min_time_s)) {
    const auto t0 = Clock::now();
    fn();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return Json{{"median_ms", median}, {"min_ms", sorted.front()}, {"reps", n}};
}

std::vector<int64_t> ParseInts(const std::vector<std::string>& items, const char* flag) {
  std::vector<int64_t> out;
  for (const auto& s : items) {
    int64_t v = 0;
    if (!absl::SimpleAtoi(s, &v) || v <= 0) {
      std::cerr << "transmomo-bench-compare: bad --" << flag << " value '" << s << "'\n";
      std::exit(2);
    }
    out.push_back(v);
  }
  return out;
}

// The shared objects this process mapped that decide the kernels: LibTorch, oneDNN, BLAS,
// OpenMP (from /proc/self/maps, so symbolic links such as libblas.so.3 appear resolved).
Json NativeLibraries() {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> paths;
  std::string line;
  const char* kWanted[] = {"libtorch_cpu", "libc10.",   "libdnnl", "libmkl", "libblas",
                           "libopenblas",  "liblapack", "libgomp", "libiomp"};
  while (std::getline(maps, line)) {
    const size_t slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::string path = line.substr(slash);
    const std::string base = path.substr(path.rfind('/') + 1);
    for (const char* w : kWanted) {
      if (base.rfind(w, 0) == 0) paths.insert(path);
    }
  }
  return Json(std::vector<std::string>(paths.begin(), paths.end()));
}

std::string PixelKey(const char* role, int64_t frames) {
  return absl::StrCat("retarget.", role, ".T", frames);
}

int WriteInputs(const std::string& path, const std::vector<int64_t>& frames) {
  TensorFile file;
  for (int64_t t : frames) {
    file.tensors[PixelKey("source", t)] = BenchPixels(t, SyntheticStyle::kDance);
    file.tensors[PixelKey("target", t)] = BenchPixels(t, SyntheticStyle::kWalk);
  }
  const ModelBundle retarget_model = BenchRetargetModel();
  file.tensors["retarget.stats.mean"] = retarget_model.stats.mean.contiguous();
  file.tensors["retarget.stats.std"] = retarget_model.stats.std.contiguous();
  // The throughput batch: learning-space windows from the training sampler (real-looking
  // motion): source = x, target = its limb-scaled copy x'.
  const int64_t batch = absl::GetFlag(FLAGS_batch), train_batch = absl::GetFlag(FLAGS_train_batch);
  {
    TrainFixture f(/*extra_losses=*/false, train_batch);
    file.tensors["train.x"] = f.batches[0].x.contiguous();
    file.tensors["train.xs"] = f.batches[0].xs.contiguous();
    file.tensors["train.stats.mean"] = f.model.stats.mean.contiguous();
    file.tensors["train.stats.std"] = f.model.stats.std.contiguous();
    auto b = f.sampler.Sample(batch, 100, f.model.stats);
    file.tensors["batch.source"] = b.x.contiguous();
    file.tensors["batch.target"] = b.xs.contiguous();
  }
  file.metadata["video_height"] = absl::StrCat(absl::GetFlag(FLAGS_video_height));
  if (auto s = WriteSafetensors(path, file); !s.ok()) {
    std::cerr << "transmomo-bench-compare: " << s << "\n";
    return 1;
  }
  return 0;
}

// What each figure of the JSON times.
Json WhatIsTimed() {
  return {
      {"retarget_ms",
       "Retargeter::Encode(source pixels [T,15,2], with_structure=false) + "
       "Retargeter::EncodeStructure(target pixels) + Retargeter::Retarget(source, target, target "
       "view): pixels in, pixels out (body-height scaling, localization, standardization, "
       "reflection padding to a multiple of 8, motion/body/view encoders, decoder, "
       "de-standardization, velocity integration, placement, projection), batch 1, "
       "InferenceMode; the work of BM_Retarget. Clips above 2048 frames run in 512-frame windows "
       "with 48 frames of context (the service's default)."},
      {"retarget_network_ms",
       "the network alone on prepared learning-space tensors [1,30,T] (as batch_throughput, "
       "one pass at every T): what the reference's retarget_network_ms times, on "
       "TimeMajorNetwork (the service's fast path; the layout change to time-major included)"},
      {"batch_throughput",
       "network only on learning-space input [B,30,T]: motion encoder(source) + body "
       "encoder(target) + view encoder(source) + decoder (the inference reformulation, "
       "PrepareInference) + drop depth, the LibTorch modules batched, InferenceMode; "
       "sequences/s = B / time of one call"},
      {"train_step_ms",
       "Trainer::Step on a batch [B,30,64] (auto-encoder update with every loss, then the "
       "discriminator update; Adam, StepLR), the shipped recipe: the paper's losses plus the "
       "cross-motion and cross-view terms; the work of BM_TrainStep"},
      {"train_step_paper_losses_ms",
       "the same with the paper's losses alone (the reference's objective); the work of "
       "BM_TrainStepPaperLosses"}};
}

// The reference's cross2d(source, target, source) on TimeMajorNetwork (the service's path), one
// sequence [30, T] x2 -> [30, T]: the inputs laid out time-major, the motion, body and view
// encoders, the decoder, and the depth dropped back into [30, T]; and the same for a batch
// [B, 30, T] through the LibTorch modules (batched convolutions; the training path), faster
// per sequence than B single-sequence passes.
class CrossPass {
 public:
  explicit CrossPass(AutoEncoder ae) : ae_(ae), net_(ae_) {}

  void One(const torch::Tensor& source, const torch::Tensor& target) const {
    const int64_t t = source.size(2);
    auto y = torch::empty_like(source);
    thread_local std::vector<float> xs, xt, motion, decoded;
    xs.resize(t * kInputChannels), xt.resize(t * kInputChannels);
    TransposeInto(source.data_ptr<float>(), kInputChannels, t, xs.data());
    TransposeInto(target.data_ptr<float>(), kInputChannels, t, xt.data());
    const int64_t steps = t / kTemporalDownsampling;
    motion.resize(steps * kMotionCodeChannels), decoded.resize(t * kOutputChannels);
    float body[kBodyCodeChannels], view[kViewCodeChannels];
    net_.EncodeMotion(xs.data(), t, motion.data());
    net_.EncodeStructure(xt.data(), t, body, nullptr);
    net_.EncodeStructure(xs.data(), t, nullptr, view);
    net_.Decode(motion.data(), steps, body, view, decoded.data());
    float* out = y.data_ptr<float>();
    for (int64_t j = 0; j < kNumJoints; ++j) {
      for (int64_t i = 0; i < t; ++i) {
        out[(2 * j) * t + i] = decoded[i * kOutputChannels + 3 * j];
        out[(2 * j + 1) * t + i] = decoded[i * kOutputChannels + 3 * j + 2];
      }
    }
  }

  void Batched(const torch::Tensor& source, const torch::Tensor& target) {
    torch::InferenceMode guard;
    auto motion = ae_->motion_encoder->forward(source);
    auto body = ae_->body_encoder->forward(target);
    auto view = ae_->view_encoder->forward(source);
    auto y = ProjectLearning(ae_->decoder->forward(motion, body, view));
    if (y.size(2) != source.size(2)) std::abort();
  }

 private:
  AutoEncoder ae_;  // shares the eval-mode modules (forward is not const)
  const TimeMajorNetwork net_;
};

using Inputs = std::function<torch::Tensor(const std::string&)>;

// Retarget, batch 1: the full path ("retarget_ms") and the network alone on prepared tensors
// ("retarget_network_ms"), per thread count and T.
void TimeRetargets(const Retargeter& r, const CrossPass& cross, const Inputs& input,
                   const std::vector<int64_t>& frames, const std::vector<int64_t>& threads,
                   const Protocol& p, Json* out) {
  Json retarget, network;
  for (int64_t n : threads) {
    at::set_num_threads(static_cast<int>(n));
    Json per_t, network_t;
    for (int64_t t : frames) {
      const auto source = input(PixelKey("source", t));
      const auto target = input(PixelKey("target", t));
      per_t[absl::StrCat("T=", t)] = TimeCalls(
          [&] {
            auto src = r.Encode(source, /*with_structure=*/false);
            auto tgt = r.EncodeStructure(target);
            auto res = r.Retarget(src, tgt, tgt.view);
            if (res.joints2d.size(0) != t) std::abort();
          },
          p);
      const auto x_src = ToLearningSpace(source.unsqueeze(0), r.model().stats, nullptr);
      const auto x_tgt = ToLearningSpace(target.unsqueeze(0), r.model().stats, nullptr);
      network_t[absl::StrCat("T=", t)] = TimeCalls([&] { cross.One(x_src, x_tgt); }, p);
    }
    retarget[absl::StrCat("threads=", n)] = per_t;
    network[absl::StrCat("threads=", n)] = network_t;
  }
  (*out)["retarget_ms"] = retarget;
  (*out)["retarget_network_ms"] = network;
}

// Throughput: one batched network call per thread count.
Json TimeThroughput(CrossPass& cross, const Inputs& input, const std::vector<int64_t>& threads,
                    const Protocol& p) {
  const auto source = input("batch.source"), target = input("batch.target");
  Json tp{{"batch", source.size(0)}, {"T", source.size(2)}};
  for (int64_t n : threads) {
    at::set_num_threads(static_cast<int>(n));
    Json timing = TimeCalls([&] { cross.Batched(source, target); }, p);
    timing["seq_per_s"] = 1000.0 * source.size(0) / timing["median_ms"].get<double>();
    timing["seq_per_s_best"] = 1000.0 * source.size(0) / timing["min_ms"].get<double>();
    tp[absl::StrCat("threads=", n)] = timing;
  }
  return tp;
}

// Training steps (the set-up of BM_TrainStep; the threads are set before it, as there), with
// the shipped recipe's losses and with the paper's alone.
void TimeTrainSteps(Json* out) {
  const Protocol train{absl::GetFlag(FLAGS_train_warmup), absl::GetFlag(FLAGS_train_reps),
                       absl::GetFlag(FLAGS_train_reps), 0.0};
  const int64_t train_batch = absl::GetFlag(FLAGS_train_batch);
  const int64_t train_threads = absl::GetFlag(FLAGS_train_threads);
  for (bool extra : {true, false}) {
    at::set_num_threads(static_cast<int>(train_threads));
    TrainFixture f(extra, train_batch);
    size_t i = 0;
    Json timing = TimeCalls([&] { f.trainer->Step(f.batches[i++ % f.batches.size()]); }, train);
    timing["batch"] = train_batch;
    timing["T"] = f.batches[0].x.size(2);
    timing["threads"] = train_threads;
    (*out)[extra ? "train_step_ms" : "train_step_paper_losses_ms"] = timing;
  }
}

int TimeOurs(const std::string& path, const std::vector<int64_t>& frames,
             const std::vector<int64_t>& threads) {
  auto file = ReadSafetensors(path);
  if (!file.ok()) {
    std::cerr << "transmomo-bench-compare: " << file.status() << "\n";
    return 1;
  }
  const Inputs input = [&](const std::string& key) {
    auto it = file->tensors.find(key);
    if (it == file->tensors.end()) {
      std::cerr << "transmomo-bench-compare: " << path << " has no '" << key
                << "' (write it with --write_inputs and the same --frames)\n";
      std::exit(1);
    }
    return it->second;
  };
  const Protocol p{absl::GetFlag(FLAGS_warmup), absl::GetFlag(FLAGS_min_reps),
                   absl::GetFlag(FLAGS_max_reps), absl::GetFlag(FLAGS_min_time_s)};
  at::set_num_interop_threads(1);  // eager mode never uses the inter-op pool (as the server)
  const bool flush = absl::GetFlag(FLAGS_flush_denormal);
  const bool flush_ok = at::globalContext().setFlushDenormal(flush);

  Json out;
  out["implementation"] = "ours: C++17 / LibTorch (model/, bench/compare_main.cc)";
  out["what"] = WhatIsTimed();
  out["libtorch"] = {{"version", TORCH_VERSION},
                     {"parallel_info", at::get_parallel_info()},
                     {"config", at::show_config()},
                     {"mkldnn_enabled", at::globalContext().userEnabledMkldnn()},
                     {"num_interop_threads", at::get_num_interop_threads()},
                     {"flush_denormal", flush && flush_ok}};
  const Retargeter r(BenchRetargetModel());
  out["parameters"] = {{"autoencoder", CountParameters(*r.model().autoencoder)},
                       {"discriminator", CountParameters(*r.model().discriminator)}};
  CrossPass cross(r.model().autoencoder);
  TimeRetargets(r, cross, input, frames, threads, p, &out);
  out["batch_throughput"] = TimeThroughput(cross, input, threads, p);
  TimeTrainSteps(&out);
  out["native_libraries"] = NativeLibraries();
  std::cout << out.dump(2) << std::endl;
  return 0;
}

}  // namespace
}  // namespace transmomo

int main(int argc, char** argv) {
  // As transmomo-train runs (the training step's case); see training/heap_settings.h.
  transmomo::RestartWithTrainingHeapSettings(argv);
  transmomo::SetProgramUsage(
      "transmomo-bench-compare [--frames ...] [--threads ...]: our side of "
      "scripts/bench/bench-compare.sh (one JSON object of timings on stdout).");
  absl::ParseCommandLine(argc, argv);
  const auto frames = transmomo::ParseInts(absl::GetFlag(FLAGS_frames), "frames");
  const auto threads = transmomo::ParseInts(absl::GetFlag(FLAGS_threads), "threads");
  for (int64_t t : frames) {
    if (t % 8 != 0 || t < transmomo::kMinFrames) {
      std::cerr << "transmomo-bench-compare: --frames must be multiples of 8, at least 24 (the "
                   "reference accepts no other length)\n";
      return 2;
    }
  }
  if (!absl::GetFlag(FLAGS_write_inputs).empty()) {
    return transmomo::WriteInputs(absl::GetFlag(FLAGS_write_inputs), frames);
  }
  if (absl::GetFlag(FLAGS_inputs).empty()) {
    std::cerr << "usage: transmomo-bench-compare --write_inputs=FILE | --inputs=FILE [flags]\n"
                 "(scripts/bench/bench-compare.sh runs both and the PyTorch reference)\n";
    return 2;
  }
  return transmomo::TimeOurs(absl::GetFlag(FLAGS_inputs), frames, threads);
}
