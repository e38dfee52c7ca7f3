// transmomo-eval: the ground-truth retargeting benchmark (paper Tables 1-2 protocol on mocap).
//
//   transmomo-eval --data DIR[,DIR...] [--split validation|all] [--model FILE]
//                  [--max_pairs 2000] [--seed 123] [--json OUT.json] [--figure OUT.png]
//
// --split validation reproduces transmomo-train's held-out performers (same --data, --exclude,
// --split_seed and --validation_fraction as the training run); --split all uses every clip, for
// folders the model has never seen. Prints a markdown table; --json writes
// {"pairs": N, "methods": {"transmomo": {"mse": .., "mae": ..}, "limb_norm": .., ...}}.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_format.h"
#include "common/program_usage.h"
#include "evaluation/benchmark.h"
#include "evaluation/multi_person.h"
#include "model/model_file.h"
#include "model/safetensors.h"
#include "model/skeleton.h"
#include "render/pose_drawing.h"
#include "training/mocap_corpus.h"

ABSL_FLAG(std::vector<std::string>, data, {}, "folders of BVH / ASF-AMC clips (comma-separated)");
ABSL_FLAG(std::vector<std::string>, exclude, {}, "skip files whose path contains one of these");
ABSL_FLAG(std::string, split, "validation",
          "validation (the trainer's held-out performers) or all");
ABSL_FLAG(uint64_t, split_seed, 1, "the training run's --seed (for --split validation)");
ABSL_FLAG(double, validation_fraction, 0.1, "the training run's --validation_fraction");
ABSL_FLAG(std::string, model, "", "model file (default: $TRANSMOMO_MODEL or the shipped weights)");
ABSL_FLAG(bool, baselines_only, false, "evaluate only the rule-based baselines");
ABSL_FLAG(int64_t, max_pairs, 2000, "pairs sampled when there are more");
ABSL_FLAG(uint64_t, seed, 123, "seed of the views, characters and pair sampling");
ABSL_FLAG(std::string, json, "", "write the results as JSON here");
ABSL_FLAG(std::string, figure, "", "write the paper's Fig. 11 style grid here (PNG)");
ABSL_FLAG(std::string, curve, "",
          "novel-view protocol: write the error-against-yaw curve here (PNG)");
ABSL_FLAG(double, fps, 30.0,
          "frame rate the clips are played at (the model is trained at 30; other rates show "
          "what a video at that rate gets)");
ABSL_FLAG(double, min_native_fps, transmomo::kMinNativeFps,
          "clips slower than this go through the network at 30 fps and back, as the service "
          "runs them (0: every clip at its own rate)");
ABSL_FLAG(int, threads, 1, "LibTorch threads");
ABSL_FLAG(bool, rigid_bones, false, "post-process decoded bones to one length per clip");
ABSL_FLAG(bool, diagnostics, false,
          "source-view: also score the diag_* rows (the lifted limb normalization with one input "
          "replaced by the truth)");
ABSL_FLAG(int64_t, structure_window, 0,
          "body/view codes as the mean over windows of this many frames (0 = whole clip)");
ABSL_FLAG(std::string, protocol, "source-view",
          "source-view (the paper's), target-view, novel-view, reference-still (the target is "
          "one frame of its clip), multi-person (performers composed into one camera, each onto "
          "its own body: evaluation/multi_person.h)");
ABSL_FLAG(int, scenes, 40, "multi-person: scenes composed (the four layouts in turn)");
ABSL_FLAG(std::string, still_frame, "middle",
          "reference-still: which frame of the target clip is the still (middle or random)");
ABSL_FLAG(std::string, truth, "target-body",
          "target-body (motion i on the target's body) or source-performer (c2 on the source "
          "performer's skeleton, which differs from the target's body when the performers do)");
ABSL_FLAG(std::string, input_noise, "none",
          "none, or detector: seeded detector faults (jitter, drift, dropouts, outliers with low "
          "confidence, left/right swaps; training/detector_noise.h) on every source and target "
          "the methods see; the truth stays clean");
ABSL_FLAG(double, noise_strength, 1.0,
          "--input_noise detector: the faults' strength (1 = typical)");
ABSL_FLAG(std::string, cleanup, "robust",
          "how the learned methods prepare their inputs: robust (the service's default front end) "
          "or fill (gaps filled linearly, nothing else)");
ABSL_FLAG(double, cleanup_gain, 0.5,
          "--cleanup robust: the factor on each track's adaptive smoothing (its Wiener ratio)");
ABSL_FLAG(bool, cleanup_outliers, true, "--cleanup robust: drop outliers");
ABSL_FLAG(bool, cleanup_swaps, true, "--cleanup robust: undo left/right swaps");
ABSL_FLAG(bool, cleanup_seen_joints, true,
          "--cleanup robust: refill each missing point from the joints seen in its frame "
          "(model/seen_joint_fill.h)");
ABSL_FLAG(double, smoothing_sigma, 0,
          "Gaussian smoothing of the learned methods' prepared inputs, frames (0 = off)");
ABSL_FLAG(std::string, characters, "default",
          "benchmark character set: default (8 jittered presets), limb-groups (one to three "
          "limb groups rescaled, and a child) or cmu-subjects (real CMU subjects' bodies, "
          "--skeletons, --bodies)");
ABSL_FLAG(std::string, skeletons, "",
          "--characters cmu-subjects: the subject skeleton folder (default: "
          "$TRANSMOMO_DATA/skeletons/cmu_subjects, TRANSMOMO_DATA defaulting to ../shared/data)");
ABSL_FLAG(std::string, bodies, "validation",
          "--characters cmu-subjects: validation (the bodies transmomo-train never sees), train "
          "or all");

namespace transmomo {
namespace {

std::string DefaultSkeletonFolder() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return std::string(env != nullptr ? env : "../shared/data") + "/skeletons/cmu_subjects";
}

std::string DefaultModelPath() {
  if (const char* env = std::getenv("TRANSMOMO_MODEL")) return env;
  return TRANSMOMO_DEFAULT_MODEL;
}

// Inputs on the diagonal, prediction (colour) over ground truth (grey) off it.
void WriteFigure(const std::string& path, const std::vector<BenchmarkMotion>& motions,
                 const Retargeter& retargeter) {
  const std::vector<int> chars = {0, 3, 4, 8};
  const int n = static_cast<int>(std::min<size_t>(chars.size(), motions.size()));
  const int cell = 220;
  cv::Mat img(n * cell, n * cell, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const auto& src = motions[r];
      const int frame = static_cast<int>(src.views[chars[r]].size(0) / 2);
      torch::Tensor shown, truth;
      if (r == c) {
        shown = src.views[chars[r]][frame];
      } else {
        shown = PredictPair(retargeter, src, chars[r], motions[c], chars[c])[frame];
        truth = src.views[chars[c]][frame];
      }
      const double height = src.heights[chars[c]];
      auto place = [&](const torch::Tensor& pose) {
        auto p = (pose - pose[kMidHip]) * (0.6 * cell / height);
        p.select(1, 0) += c * cell + cell / 2;
        p.select(1, 1) += r * cell + cell * 0.45;
        return p.contiguous();
      };
      cv::Mat roi = img;
      if (truth.defined()) DrawStickFigure(&roi, place(truth).data_ptr<float>(), 5, true);
      DrawStickFigure(&roi, place(shown).data_ptr<float>(), 2, false);
      cv::rectangle(img, {c * cell, r * cell}, {(c + 1) * cell - 1, (r + 1) * cell - 1},
                    cv::Scalar(230, 230, 230));
    }
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomically(path, std::string(png.begin(), png.end())).IgnoreError();
}

// MSE against the yaw offset for each method measured at every offset (novel-view protocol).
void WriteCurve(const std::string& path, const BenchmarkResult& result) {
  const int w = 640, h = 400, left = 80, right = 150, top = 20, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<std::string> methods;
  double hi = 0;
  for (const char* m : {"transmomo", "limb_norm", "oracle_ln"}) {
    if (!result.methods.count(std::string(m) + "@0")) continue;
    methods.push_back(m);
    for (double deg : kNovelViewDegrees) {
      hi = std::max(
          hi, result.methods.at(absl::StrFormat("%s@%d", m, static_cast<int>(deg))).all.mse());
    }
  }
  if (hi <= 0) return;
  auto px = [&](double deg) { return static_cast<int>(left + (w - left - right) * deg / 180.0); };
  auto py = [&](double v) { return static_cast<int>(top + (h - top - bottom) * (1 - v / hi)); };
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, cv::Scalar(0, 0, 0));
  for (double deg : kNovelViewDegrees) {
    cv::putText(img, absl::StrFormat("%d", static_cast<int>(deg)), {px(deg) - 10, h - bottom + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, "yaw from the target's view (degrees)", {left + 60, h - 12},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(img, absl::StrFormat("MSE (max %.4f)", hi), {5, top + 12}, cv::FONT_HERSHEY_SIMPLEX,
              0.4, cv::Scalar(0, 0, 0));
  const cv::Scalar colours[] = {{40, 40, 220}, {220, 90, 30}, {40, 160, 40}};
  for (size_t i = 0; i < methods.size(); ++i) {
    cv::Point prev(-1, -1);
    for (double deg : kNovelViewDegrees) {
      const double v =
          result.methods.at(absl::StrFormat("%s@%d", methods[i], static_cast<int>(deg))).all.mse();
      cv::Point p(px(deg), py(v));
      cv::circle(img, p, 3, colours[i], -1, cv::LINE_AA);
      if (prev.x >= 0) cv::line(img, prev, p, colours[i], 2, cv::LINE_AA);
      prev = p;
    }
    cv::putText(img, methods[i], {w - right + 10, top + 20 + 20 * static_cast<int>(i)},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, colours[i]);
  }
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomically(path, std::string(png.begin(), png.end())).IgnoreError();
}

absl::Status Invalid(absl::string_view message) { return absl::InvalidArgumentError(message); }

// The clips the benchmark plays: --data minus --exclude, the validation performers of the
// training run's split (--split validation) or all of them.
absl::StatusOr<std::vector<std::string>> BenchmarkClipPaths() {
  if (absl::GetFlag(FLAGS_data).empty()) return Invalid("--data is required");
  const std::string split = absl::GetFlag(FLAGS_split);
  if (split != "validation" && split != "all") return Invalid("--split must be validation or all");
  CorpusReport report;
  auto clips = LoadMocapCorpus(absl::GetFlag(FLAGS_data), absl::GetFlag(FLAGS_exclude), &report);
  if (!clips.ok()) return clips.status();
  std::vector<Clip3d> chosen = *clips;
  if (split == "validation") {
    std::vector<Clip3d> train;
    chosen.clear();
    SplitByPerformer(*clips, absl::GetFlag(FLAGS_validation_fraction),
                     absl::GetFlag(FLAGS_split_seed), &train, &chosen);
  }
  std::vector<std::string> paths;
  for (const auto& c : chosen) paths.push_back(c.name);
  return paths;
}

// The characters of --characters (the real bodies of --skeletons and --bodies for
// cmu-subjects), each motion played on each, at --fps.
absl::StatusOr<std::vector<BenchmarkMotion>> BenchmarkMotionsFromFlags(
    const std::vector<std::string>& paths, uint64_t seed) {
  const double fps = absl::GetFlag(FLAGS_fps);
  if (!(fps >= 1 && fps <= 480)) {
    return Invalid(absl::StrFormat("--fps must lie in [1, 480], got %g", fps));
  }
  SubjectSetOptions subjects;
  subjects.folder = absl::GetFlag(FLAGS_skeletons).empty() ? DefaultSkeletonFolder()
                                                           : absl::GetFlag(FLAGS_skeletons);
  const std::string bodies = absl::GetFlag(FLAGS_bodies);
  if (bodies == "train") {
    subjects.split = mocap::BodySplit::kTrain;
  } else if (bodies == "all") {
    subjects.split = mocap::BodySplit::kAll;
  } else if (bodies != "validation") {
    return Invalid(absl::StrCat("--bodies must be validation, train or all, got '", bodies, "'"));
  }
  auto characters = CharacterSet(absl::GetFlag(FLAGS_characters), seed, subjects);
  if (!characters.ok())
    return Invalid(absl::StrCat("--characters: ", characters.status().message()));
  std::vector<std::string> failures;
  auto motions = BuildBenchmark(paths, *characters, seed, &failures, fps);
  for (const auto& f : failures) std::fprintf(stderr, "skipped %s\n", f.c_str());
  return motions;
}

// The model of --model (null with --baselines_only); *version its version, "none" without.
absl::StatusOr<std::unique_ptr<Retargeter>> RetargeterFromFlags(std::string* version) {
  *version = "none";
  if (absl::GetFlag(FLAGS_baselines_only)) return std::unique_ptr<Retargeter>();
  const std::string path =
      absl::GetFlag(FLAGS_model).empty() ? DefaultModelPath() : absl::GetFlag(FLAGS_model);
  auto model = LoadModel(path);
  if (!model.ok()) return model.status();
  *version = model->version();
  RetargeterOptions ropts;
  ropts.rigid_bones = absl::GetFlag(FLAGS_rigid_bones);
  ropts.structure_window_frames = absl::GetFlag(FLAGS_structure_window);
  return std::make_unique<Retargeter>(std::move(*model), ropts);
}

// --cleanup and its tuning: the front end the learned methods' inputs go through.
absl::Status CleanupFromFlags(PrepareOptions* prepare) {
  if (absl::GetFlag(FLAGS_cleanup) == "fill") {
    prepare->cleanup = PrepareOptions::Cleanup::kFillOnly;
    prepare->fill_from_seen_joints = false;
  } else if (absl::GetFlag(FLAGS_cleanup) != "robust") {
    return Invalid(
        absl::StrCat("--cleanup must be robust or fill, got '", absl::GetFlag(FLAGS_cleanup), "'"));
  }
  prepare->repair.adaptive_gain = absl::GetFlag(FLAGS_cleanup_gain);
  prepare->repair.drop_outliers = absl::GetFlag(FLAGS_cleanup_outliers);
  prepare->repair.undo_swaps = absl::GetFlag(FLAGS_cleanup_swaps);
  if (!absl::GetFlag(FLAGS_cleanup_seen_joints)) prepare->fill_from_seen_joints = false;
  if (!(prepare->repair.adaptive_gain >= 0)) return Invalid("--cleanup_gain must be >= 0");
  prepare->smoothing_sigma = absl::GetFlag(FLAGS_smoothing_sigma);
  if (!(prepare->smoothing_sigma >= 0 && prepare->smoothing_sigma <= 10)) {
    return Invalid("--smoothing_sigma must lie in [0, 10]");
  }
  return absl::OkStatus();
}

absl::StatusOr<BenchmarkOptions> BenchmarkOptionsFromFlags(uint64_t seed) {
  BenchmarkOptions options;
  // The multi-person protocol's truth is in the source's view (multi_person.h).
  const std::string name = absl::GetFlag(FLAGS_protocol);
  auto protocol = ParseProtocol(name == "multi-person" ? "source-view" : name);
  if (!protocol.ok()) {
    return Invalid(absl::StrCat(protocol.status().message(), " or multi-person"));
  }
  options.protocol = *protocol;
  options.max_pairs = absl::GetFlag(FLAGS_max_pairs);
  options.seed = seed;
  options.diagnostics = absl::GetFlag(FLAGS_diagnostics);
  options.min_native_fps = absl::GetFlag(FLAGS_min_native_fps);
  const std::string truth = absl::GetFlag(FLAGS_truth);
  if (truth != "target-body" && truth != "source-performer") {
    return Invalid(
        absl::StrCat("--truth must be target-body or source-performer, got '", truth, "'"));
  }
  options.truth_on_target_body = truth == "target-body";
  const std::string still = absl::GetFlag(FLAGS_still_frame);
  if (still == "middle") {
    options.still_frame = BenchmarkOptions::StillFrame::kMiddle;
  } else if (still == "random") {
    options.still_frame = BenchmarkOptions::StillFrame::kRandom;
  } else {
    return Invalid(absl::StrCat("--still_frame must be middle or random, got '", still, "'"));
  }
  const std::string noise = absl::GetFlag(FLAGS_input_noise);
  if (noise == "detector") {
    options.input_noise = absl::GetFlag(FLAGS_noise_strength);
    if (!(options.input_noise > 0 && options.input_noise <= 10)) {
      return Invalid(
          absl::StrFormat("--noise_strength must lie in (0, 10], got %g", options.input_noise));
    }
  } else if (noise != "none") {
    return Invalid(absl::StrCat("--input_noise must be none or detector, got '", noise, "'"));
  }
  if (auto s = CleanupFromFlags(&options.prepare); !s.ok()) return s;
  return options;
}

// The run's JSON: what was measured and every method's errors.
nlohmann::json ResultJson(const BenchmarkResult& result, const BenchmarkOptions& options,
                          const std::vector<BenchmarkMotion>& motions, const std::string& version) {
  nlohmann::json j;
  j["pairs"] = result.pairs;
  j["motions"] = motions.size();
  j["characters"] = motions[0].views.size();
  j["model_version"] = version;
  j["split"] = absl::GetFlag(FLAGS_split);
  j["protocol"] = ProtocolName(options.protocol);
  j["character_set"] = absl::GetFlag(FLAGS_characters);
  j["truth"] = absl::GetFlag(FLAGS_truth);
  if (options.protocol == Protocol::kReferenceStill) {
    j["still_frame"] = absl::GetFlag(FLAGS_still_frame);
  }
  j["unit"] = "target character height (rest ankle-to-head)";
  j["input_noise"] = absl::GetFlag(FLAGS_input_noise);
  if (options.input_noise > 0) j["noise_strength"] = options.input_noise;
  j["cleanup"] = absl::GetFlag(FLAGS_cleanup);
  j["smoothing_sigma"] = options.prepare.smoothing_sigma;
  j["refused_pairs"] = result.refused_pairs;
  j["refusals"] = result.refusals;
  j["front_end"] = {{"prepared_clips", result.prepared_clips},
                    {"filled_points", result.filled_points},
                    {"outliers_dropped", result.outliers_dropped},
                    {"swaps_undone", result.swaps_undone}};
  j["truth_limb_cv"] = result.truth_limb_cv;
  for (const auto& [name, r] : result.methods) {
    j["methods"][name] = {{"mse", r.all.mse()},
                          {"mae", r.all.mae()},
                          {"mse_same_motion", r.same_motion.mse()},
                          {"mse_different_motion", r.different_motion.mse()},
                          {"accel_error", r.all.acceleration_error()},
                          {"limb_cv", r.all.limb_cv()}};
    for (const auto& [family, e] : r.by_family) {
      j["methods"][name]["by_family"][family] = {{"mse", e.mse()}, {"count", e.count}};
    }
  }
  for (const auto& [name, e] : result.length_errors) {
    std::vector<double> groups;
    for (int g = 0; g < kNumLimbGroups; ++g) groups.push_back(e.group_mean(g));
    j["length_errors"][name] = {{"mean", e.mean()},
                                {"groups", groups},
                                {"proportions_mean", e.proportions_mean()},
                                {"clips", e.clips}};
  }
  return j;
}

// The run's tables on stdout: the methods, lifted 3D against LN by skeleton family, the
// targets' length estimates, and a summary.
void PrintResult(const BenchmarkResult& result, const BenchmarkOptions& options,
                 const std::vector<BenchmarkMotion>& motions, const std::string& version) {
  std::printf(
      "| method | MSE | MAE | MSE same motion | MSE different motion | accel error | limb CV |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const auto& [name, r] : result.methods) {
    std::printf("| %s | %.6f | %.5f | %.6f | %.6f | %.5f | %.4f |\n", name.c_str(), r.all.mse(),
                r.all.mae(), r.same_motion.mse(), r.different_motion.mse(),
                r.all.acceleration_error(), r.all.limb_cv());
  }
  if (result.methods.count("transmomo_lifted3d") && result.methods.count("limb_norm")) {
    std::printf(
        "\nby the skeleton family of the truth's body: MSE\n"
        "| family | lifted 3D | LN | lifted 3D / LN |\n|---|---|---|---|\n");
    const auto& ln = result.methods.at("limb_norm").by_family;
    for (const auto& [family, e] : result.methods.at("transmomo_lifted3d").by_family) {
      if (!ln.count(family)) continue;
      const double rule = ln.at(family).mse();
      std::printf("| %s | %.6f | %.6f | %.2fx |\n", family.c_str(), e.mse(), rule,
                  rule > 0 ? e.mse() / rule : 0.0);
    }
  }
  if (!result.length_errors.empty()) {
    std::printf(
        "\nlength estimates of the targets: error per limb group against the truth, %%, "
        "and of the proportions (the common scale removed)\n"
        "| estimate | mean |");
    for (const auto& g : kLimbGroupNames) std::printf(" %s |", std::string(g).c_str());
    std::printf(" proportions | clips |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& [name, e] : result.length_errors) {
      std::printf("| %s | %.2f |", name.c_str(), 100 * e.mean());
      for (int g = 0; g < kNumLimbGroups; ++g) std::printf(" %.2f |", 100 * e.group_mean(g));
      std::printf(" %.2f | %lld |\n", 100 * e.proportions_mean(), static_cast<long long>(e.clips));
    }
  }
  std::printf(
      "\ntruth limb CV %.4f; front end: %lld clips, %lld points filled, %lld outliers "
      "dropped, %lld swaps undone; %lld pairs refused\n",
      result.truth_limb_cv, static_cast<long long>(result.prepared_clips),
      static_cast<long long>(result.filled_points), static_cast<long long>(result.outliers_dropped),
      static_cast<long long>(result.swaps_undone), static_cast<long long>(result.refused_pairs));
  std::printf("\n%s protocol, %lld pairs, %zu motions x %zu characters, model %s\n",
              ProtocolName(options.protocol).c_str(), static_cast<long long>(result.pairs),
              motions.size(), motions[0].views.size(), version.c_str());
}

nlohmann::json LayoutJson(const LayoutResult& r) {
  nlohmann::json j;
  j["scenes"] = r.scenes;
  j["people"] = r.people;
  j["refused_people"] = r.refused_people;
  j["tracks"] = r.tracks;
  j["person_frames"] = r.person_frames;
  j["identity_switches"] = r.identity_switches;
  j["switches_per_1000_person_frames"] = r.switches_per_1000();
  for (const auto& [name, e] : r.errors) {
    j["per_person"][name] = {
        {"mse", e.mse()}, {"mae", e.mae()}, {"people", e.pairs}, {"points", e.count / 2}};
  }
  for (const auto& [name, p] : r.placement) {
    j["placement"][name] = {{"distance_error", p.distance_error()},
                            {"size_ratio_log_error", p.size_ratio_error()},
                            {"depth_order_kept", p.order_kept_fraction()},
                            {"pair_frames", p.frames}};
  }
  return j;
}

// The multi-person protocol's JSON (multi_person.h): every layout and all of them.
nlohmann::json MultiPersonJson(const MultiPersonResult& result, const MultiPersonOptions& options,
                               const std::vector<BenchmarkMotion>& motions,
                               const std::string& version) {
  nlohmann::json j = LayoutJson(result.all);
  j["protocol"] = "multi-person";
  j["model_version"] = version;
  j["motions"] = motions.size();
  j["characters"] = motions[0].views.size();
  j["character_set"] = absl::GetFlag(FLAGS_characters);
  j["input_noise"] = absl::GetFlag(FLAGS_input_noise);
  if (options.input_noise > 0) j["noise_strength"] = options.input_noise;
  j["unit"] = "the truth's height (per person); the pair's mean truth height (distance)";
  j["refusals"] = result.refusals;
  for (const auto& [name, r] : result.by_layout) j["by_layout"][name] = LayoutJson(r);
  return j;
}

// The multi-person protocol on `motions`: its JSON on stdout and in --json.
int RunMultiPerson(const std::vector<BenchmarkMotion>& motions, const Retargeter& retargeter,
                   const BenchmarkOptions& benchmark, const std::string& version) {
  MultiPersonOptions options;
  options.scenes = absl::GetFlag(FLAGS_scenes);
  options.seed = benchmark.seed;
  options.input_noise = benchmark.input_noise;
  options.prepare = benchmark.prepare;
  const auto result = RunMultiPersonBenchmark(motions, retargeter, options);
  const std::string json = MultiPersonJson(result, options, motions, version).dump(2);
  std::printf("%s\n", json.c_str());
  if (!absl::GetFlag(FLAGS_json).empty()) std::ofstream(absl::GetFlag(FLAGS_json)) << json << "\n";
  return 0;
}

// 2 for a bad flag, 1 for anything else, with its message on stderr.
int Fail(const absl::Status& s) {
  std::fprintf(stderr, "%s\n", std::string(s.message()).c_str());
  return s.code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
}

int Run() {
  torch::set_num_threads(absl::GetFlag(FLAGS_threads));
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  auto paths = BenchmarkClipPaths();
  if (!paths.ok()) return Fail(paths.status());
  auto motions = BenchmarkMotionsFromFlags(*paths, seed);
  if (!motions.ok()) return Fail(motions.status());
  std::string version;
  auto retargeter = RetargeterFromFlags(&version);
  if (!retargeter.ok()) return Fail(retargeter.status());
  const bool multi_person = absl::GetFlag(FLAGS_protocol) == "multi-person";
  if (multi_person) {
    if (!*retargeter) return Fail(Invalid("--protocol multi-person needs a model"));
  }
  auto options = BenchmarkOptionsFromFlags(seed);
  if (!options.ok()) return Fail(options.status());
  if (multi_person) return RunMultiPerson(*motions, **retargeter, *options, version);
  const BenchmarkResult result = RunBenchmark(*motions, retargeter->get(), *options);
  if (result.pairs == 0) {
    std::fprintf(stderr, "every pair was refused by the preparation, e.g. %s\n",
                 result.refusals.empty() ? "?" : result.refusals[0].c_str());
    return 1;
  }
  PrintResult(result, *options, *motions, version);
  if (!absl::GetFlag(FLAGS_json).empty()) {
    std::ofstream(absl::GetFlag(FLAGS_json))
        << ResultJson(result, *options, *motions, version).dump(2) << "\n";
  }
  if (!absl::GetFlag(FLAGS_curve).empty() && options->protocol == Protocol::kNovelView) {
    WriteCurve(absl::GetFlag(FLAGS_curve), result);
  }
  if (!absl::GetFlag(FLAGS_figure).empty() && *retargeter) {
    WriteFigure(absl::GetFlag(FLAGS_figure), *motions, **retargeter);
  }
  return 0;
}

}  // namespace
}  // namespace transmomo

int main(int argc, char** argv) {
  transmomo::SetProgramUsage(
      "transmomo-eval [--data DIRS] [--model FILE] [--protocol P] [--characters SET] ...: the "
      "ground-truth retargeting benchmark (JSON on stdout; docs in model/MODEL.md).");
  absl::ParseCommandLine(argc, argv);
  return transmomo::Run();
}
