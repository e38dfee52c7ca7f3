// The inference entry on plain buffers over transmomo::Retargeter; see inference.h.
#include "model/inference.h"

#include <torch/torch.h>

#include <exception>
#include <map>
#include <utility>

#include "model/model_file.h"
#include "model/network_rate.h"
#include "model/retargeter.h"

namespace transmomo {
namespace {

// A tensor of `shape` over the floats at `data`, without a copy. Model calls only read their inputs
// (Retargeter's methods are const on theirs), and every tensor made here lives only inside the
// call that reads it, while the caller's buffer outlives it.
torch::Tensor Over(const float* data, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(data), shape, torch::kFloat32);
}
torch::Tensor Over(const std::vector<float>& v, std::vector<int64_t> shape) {
  return Over(v.data(), std::move(shape));
}

std::vector<float> ToVector(const torch::Tensor& t) {
  auto c = t.to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

torch::Tensor Joints(const PoseRows& clip) { return Over(clip.xy, {clip.frames, kNumJoints, 2}); }

// The codes of a model encoding `e` of `clip`: the motion code `with_motion`, the limb lengths
// and lift geometry `with_lift`.
Codes CodesOf(const EncodedSequence& e, const PoseRows& clip, bool with_motion, bool with_lift) {
  Codes out;
  if (with_lift) {
    out.limb_lengths = ToVector(e.limb_lengths);
    out.lift.lengths = ToVector(e.lift.lengths);
    out.lift.depth_lengths = ToVector(e.lift.depth_lengths);
    out.lift.facing = static_cast<float>(e.lift.facing);
  }
  if (with_motion) {
    out.motion.frames = e.frames;
    out.motion.length = e.motion.size(0);
    out.motion.values = ToVector(e.motion);
  }
  out.body = ToVector(e.body);
  out.view = ToVector(e.view);
  out.placement = e.placement;
  out.width = clip.width;
  out.height = clip.height;
  out.fps = clip.fps;
  return out;
}

// What a retarget needs of the target's codes, as the Retargeter takes them: the body and view
// codes, the placement, the limb lengths and the lift geometry that `codes` has.
EncodedSequence TargetOf(const Codes& codes) {
  EncodedSequence t;
  t.placement = codes.placement;
  if (!codes.body.empty()) t.body = Over(codes.body, {kBodyCodeChannels});
  if (!codes.view.empty()) t.view = Over(codes.view, {kViewCodeChannels});
  if (!codes.limb_lengths.empty()) t.limb_lengths = Over(codes.limb_lengths, {kNumLimbGroups});
  if (!codes.lift.empty()) {
    t.lift.lengths = Over(codes.lift.lengths, {kNumLimbGroups});
    t.lift.depth_lengths = Over(codes.lift.depth_lengths, {kNumLimbGroups});
    t.lift.facing = codes.lift.facing;
  }
  return t;
}

// A result at the network's rate back at the clip's own frames.
Decoded AtClipRate(const NetworkRate& rate, const DecodedSequence& d) {
  Decoded out;
  out.joints2d = ToVector(rate.FromNetwork(d.joints2d));
  out.joints3d = ToVector(rate.FromNetwork(d.joints3d));
  out.frames = rate.frames();
  return out;
}

}  // namespace

std::string RetargetSpecProblem(const RetargetSpec& spec) {
  const bool inline_target = spec.target_pose.frames > 0;
  if (inline_target == (spec.target_codes != nullptr)) {
    return inline_target ? "both a target clip and target codes" : "no target";
  }
  if (spec.method == RetargetMethod::kLiftedLimbs && spec.view != ViewMode::kSource) {
    return "a lifted-limbs retarget keeps the source's view";
  }
  if (spec.view != ViewMode::kYaw && spec.yaw != 0) return "a yaw without ViewMode::kYaw";
  if (inline_target) return "";
  const Codes& t = *spec.target_codes;
  if (spec.method == RetargetMethod::kLiftedLimbs && t.limb_lengths.size() != kNumLimbGroups) {
    return "a lifted-limbs retarget needs the target's " + std::to_string(kNumLimbGroups) +
           " limb lengths, got " + std::to_string(t.limb_lengths.size());
  }
  if (spec.method == RetargetMethod::kLifted3d &&
      (t.lift.lengths.size() != kNumLimbGroups || t.lift.depth_lengths.size() != kNumLimbGroups)) {
    return "a lifted-3D retarget needs the target's lift geometry (" +
           std::to_string(kNumLimbGroups) + " + " + std::to_string(kNumLimbGroups) +
           " lengths), got " + std::to_string(t.lift.lengths.size()) + " + " +
           std::to_string(t.lift.depth_lengths.size());
  }
  if (t.body.size() != kBodyCodeChannels || t.view.size() != kViewCodeChannels) {
    return "the target's body and view codes must have " + std::to_string(kBodyCodeChannels) +
           " and " + std::to_string(kViewCodeChannels) + " values";
  }
  return "";
}

namespace {

// One person of a scene as a retarget: in the source's view, on its stage.
RetargetSpec OnStage(const ScenePerson& person, RetargetMethod method) {
  RetargetSpec one;
  one.source = person.source;
  one.target_pose = person.target_pose;
  one.target_codes = person.target_codes;
  one.method = method;
  one.view = ViewMode::kSource;
  one.on_source_stage = true;
  return one;
}

}  // namespace

std::string SceneSpecProblem(const SceneSpec& spec) {
  if (spec.people.empty()) return "no people";
  for (size_t k = 0; k < spec.people.size(); ++k) {
    if (std::string problem = RetargetSpecProblem(OnStage(spec.people[k], spec.method));
        !problem.empty()) {
      return "person " + std::to_string(k) + ": " + problem;
    }
  }
  return "";
}

absl::StatusOr<std::unique_ptr<Inference>> Inference::Load(const std::string& model_path) {
  auto bundle = LoadModel(model_path);
  if (!bundle.ok()) return bundle.status();
  try {
    at::set_num_interop_threads(1);  // eager mode never uses the inter-op pool
  } catch (const std::exception&) {
    // Already set (a second model in the same process): keep it.
  }
  return std::unique_ptr<Inference>(
      new Inference(std::make_unique<const Retargeter>(*std::move(bundle))));
}

Inference::Inference(std::unique_ptr<const Retargeter> retargeter)
    : retargeter_(std::move(retargeter)) {}
Inference::~Inference() = default;

const std::string& Inference::version() const { return retargeter_->version(); }

void Inference::SetThreadsOfThisThread(int threads) {
  thread_local int configured = 0;
  if (configured != threads) {
    at::set_num_threads(threads);
    configured = threads;
  }
}

Codes Inference::Encode(const PoseRows& clip, CodeSet set) const {
  torch::InferenceMode guard;
  if (set == CodeSet::kMotionAndStructure) {
    // The motion code stays at the clip's own rate, since Decode turns it into clip frames.
    return CodesOf(retargeter_->Encode(Joints(clip)), clip, /*with_motion=*/true,
                   /*with_lift=*/false);
  }
  // The structure of a slow clip is taken from it at the network's rate.
  const NetworkRate rate(clip.frames, clip.fps);
  return CodesOf(
      retargeter_->EncodeStructure(rate.ToNetwork(Joints(clip)), /*with_limb_lengths=*/true), clip,
      /*with_motion=*/false, /*with_lift=*/true);
}

Decoded Inference::Decode(const Codes& codes, double yaw) const {
  torch::InferenceMode guard;
  const DecodedSequence d = retargeter_->Decode(
      Over(codes.motion.values, {codes.motion.length, kMotionCodeChannels}),
      Over(codes.body, {kBodyCodeChannels}), Over(codes.view, {kViewCodeChannels}), codes.placement,
      codes.motion.frames, yaw);
  Decoded out;
  out.frames = d.joints2d.size(0);
  out.joints3d = ToVector(d.joints3d);
  out.joints2d = ToVector(d.joints2d);
  return out;
}

RetargetOutcome Inference::Retarget(const RetargetSpec& spec) const {
  torch::InferenceMode guard;
  const Retargeter& r = *retargeter_;
  const double yaw = spec.view == ViewMode::kYaw ? spec.yaw : 0.0;
  const bool turn_to_target = spec.view == ViewMode::kTarget;
  const bool inline_target = spec.target_pose.frames > 0;
  // Both clips at the network's rate; the result comes back to the source's frames.
  const NetworkRate rate(spec.source.frames, spec.source.fps);
  const torch::Tensor source = rate.ToNetwork(Joints(spec.source));
  torch::Tensor target;
  if (inline_target) {
    target = NetworkRate(spec.target_pose.frames, spec.target_pose.fps)
                 .ToNetwork(Joints(spec.target_pose));
  }
  // The target as the result is placed: in its picture, or on the source's stage.
  const auto placed = [&](const EncodedSequence& t, const EncodedSequence& s) {
    return spec.on_source_stage ? Retargeter::OnSourceStage(t, s) : t;
  };
  RetargetOutcome out;
  if (inline_target && spec.method == RetargetMethod::kLifted3d) {
    // Both sequences' codes and reconstructions in one batched pass.
    const std::vector<EncodedSequence> both = r.EncodeWithLift({source, target});
    out.target_codes =
        CodesOf(both[1], spec.target_pose, /*with_motion=*/false, /*with_lift=*/true);
    out.decoded =
        AtClipRate(rate, Retargeter::RetargetLifted3d(source, both[0], placed(both[1], both[0]),
                                                      turn_to_target, yaw));
    return out;
  }
  if (inline_target) {
    const bool lift = spec.method != RetargetMethod::kDecoder;
    out.target_codes = CodesOf(r.EncodeStructure(target, /*with_limb_lengths=*/lift),
                               spec.target_pose, /*with_motion=*/false, lift);
  }
  const EncodedSequence target_codes =
      TargetOf(inline_target ? out.target_codes : *spec.target_codes);
  switch (spec.method) {
    case RetargetMethod::kDecoder: {
      // The source's body code is never used, its view code only outside the target's view.
      const EncodedSequence s = r.Encode(source, /*with_structure=*/!turn_to_target);
      const EncodedSequence t = placed(target_codes, s);
      out.decoded = AtClipRate(rate, r.Retarget(s, t, turn_to_target ? t.view : s.view, yaw));
      break;
    }
    case RetargetMethod::kLiftedLimbs: {
      const EncodedSequence s = r.Encode(source, true, /*with_limb_lengths=*/true);
      out.decoded = AtClipRate(rate, r.RetargetLiftedLimbs(source, s, placed(target_codes, s)));
      break;
    }
    case RetargetMethod::kLifted3d: {
      const EncodedSequence s = r.Encode(source, true, /*with_limb_lengths=*/true);
      out.decoded = AtClipRate(rate, Retargeter::RetargetLifted3d(
                                         source, s, placed(target_codes, s), turn_to_target, yaw));
      break;
    }
  }
  return out;
}

std::vector<RetargetOutcome> Inference::RetargetScene(const SceneSpec& spec) const {
  torch::InferenceMode guard;
  const size_t n = spec.people.size();
  std::vector<RetargetOutcome> out(n);
  if (spec.method != RetargetMethod::kLifted3d) {
    for (size_t k = 0; k < n; ++k) out[k] = Retarget(OnStage(spec.people[k], spec.method));
    return out;
  }
  // Every clip at the network's rate; each result comes back to its source's frames.
  std::vector<NetworkRate> rates;
  std::vector<Retargeter::ScenePerson> people(n);
  std::vector<EncodedSequence> stored(n);
  std::map<const float*, torch::Tensor> inline_targets;
  rates.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const ScenePerson& p = spec.people[k];
    rates.emplace_back(p.source.frames, p.source.fps);
    people[k].source = rates[k].ToNetwork(Joints(p.source));
    if (p.target_codes != nullptr) {
      stored[k] = TargetOf(*p.target_codes);
      people[k].target = &stored[k];
    } else if (auto it = inline_targets.find(p.target_pose.xy); it != inline_targets.end()) {
      people[k].target_joints = it->second;  // one target for several people: one encode
    } else {
      people[k].target_joints =
          NetworkRate(p.target_pose.frames, p.target_pose.fps).ToNetwork(Joints(p.target_pose));
      inline_targets.emplace(p.target_pose.xy, people[k].target_joints);
    }
  }
  const Retargeter::SceneResult scene = retargeter_->RetargetScene(people);
  for (size_t k = 0; k < n; ++k) {
    out[k].decoded = AtClipRate(rates[k], scene.people[k]);
    if (people[k].target == nullptr) {
      out[k].target_codes = CodesOf(scene.inline_targets[k], spec.people[k].target_pose,
                                    /*with_motion=*/false, /*with_lift=*/true);
    }
  }
  return out;
}

}  // namespace transmomo
