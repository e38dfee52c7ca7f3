// The multi-person protocol; see multi_person.h.
#include "evaluation/multi_person.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "model/learning_space.h"
#include "model/network_rate.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

// The camera (multi_person.h).
constexpr double kCentreX = 960, kFocal = 1100, kCameraHeight = 1.2, kHorizon = 350;
// A target's picture: the body this tall, its first-frame mid-hip at x = 960, its feet at 900.
constexpr double kTargetHeightPx = 650, kTargetFeetY = 900;
constexpr int kMinSeenJoints = 5;

struct Performer {
  int motion = 0, c1 = 0;         // character c1 doing motion `motion`
  int c2 = 0, target_motion = 0;  // the target: character c2 doing target_motion
  double depth = 6;               // metres from the camera
  double x_start = 0, x_end = 0;  // lateral offset of the first and last frame, metres (linear)
};

// Depth and lateral path of each performer of `layout`: {depth, x_start, x_end}.
std::vector<std::array<double, 3>> LayoutPaths(SceneLayout layout) {
  switch (layout) {
    case SceneLayout::kSideBySide:
      return {{6.0, -0.9, -0.9}, {6.0, 0.9, 0.9}};
    case SceneLayout::kCrossing:
      return {{5.5, -1.8, 1.8}, {7.0, 1.8, -1.8}};
    case SceneLayout::kOneBehind:
      return {{5.0, 0.2, 0.2}, {8.0, -0.2, -0.2}};
    case SceneLayout::kTrio:
      return {{6.5, 0.0, 0.0}, {5.0, -1.6, -1.6}, {8.0, 1.6, 1.6}};
  }
  return {};
}

double Scale(const Performer& p) { return kFocal / p.depth; }  // pixels per metre

// The performers of one scene: distinct motions, a character each, a target each (another
// character doing another motion).
std::vector<Performer> ComposeScene(SceneLayout layout, int motions, int characters,
                                    std::mt19937_64* rng) {
  std::vector<int> order(motions);
  for (int m = 0; m < motions; ++m) order[m] = m;
  std::shuffle(order.begin(), order.end(), *rng);
  std::uniform_int_distribution<int> character(0, characters - 1);
  std::uniform_int_distribution<int> motion(0, motions - 1);
  std::vector<Performer> out;
  const auto paths = LayoutPaths(layout);
  for (size_t k = 0; k < paths.size(); ++k) {
    Performer p;
    p.motion = order[k % order.size()];
    p.c1 = character(*rng);
    do {
      p.c2 = character(*rng);
    } while (p.c2 == p.c1 && characters > 1);
    do {
      p.target_motion = motion(*rng);
    } while (p.target_motion == p.motion && motions > 1);
    p.depth = paths[k][0];
    p.x_start = paths[k][1];
    p.x_end = paths[k][2];
    out.push_back(p);
  }
  return out;
}

// The mid-hip x of frame 0 and the lowest point of frame 0 (largest y) of `view` [T, 15, 2].
std::pair<float, float> Ground(const torch::Tensor& view) {
  return {view[0][kMidHip][0].item<float>(), view[0].select(1, 1).max().item<float>()};
}

// `view` [T, 15, 2] metres (y down), relative to `ground` (the performer's first-frame hip x and
// lowest point), seen by the camera at the performer's place: [T, 15, 2] scene pixels.
torch::Tensor OnCamera(const torch::Tensor& view, std::pair<float, float> ground,
                       const Performer& p) {
  const int64_t t = view.size(0);
  const double s = Scale(p), floor_y = kHorizon + kFocal * kCameraHeight / p.depth;
  auto along =
      t > 1 ? torch::arange(t, torch::kFloat32) / static_cast<float>(t - 1) : torch::zeros({1});
  auto lateral = (p.x_start + (p.x_end - p.x_start) * along).view({t, 1});
  auto u = kCentreX + s * (view.select(2, 0) - ground.first + lateral);
  auto v = floor_y + s * (view.select(2, 1) - ground.second);
  return torch::stack({u, v}, 2).to(torch::kFloat32).contiguous();
}

// Distance from point q to segment ab.
double SegmentDistance(const float* q, const float* a, const float* b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len2 : 0;
  u = std::clamp(u, 0.0, 1.0);
  const double ex = a[0] + u * dx - q[0], ey = a[1] + u * dy - q[1];
  return std::sqrt(ex * ex + ey * ey);
}

// Whether point q is covered by the body `pose` [15, 2] pixels of a person `s` pixels per metre:
// capsules about its limbs (0.08 m), spine (0.17 m) and head (0.12 m about the nose).
bool Covered(const float* q, const float* pose, double s) {
  auto joint = [&](int j) { return pose + 2 * j; };
  if (SegmentDistance(q, joint(kNeck), joint(kMidHip)) < 0.17 * s) return true;
  if (SegmentDistance(q, joint(kNose), joint(kNose)) < 0.12 * s) return true;
  for (const auto& limb : kLimbs) {
    if (SegmentDistance(q, joint(limb.parent), joint(limb.child)) < 0.08 * s) return true;
  }
  return false;
}

// A performer's points as the detector gives them (ObservedByDetector), [T, 15, 2] scene pixels
// and confidences [T, 15]: 0.9 for every point when no faults are added.
Keypoints2d Detect(const torch::Tensor& pixels, double height_px, double strength, uint64_t seed,
                   double fps) {
  Keypoints2d k = ObservedByDetector(pixels, height_px, strength, seed, fps);
  if (k.confidence.empty()) k.confidence.assign(k.frames * kNumJoints, 0.9f);
  return k;
}

// The RMS distance of the joints [15, 2] from their centroid: a person's size in a frame.
double Size(const torch::Tensor& pose) {
  return (pose - pose.mean(0, true)).pow(2).sum(1).mean().sqrt().item<double>();
}

double Feet(const torch::Tensor& pose) {
  return std::max(pose[kLAnkle][1].item<double>(), pose[kRAnkle][1].item<double>());
}

// Points prepared as the service prepares a clip: [T, 15, 2], or an error.
absl::StatusOr<torch::Tensor> Prepared(const Keypoints2d& points, const PrepareOptions& options) {
  auto prepared = PrepareKeypoints(points, options);
  if (!prepared.ok()) return prepared.status();
  return std::move(prepared->joints);
}

torch::Tensor Flat(const torch::Tensor& clip) { return clip.to(torch::kFloat32).contiguous(); }

// One scene scored into `result`.
class SceneRun {
 public:
  SceneRun(const std::vector<BenchmarkMotion>& motions, const Retargeter& retargeter,
           const MultiPersonOptions& options, std::vector<Performer> performers, uint64_t seed,
           std::map<std::pair<int, int>, EncodedSequence>* targets, LayoutResult* result,
           std::vector<std::string>* refusals)
      : motions_(motions),
        r_(retargeter),
        o_(options),
        people_(std::move(performers)),
        seed_(seed),
        targets_(targets),
        result_(result),
        refusals_(refusals) {}

  void Run() {
    frames_ = o_.max_frames;
    for (const Performer& p : people_) {
      frames_ = std::min<int64_t>(frames_, motions_[p.motion].views[p.c1].size(0));
    }
    ++result_->scenes;
    Compose();
    Track();
    Retarget();
    ScorePlacement("scene", scene_);
    ScorePlacement("per_person", per_person_);
  }

 private:
  // Every performer's pixels, truth and detections; the frames' candidates in a random order.
  void Compose() {
    const int n = static_cast<int>(people_.size());
    pixels_.resize(n);
    truth_.resize(n);
    truth_height_.resize(n);
    hidden_points_.assign(n, 0);
    visibility_.assign(n, std::vector<Visibility>(frames_ * kNumJoints, Visibility::kSeen));
    std::vector<Keypoints2d> detected(n);
    for (int k = 0; k < n; ++k) {
      const Performer& p = people_[k];
      const BenchmarkMotion& m = motions_[p.motion];
      const auto view = m.views[p.c1].narrow(0, 0, frames_);
      const auto ground = Ground(view);
      pixels_[k] = OnCamera(view, ground, p);
      // The truth: c2 doing the motion at the source's size (the stage's measure: the robust
      // body height, learning_space.h), on the source's hip path (where the source stood).
      const auto truth = TruthFor(Protocol::kSourceView, motions_, p.c2, p.motion, p.target_motion)
                             .narrow(0, 0, frames_);
      const auto ratio = RobustBodyHeight(view.unsqueeze(0)) / RobustBodyHeight(truth.unsqueeze(0));
      auto placed = (truth - truth.narrow(1, kMidHip, 1)) * ratio + view.narrow(1, kMidHip, 1);
      truth_[k] = OnCamera(placed, ground, p);
      truth_height_[k] = motions_[p.target_motion].heights[p.c2] * ratio.item<double>() * Scale(p);
      detected[k] = Detect(pixels_[k], SourceHeight(k), o_.input_noise, DetectorSeed(k), m.fps);
    }
    // Occlusion, nearer people first.
    std::vector<int> near_first(n);
    for (int k = 0; k < n; ++k) near_first[k] = k;
    std::sort(near_first.begin(), near_first.end(),
              [&](int a, int b) { return people_[a].depth < people_[b].depth; });
    std::mt19937_64 rng(seed_);
    candidates_.assign(frames_, {});
    owner_.assign(frames_, {});
    for (int64_t f = 0; f < frames_; ++f) {
      std::vector<std::pair<int, std::vector<float>>> frame;
      for (int a = 0; a < n; ++a) {
        const int k = near_first[a];
        std::vector<float> candidate(kNumJoints * 3, 0.0f);
        int seen = 0;
        for (int j = 0; j < kNumJoints; ++j) {
          const float* q = &detected[k].xy[(f * kNumJoints + j) * 2];
          const float c = detected[k].confidence[f * kNumJoints + j];
          bool covered = false;
          for (int b = 0; b < a && !covered; ++b) {
            const int front = near_first[b];
            covered = Covered(q, pixels_[front][f].data_ptr<float>(), Scale(people_[front]));
          }
          if (covered) {
            visibility_[k][f * kNumJoints + j] = Visibility::kHidden;
            if (c > 0) ++hidden_points_[k];
          }
          if (covered || c <= 0) continue;
          candidate[j * 3] = q[0];
          candidate[j * 3 + 1] = q[1];
          candidate[j * 3 + 2] = c;
          ++seen;
        }
        if (seen >= kMinSeenJoints) {
          frame.emplace_back(k, std::move(candidate));
        } else {
          for (int j = 0; j < kNumJoints; ++j) {
            visibility_[k][f * kNumJoints + j] = Visibility::kUndetected;
          }
        }
      }
      std::shuffle(frame.begin(), frame.end(), rng);
      for (auto& [k, candidate] : frame) {
        owner_[f].push_back(k);
        candidates_[f].push_back(std::move(candidate));
      }
    }
  }

  uint64_t DetectorSeed(int k) const { return seed_ * 31 + static_cast<uint64_t>(k); }

  // Performer k's rest height in the scene, pixels.
  double SourceHeight(int k) const {
    return motions_[people_[k].motion].heights[people_[k].c1] * Scale(people_[k]);
  }

  // The tracks; each performer's identity switches and main track.
  void Track() {
    auto tracked = formats::TrackPeople(candidates_, kNumJoints, o_.tracking);
    TORCH_CHECK(tracked.ok(), std::string(tracked.status().message()));
    tracks_ = std::move(tracked->tracks);
    result_->tracks += static_cast<int64_t>(tracks_.size());
    const int n = static_cast<int>(people_.size());
    main_track_.assign(n, -1);
    for (int k = 0; k < n; ++k) {
      std::map<int, int64_t> frames_of;
      int last = -1;
      for (int64_t f = 0; f < frames_; ++f) {
        const int track = TrackOf(k, f);
        if (track < 0) continue;
        ++result_->person_frames;
        ++frames_of[track];
        if (last >= 0 && track != last) ++result_->identity_switches;
        last = track;
      }
      int64_t best = 0;
      for (const auto& [track, count] : frames_of) {
        if (count > best) {
          best = count;
          main_track_[k] = track;
        }
      }
    }
  }

  // The track that took performer k's detection in frame f, -1 if none did.
  int TrackOf(int k, int64_t f) const {
    const auto& owners = owner_[f];
    const auto it = std::find(owners.begin(), owners.end(), k);
    if (it == owners.end()) return -1;
    const int candidate = static_cast<int>(it - owners.begin());
    for (const auto& t : tracks_) {
      if (f >= t.first_frame && f <= t.last_frame && t.chosen[f - t.first_frame] == candidate) {
        return t.id;
      }
    }
    return -1;
  }

  // The target of performer p in its own picture, encoded with its lift geometry (cached).
  const EncodedSequence& TargetOf(const Performer& p) {
    const std::pair<int, int> key{p.c2, p.target_motion};
    auto it = targets_->find(key);
    if (it != targets_->end()) return it->second;
    const auto view = motions_[p.target_motion].views[p.c2];
    const auto ground = Ground(view);
    const float s = static_cast<float>(kTargetHeightPx / motions_[p.target_motion].heights[p.c2]);
    auto u = kCentreX + s * (view.select(2, 0) - ground.first);
    auto v = kTargetFeetY + s * (view.select(2, 1) - ground.second);
    // The clean points as they are (no faults: strength 0).
    auto prepared = Prepared(
        ObservedByDetector(Flat(torch::stack({u, v}, 2)), kTargetHeightPx, 0, 0, 30), o_.prepare);
    TORCH_CHECK(prepared.ok(), std::string(prepared.status().message()));
    const NetworkRate rate(prepared->size(0), motions_[p.target_motion].fps);
    return targets_->emplace(key, r_.EncodeStructure(rate.ToNetwork(*prepared), true))
        .first->second;
  }

  // Every performer's main track prepared and retargeted: the scene in one call, the baseline
  // one call per person; the per-person errors and the single-person protocol on the same pairs.
  void Retarget() {
    const int n = static_cast<int>(people_.size());
    scene_.assign(n, {});
    per_person_.assign(n, {});
    first_.assign(n, 0);
    std::vector<Retargeter::ScenePerson> scene;
    std::vector<int> in_scene;
    std::vector<NetworkRate> rates;
    for (int k = 0; k < n; ++k) {
      ++result_->people;
      const PersonTrackView track = MainTrack(k);
      if (track.track == nullptr) continue;
      auto prepared = Prepared(track.points, o_.prepare);
      if (!prepared.ok()) {
        ++result_->refused_people;
        if (refusals_->size() < 5) refusals_->push_back(std::string(prepared.status().message()));
        continue;
      }
      first_[k] = track.track->first_frame;
      rates.emplace_back(prepared->size(0), motions_[people_[k].motion].fps);
      Retargeter::ScenePerson person;
      person.source = rates.back().ToNetwork(*prepared);
      person.target = &TargetOf(people_[k]);
      scene.push_back(person);
      in_scene.push_back(k);
    }
    if (scene.empty()) return;
    const auto out = r_.RetargetScene(scene);
    for (size_t b = 0; b < scene.size(); ++b) {
      const int k = in_scene[b];
      scene_[k] = Flat(rates[b].FromNetwork(out.people[b].joints2d));
      const auto truth = truth_[k].narrow(0, first_[k], scene_[k].size(0));
      const ErrorSums errors = HipAlignedErrors(scene_[k], truth, truth_height_[k]);
      result_->errors["scene"].Add(errors);
      if (hidden_points_[k] == 0) result_->errors["scene_unoccluded"].Add(errors);
      ScoreByVisibility(k, "scene", scene_[k], truth, truth_height_[k]);

      const auto s = r_.Encode(scene[b].source, true, true);
      per_person_[k] = Flat(rates[b].FromNetwork(
          Retargeter::RetargetLifted3d(scene[b].source, s, *scene[b].target, false).joints2d));
      // The same track retargeted alone lands in the target's picture, scaled by the bodies'
      // size ratio: the truth scaled alike (the errors are hip-aligned).
      const float ratio = scene[b].target->placement.scale / s.placement.scale;
      result_->errors["per_person"].Add(
          HipAlignedErrors(per_person_[k], truth * ratio, truth_height_[k] * ratio));
      ScoreSinglePerson(k, hidden_points_[k] == 0);
    }
  }

  // The single-person protocol on performer p's pair: their clean view alone onto the same
  // target, against the truth in the target's picture.
  void ScoreSinglePerson(int k, bool unoccluded) {
    const Performer& p = people_[k];
    const BenchmarkMotion& m = motions_[p.motion];
    // The same detector faults as in the scene (the same seed, relative to the height).
    auto prepared = Prepared(Detect(Flat(m.views[p.c1].narrow(0, 0, frames_)), m.heights[p.c1],
                                    o_.input_noise, DetectorSeed(k), m.fps),
                             o_.prepare);
    if (!prepared.ok()) return;
    const NetworkRate rate(frames_, m.fps);
    const auto source = rate.ToNetwork(*prepared);
    const auto s = r_.Encode(source, true, true);
    const auto prediction =
        rate.FromNetwork(Retargeter::RetargetLifted3d(source, s, TargetOf(p), false).joints2d);
    const double px = kTargetHeightPx / motions_[p.target_motion].heights[p.c2];
    const auto truth = TruthFor(Protocol::kSourceView, motions_, p.c2, p.motion, p.target_motion)
                           .narrow(0, 0, frames_) *
                       static_cast<float>(px);
    const ErrorSums errors =
        HipAlignedErrors(prediction, truth, motions_[p.target_motion].heights[p.c2] * px);
    result_->errors["single_person"].Add(errors);
    if (unoccluded) result_->errors["single_person_unoccluded"].Add(errors);
    // On the same points as the scene's track.
    const int64_t t = scene_[k].size(0);
    ScoreByVisibility(k, "single_person", prediction.narrow(0, first_[k], t),
                      truth.narrow(0, first_[k], t), motions_[p.target_motion].heights[p.c2] * px);
  }

  // The hip-aligned errors of `prediction` against `truth` ([T, 15, 2] over performer k's track,
  // from first_[k]; `height` the truth's height) split by what the camera showed of each point:
  // "<method>_seen", "<method>_hidden" (behind a nearer person in a frame the person was
  // detected in), "<method>_undetected" (frames the person was not detected in at all).
  void ScoreByVisibility(int k, const std::string& method, const torch::Tensor& prediction,
                         const torch::Tensor& truth, double height) {
    const auto e = HipAlignedDeviations(prediction, truth, height).contiguous();  // [T, 15, 2]
    const double* err = e.data_ptr<double>();
    ErrorSums sums[3];
    for (int64_t f = 0; f < e.size(0); ++f) {
      for (int j = 0; j < kNumJoints; ++j) {
        const auto v = visibility_[k][(first_[k] + f) * kNumJoints + j];
        ErrorSums& s = sums[static_cast<int>(v)];
        for (int c = 0; c < 2; ++c) {
          const double x = err[(f * kNumJoints + j) * 2 + c];
          s.squared += x * x;
          s.absolute += std::abs(x);
          s.count += 1;
        }
      }
    }
    const char* names[3] = {"_seen", "_hidden", "_undetected"};
    for (int v = 0; v < 3; ++v) {
      if (sums[v].count == 0) continue;
      sums[v].pairs = 1;
      result_->errors[method + names[v]].Add(sums[v]);
    }
  }

  struct PersonTrackView {
    const formats::PersonTrack* track = nullptr;
    Keypoints2d points;  // the track's frames [first_frame, last_frame]
  };
  PersonTrackView MainTrack(int k) const {
    PersonTrackView v;
    if (main_track_[k] < 0) return v;
    v.track = &tracks_[main_track_[k]];
    Keypoints2d& p = v.points;
    p.frames = v.track->last_frame - v.track->first_frame + 1;
    p.xy.resize(p.frames * kNumJoints * 2);
    p.confidence.resize(p.frames * kNumJoints);
    for (int64_t i = 0; i < p.frames * kNumJoints; ++i) {
      p.xy[2 * i] = v.track->data[3 * i];
      p.xy[2 * i + 1] = v.track->data[3 * i + 1];
      p.confidence[i] = v.track->data[3 * i + 2];
    }
    return v;
  }

  // The placement measures of `predictions` (per performer, from its first_ frame) over every
  // frame two performers both have one.
  void ScorePlacement(const std::string& method, const std::vector<torch::Tensor>& predictions) {
    const int n = static_cast<int>(people_.size());
    PlacementSums& sums = result_->placement[method];
    auto at = [&](int k, int64_t f) -> std::optional<torch::Tensor> {
      if (!predictions[k].defined()) return std::nullopt;
      const int64_t i = f - first_[k];
      if (i < 0 || i >= predictions[k].size(0)) return std::nullopt;
      return predictions[k][i];
    };
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const double height = 0.5 * (truth_height_[a] + truth_height_[b]);
        for (int64_t f = 0; f < frames_; ++f) {
          const auto pa = at(a, f), pb = at(b, f);
          if (!pa || !pb) continue;
          const auto ta = truth_[a][f], tb = truth_[b][f];
          const double d_pred = ((*pa)[kMidHip] - (*pb)[kMidHip]).norm().item<double>();
          const double d_true = (ta[kMidHip] - tb[kMidHip]).norm().item<double>();
          sums.distance += std::abs(d_pred - d_true) / height;
          sums.size_ratio +=
              std::abs(std::log(Size(*pa) / Size(*pb)) - std::log(Size(ta) / Size(tb)));
          ++sums.frames;
          const double feet_true = Feet(ta) - Feet(tb);
          if (std::abs(feet_true) > 0.02 * height) {
            ++sums.order_frames;
            if ((Feet(*pa) - Feet(*pb) > 0) == (feet_true > 0)) ++sums.order_kept;
          }
        }
      }
    }
  }

  const std::vector<BenchmarkMotion>& motions_;
  const Retargeter& r_;
  const MultiPersonOptions& o_;
  std::vector<Performer> people_;
  uint64_t seed_;
  std::map<std::pair<int, int>, EncodedSequence>* targets_;
  LayoutResult* result_;
  std::vector<std::string>* refusals_;

  int64_t frames_ = 0;
  std::vector<torch::Tensor> pixels_, truth_;  // per performer [frames, 15, 2] scene pixels
  std::vector<double> truth_height_;           // per performer: the truth's rest height, pixels
  std::vector<int64_t> hidden_points_;         // per performer: points hidden by nearer people
  // Per performer [frames_, 15]: what the camera showed of each point.
  enum class Visibility : uint8_t { kSeen, kHidden, kUndetected };
  std::vector<std::vector<Visibility>> visibility_;
  std::vector<formats::Candidates> candidates_;
  std::vector<std::vector<int>> owner_;  // per frame, the performer of each candidate
  std::vector<formats::PersonTrack> tracks_;
  std::vector<int> main_track_;
  std::vector<int64_t> first_;                     // per performer, its track's first frame
  std::vector<torch::Tensor> scene_, per_person_;  // per performer, from first_
};

constexpr SceneLayout kLayouts[] = {SceneLayout::kSideBySide, SceneLayout::kCrossing,
                                    SceneLayout::kOneBehind, SceneLayout::kTrio};

}  // namespace

std::string SceneLayoutName(SceneLayout layout) {
  switch (layout) {
    case SceneLayout::kSideBySide:
      return "side_by_side";
    case SceneLayout::kCrossing:
      return "crossing";
    case SceneLayout::kOneBehind:
      return "one_behind";
    case SceneLayout::kTrio:
      return "trio";
  }
  return "?";
}

void PlacementSums::Add(const PlacementSums& o) {
  distance += o.distance;
  size_ratio += o.size_ratio;
  frames += o.frames;
  order_kept += o.order_kept;
  order_frames += o.order_frames;
}

void LayoutResult::Add(const LayoutResult& o) {
  scenes += o.scenes;
  people += o.people;
  person_frames += o.person_frames;
  identity_switches += o.identity_switches;
  tracks += o.tracks;
  refused_people += o.refused_people;
  for (const auto& [name, e] : o.errors) errors[name].Add(e);
  for (const auto& [name, p] : o.placement) placement[name].Add(p);
}

MultiPersonResult RunMultiPersonBenchmark(const std::vector<BenchmarkMotion>& motions,
                                          const Retargeter& retargeter,
                                          const MultiPersonOptions& options) {
  torch::InferenceMode guard;
  MultiPersonResult result;
  std::mt19937_64 rng(options.seed);
  std::map<std::pair<int, int>, EncodedSequence> targets;
  const int characters = static_cast<int>(motions[0].views.size());
  for (int s = 0; s < options.scenes; ++s) {
    const SceneLayout layout = kLayouts[s % 4];
    auto performers = ComposeScene(layout, static_cast<int>(motions.size()), characters, &rng);
    LayoutResult& into = result.by_layout[SceneLayoutName(layout)];
    SceneRun(motions, retargeter, options, std::move(performers),
             options.seed * 1000003ull + static_cast<uint64_t>(s), &targets, &into,
             &result.refusals)
        .Run();
  }
  for (const auto& [name, r] : result.by_layout) result.all.Add(r);
  return result;
}

}  // namespace transmomo
