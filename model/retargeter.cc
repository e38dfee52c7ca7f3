// Encode / decode / retarget on pixels; see retargeter.h.
#include "model/retargeter.h"

#include <algorithm>
#include <map>

#include "model/code_sizes.h"
#include "model/learning_space.h"
#include "model/learning_space_buffers.h"
#include "model/lifting.h"
#include "model/perturbation.h"
#include "model/skeleton.h"
#include "model/time_major_network.h"

namespace transmomo {
namespace {

constexpr int64_t kStep = kTemporalDownsampling;  // frames per motion-code step

// The lift's depth smoothing (SmoothDepth, lifting.h): chosen on the ground-truth benchmark's
// target-view protocol, clean and with detector noise.
constexpr double kLiftDepthLambda = 100.0;

// The windows of a time axis of `length` steps: cores [s, e) of `core` steps with `context`
// steps each side, clipped at the true ends: fn(a, b, s, e) computes steps [a, b) and keeps
// the core.
void ForEachWindow(int64_t length, int64_t core, int64_t context,
                   const std::function<void(int64_t, int64_t, int64_t, int64_t)>& fn) {
  for (int64_t s = 0; s < length; s += core) {
    const int64_t e = std::min(length, s + core);
    fn(std::max<int64_t>(0, s - context), std::min(length, e + context), s, e);
  }
}

// ForEachWindow on tensors, concatenating the cores of the outputs: fn(a, b) returns
// [1, C, (b - a) * ratio].
torch::Tensor Windowed(int64_t length, int64_t core, int64_t context, int64_t ratio,
                       const std::function<torch::Tensor(int64_t, int64_t)>& fn) {
  std::vector<torch::Tensor> parts;
  ForEachWindow(length, core, context, [&](int64_t a, int64_t b, int64_t s, int64_t e) {
    parts.push_back(fn(a, b).narrow(2, (s - a) * ratio, (e - s) * ratio));
  });
  return torch::cat(parts, 2);
}

}  // namespace

namespace {

// Limb lengths [B, T, 14] of joints [B, T, 15, D].
torch::Tensor LimbLengthsPerFrame(const torch::Tensor& joints) {
  std::vector<torch::Tensor> lengths;
  for (const auto& limb : kLimbs) {
    lengths.push_back((joints.select(2, limb.child) - joints.select(2, limb.parent)).norm(2, -1));
  }
  return torch::stack(lengths, 2);
}

}  // namespace

torch::Tensor MedianGroupLengths(const torch::Tensor& joints) {
  auto median = std::get<0>(LimbLengthsPerFrame(joints).median(1));  // [B, 14]
  auto group_sum = torch::zeros({joints.size(0), kNumLimbGroups}, median.options());
  auto group_n = torch::zeros({kNumLimbGroups}, median.options());
  for (int l = 0; l < kNumLimbs; ++l) {
    group_sum.select(1, kLimbs[l].group) += median.select(1, l);
    group_n[kLimbs[l].group] += 1;
  }
  return group_sum / group_n;
}

torch::Tensor SetLimbLengths(const torch::Tensor& joints, const torch::Tensor& group_lengths) {
  const int64_t b = joints.size(0), t = joints.size(1), d = joints.size(3);
  auto len = LimbLengthsPerFrame(joints);           // [B, T, 14]
  auto wanted = GroupToLimbFactors(group_lengths);  // [B, 14]
  auto factors = (wanted.unsqueeze(1) / len.clamp_min(1e-6)).reshape({b * t, kNumLimbs});
  return ScaleLimbs(joints.reshape({b * t, 1, kNumJoints, d}), factors).view(joints.sizes());
}

torch::Tensor MakeBonesRigid(const torch::Tensor& joints3d) {
  return SetLimbLengths(joints3d, MedianGroupLengths(joints3d));
}

Retargeter::Retargeter(ModelBundle model, RetargeterOptions options)
    : model_(std::move(model)), options_(options), version_(model_.version()) {
  model_.autoencoder->eval();
  model_.discriminator->eval();
  model_.autoencoder->decoder->PrepareInference();
  fast_network_ = std::make_shared<const TimeMajorNetwork>(model_.autoencoder);
  flat_stats_ = std::make_shared<const FlatStats>(FlatStats::From(model_.stats));
}

bool Retargeter::EncodesFast(int64_t frames) const {
  const int64_t tp = PaddedLength(frames), w = options_.structure_window_frames;
  return options_.fast_path && (w <= 0 || tp <= w);
}

bool Retargeter::DecodesFast(int64_t /*code_steps*/) const {
  return options_.fast_path && !options_.rigid_bones;
}

void Retargeter::EncodeFast(const torch::Tensor& joints, EncodedSequence* out, bool motion,
                            bool structure) const {
  const int64_t t = joints.size(0), tp = PaddedLength(t), l = tp / kStep;
  const auto pixels = joints.to(torch::kFloat32).contiguous();
  thread_local std::vector<float> x;
  FastInput(pixels.data_ptr<float>(), t, &out->placement, &x);
  if (motion) {
    out->motion = torch::empty({l, kMotionCodeChannels});  // EncodedSequence's [L, 128]
    float* rows = out->motion.data_ptr<float>();
    if (tp <= options_.max_single_pass_frames) {
      fast_network_->EncodeMotion(x.data(), tp, rows);
    } else {
      thread_local std::vector<float> window;
      ForEachWindow(l, options_.window_core_frames / kStep, options_.window_context_frames / kStep,
                    [&](int64_t a, int64_t b, int64_t s, int64_t e) {
                      window.resize((b - a) * kMotionCodeChannels);
                      fast_network_->EncodeMotion(x.data() + kStep * a * kInputChannels,
                                                  kStep * (b - a), window.data());
                      std::copy(window.begin() + (s - a) * kMotionCodeChannels,
                                window.begin() + (e - a) * kMotionCodeChannels,
                                rows + s * kMotionCodeChannels);
                    });
    }
  }
  if (structure) {
    out->body = torch::empty({kBodyCodeChannels});
    out->view = torch::empty({kViewCodeChannels});
    fast_network_->EncodeStructure(x.data(), tp, out->body.data_ptr<float>(),
                                   out->view.data_ptr<float>());
  }
  TrimScratchBuffer(&x);
}

DecodedSequence Retargeter::DecodeFast(const torch::Tensor& motion, const torch::Tensor& body,
                                       const torch::Tensor& view, const Placement& placement,
                                       int64_t frames, double yaw) const {
  const int64_t l = motion.size(0);
  const auto m = motion.to(torch::kFloat32).reshape({l, kMotionCodeChannels}).contiguous();
  const float* rows = m.data_ptr<float>();  // time-major, as the network takes it
  const auto b = body.to(torch::kFloat32).contiguous(), v = view.to(torch::kFloat32).contiguous();
  thread_local std::vector<float> decoded;
  decoded.resize(kStep * l * kOutputChannels);
  if (kStep * l <= options_.max_single_pass_frames) {
    fast_network_->Decode(rows, l, b.data_ptr<float>(), v.data_ptr<float>(), decoded.data());
  } else {
    thread_local std::vector<float> window;
    ForEachWindow(l, options_.window_core_frames / kStep, options_.window_context_frames / kStep,
                  [&](int64_t a, int64_t e2, int64_t s, int64_t e) {
                    window.resize(kStep * (e2 - a) * kOutputChannels);
                    fast_network_->Decode(rows + a * kMotionCodeChannels, e2 - a,
                                          b.data_ptr<float>(), v.data_ptr<float>(), window.data());
                    std::copy(window.begin() + kStep * (s - a) * kOutputChannels,
                              window.begin() + kStep * (e - a) * kOutputChannels,
                              decoded.begin() + kStep * s * kOutputChannels);
                  });
  }
  DecodedSequence result =
      FastOutput(decoded.data(), std::min<int64_t>(frames, kStep * l), placement, yaw);
  TrimScratchBuffer(&decoded);
  return result;
}

void Retargeter::FastInput(const float* pixels, int64_t frames, Placement* placement,
                           std::vector<float>* x) const {
  const int64_t tp = PaddedLength(frames);
  placement->scale = BodyHeight(pixels, frames);
  placement->start_x = pixels[2 * kMidHip];
  placement->start_y = pixels[2 * kMidHip + 1];
  x->resize(tp * kInputChannels);
  ToLearningSpaceRows(pixels, frames, tp, placement->scale, *flat_stats_, x->data());
}

DecodedSequence Retargeter::FastOutput(const float* decoded, int64_t frames,
                                       const Placement& placement, double yaw) const {
  DecodedSequence result;
  result.joints3d = torch::empty({frames, kNumJoints, 3});
  result.joints2d = torch::empty({frames, kNumJoints, 2});
  FromDecodedRows(decoded, frames, *flat_stats_, placement.scale, placement.start_x,
                  placement.start_y, yaw, result.joints3d.data_ptr<float>(),
                  result.joints2d.data_ptr<float>());
  return result;
}

int64_t Retargeter::PaddedLength(int64_t frames) {
  return std::max<int64_t>(kMinFrames, (frames + kStep - 1) / kStep * kStep);
}

torch::Tensor Retargeter::PadTime(const torch::Tensor& x, int64_t length) {
  const int64_t t = x.size(0);
  if (length <= t) return x;
  std::vector<int64_t> idx(length);
  const int64_t period = std::max<int64_t>(1, 2 * (t - 1));
  for (int64_t n = 0; n < length; ++n) {
    int64_t m = t == 1 ? 0 : n % period;
    idx[n] = m < t ? m : period - m;  // ... t-2, t-1, t-2, ... 1, 0, 1, ...
  }
  return x.index_select(0, torch::tensor(idx, torch::kLong));
}

torch::Tensor Retargeter::ToNetwork(const torch::Tensor& joints, Placement* placement) const {
  const int64_t t = joints.size(0);
  auto batch = joints.to(torch::kFloat32).unsqueeze(0);  // [1, T, 15, 2]
  auto scale = RobustBodyHeight(batch);
  PlacementTensors p;
  auto x = ToLearningSpaceWithScale(PadTime(joints, PaddedLength(t)).unsqueeze(0), scale,
                                    model_.stats, &p);
  placement->scale = p.scale.item<float>();
  placement->start_x = p.start[0][0].item<float>();
  placement->start_y = p.start[0][1].item<float>();
  return x;
}

torch::Tensor Retargeter::EncodeMotion(const torch::Tensor& x) const {
  auto& enc = *model_.autoencoder->motion_encoder;
  const int64_t tp = x.size(2);
  if (tp <= options_.max_single_pass_frames) return enc.forward(x);
  const int64_t c = options_.window_context_frames;
  return Windowed(
      tp / kStep, options_.window_core_frames / kStep, c / kStep, 1,
      [&](int64_t a, int64_t b) { return enc.forward(x.narrow(2, kStep * a, kStep * (b - a))); });
}

torch::Tensor Retargeter::DecodeLearning(const torch::Tensor& motion, const torch::Tensor& body,
                                         const torch::Tensor& view) const {
  auto& dec = *model_.autoencoder->decoder;
  auto b = body.view({1, kBodyCodeChannels}), v = view.view({1, kViewCodeChannels});
  const int64_t l = motion.size(0);  // [L, 128] -> the modules' [1, 128, L]
  auto m = motion.t().reshape({1, kMotionCodeChannels, l});
  if (kStep * l <= options_.max_single_pass_frames) return dec.forward(m, b, v);
  const int64_t c = options_.window_context_frames;
  return Windowed(l, options_.window_core_frames / kStep, c / kStep, kStep,
                  [&](int64_t a, int64_t e) { return dec.forward(m.narrow(2, a, e - a), b, v); });
}

void Retargeter::StructureCodes(const torch::Tensor& x, torch::Tensor* body,
                                torch::Tensor* view) const {
  auto& ae = *model_.autoencoder;
  const int64_t t = x.size(2), w = options_.structure_window_frames;
  if (w <= 0 || t <= w) {
    *body = ae.body_encoder->forward(x).squeeze(0);
    *view = ae.view_encoder->forward(x).squeeze(0);
    return;
  }
  std::vector<torch::Tensor> windows;
  for (int64_t a = 0;; a += w / 2) {
    const int64_t start = std::min(a, t - w);
    windows.push_back(x.narrow(2, start, w));
    if (start == t - w) break;
  }
  const auto batch = torch::cat(windows, 0);  // [N, C, w]
  *body = ae.body_encoder->forward(batch).mean(0);
  *view = ae.view_encoder->forward(batch).mean(0);
}

EncodedSequence Retargeter::EncodeStructure(const torch::Tensor& joints,
                                            bool with_limb_lengths) const {
  // The lift geometry needs the motion code (for the reconstruction); the codes alone do not.
  EncodedSequence out = EncodeParts(joints, /*motion=*/with_limb_lengths, /*structure=*/true,
                                    /*lift=*/with_limb_lengths);
  out.motion = torch::Tensor();  // EncodeStructure returns no motion code
  return out;
}

EncodedSequence Retargeter::Encode(const torch::Tensor& joints, bool with_structure,
                                   bool with_limb_lengths) const {
  return EncodeParts(joints, /*motion=*/true, with_structure,
                     /*lift=*/with_structure && with_limb_lengths);
}

EncodedSequence Retargeter::EncodeParts(const torch::Tensor& joints, bool motion, bool structure,
                                        bool lift) const {
  torch::InferenceMode guard;
  EncodedSequence out;
  out.frames = joints.size(0);
  if (EncodesFast(out.frames)) {
    EncodeFast(joints, &out, motion, structure);
  } else {
    auto x = ToNetwork(joints, &out.placement);
    if (motion) out.motion = EncodeMotion(x).squeeze(0).t().contiguous();
    if (structure) StructureCodes(x, &out.body, &out.view);
  }
  if (lift) SetLiftGeometry(joints, &out);
  return out;
}

void Retargeter::SetLiftGeometry(const torch::Tensor& joints, EncodedSequence* e) const {
  // The reconstruction in the sequence's own pixels, aligned with `joints`.
  SetLiftGeometry(joints, Decode(e->motion, e->body, e->view, e->placement, e->frames).joints3d, e);
}

void Retargeter::SetLiftGeometry(const torch::Tensor& joints, const torch::Tensor& recon,
                                 EncodedSequence* e) {
  const float scale = e->placement.scale;
  const auto lengths = EstimateGroupLengths(joints, recon);
  e->limb_lengths = lengths.decoded / scale;
  e->lift.lengths = lengths.floored / scale;
  e->lift.depth_lengths = lengths.fused / scale;
  // The lifted depth smoothed, and the reconstruction's hip depth (the hip path's).
  e->lift.lifted3d = SmoothDepth(LiftRigid(joints, recon, lengths.fused), kLiftDepthLambda);
  e->lift.facing = MeanFacing(e->lift.lifted3d);
  e->lift.recon3d = SmoothDepth(recon, kLiftDepthLambda, kMidHip);
}

std::vector<EncodedSequence> Retargeter::EncodeWithLift(
    const std::vector<torch::Tensor>& sequences) const {
  torch::InferenceMode guard;
  const size_t n = sequences.size();
  std::vector<EncodedSequence> out(n);
  // The batch: sequences that one fast encode and one fast decode take whole.
  std::vector<size_t> batch;
  for (size_t i = 0; i < n; ++i) {
    const int64_t frames = sequences[i].size(0), tp = PaddedLength(frames);
    if (EncodesFast(frames) && DecodesFast(tp / kStep) && tp <= options_.max_single_pass_frames) {
      batch.push_back(i);
    } else {
      out[i] = Encode(sequences[i], /*with_structure=*/true, /*with_limb_lengths=*/true);
    }
  }
  if (batch.empty()) return out;
  const size_t m = batch.size();
  std::vector<torch::Tensor> pixels(m);
  std::vector<std::vector<float>> x(m), decoded(m);
  std::vector<TimeMajorNetwork::EncodeJob> encode(m);
  std::vector<TimeMajorNetwork::DecodeJob> decode(m);
  for (size_t b = 0; b < m; ++b) {
    EncodedSequence& e = out[batch[b]];
    pixels[b] = sequences[batch[b]].to(torch::kFloat32).contiguous();
    const int64_t t = pixels[b].size(0), tp = PaddedLength(t), l = tp / kStep;
    e.frames = t;
    FastInput(pixels[b].data_ptr<float>(), t, &e.placement, &x[b]);
    e.motion = torch::empty({l, kMotionCodeChannels});  // EncodedSequence's [L, 128]
    e.body = torch::empty({kBodyCodeChannels});
    e.view = torch::empty({kViewCodeChannels});
    encode[b] = {x[b].data(), tp, e.motion.data_ptr<float>(), e.body.data_ptr<float>(),
                 e.view.data_ptr<float>()};
    decoded[b].resize(tp * kOutputChannels);
    decode[b] = {e.motion.data_ptr<float>(), l, e.body.data_ptr<float>(), e.view.data_ptr<float>(),
                 decoded[b].data()};
  }
  fast_network_->Encode(encode.data(), static_cast<int64_t>(m));
  fast_network_->Decode(decode.data(), static_cast<int64_t>(m));
  for (size_t b = 0; b < m; ++b) {
    EncodedSequence& e = out[batch[b]];
    const int64_t l = decode[b].l, f = std::min<int64_t>(e.frames, kStep * l);
    SetLiftGeometry(pixels[b], FastOutput(decoded[b].data(), f, e.placement, 0.0).joints3d, &e);
  }
  return out;
}

DecodedSequence Retargeter::RetargetLiftedLimbs(const torch::Tensor& source_joints,
                                                const EncodedSequence& source,
                                                const EncodedSequence& target) const {
  torch::InferenceMode guard;
  TORCH_CHECK(source.limb_lengths.defined() && target.limb_lengths.defined(),
              "RetargetLiftedLimbs needs the limb lengths of both sequences");
  const float size_ratio = target.placement.scale / source.placement.scale;
  // Pixels of the source -> pixels of the target, per limb group.
  auto ratio = (target.limb_lengths / source.limb_lengths.clamp_min(1e-6)) * size_ratio;
  auto src = source_joints.to(torch::kFloat32).unsqueeze(0);              // [1, T, 15, 2]
  auto scaled = ScaleLimbs(src, GroupToLimbFactors(ratio.unsqueeze(0)));  // the hip stays
  auto hip = src.narrow(2, kMidHip, 1);                                   // [1, T, 1, 2]
  auto start =
      torch::tensor({target.placement.start_x, target.placement.start_y}).view({1, 1, 1, 2});
  auto new_hip = start + (hip - hip.narrow(1, 0, 1)) * size_ratio;
  DecodedSequence result;
  result.joints2d = (scaled - hip + new_hip).squeeze(0);
  // 3D: the source's reconstruction in the target's placement, with the target's lengths.
  auto rec = Decode(source.motion, source.body, source.view, target.placement, source.frames);
  result.joints3d = SetLimbLengths(rec.joints3d.unsqueeze(0),
                                   (target.limb_lengths * target.placement.scale).unsqueeze(0))
                        .squeeze(0);
  return result;
}

DecodedSequence Retargeter::RetargetLifted3d(const torch::Tensor& source_joints,
                                             const EncodedSequence& source,
                                             const EncodedSequence& target, bool turn_to_target,
                                             double yaw) {
  torch::InferenceMode guard;
  TORCH_CHECK(source.lift.recon3d.defined() && source.lift.lifted3d.defined() &&
                  source.lift.lengths.defined() && target.lift.lengths.defined() &&
                  target.lift.depth_lengths.defined(),
              "RetargetLifted3d needs the lift geometry of both sequences");
  const float s_scale = source.placement.scale, t_scale = target.placement.scale;
  const float size_ratio = t_scale / s_scale;
  // Every limb scaled by the ratio of the two bodies' lengths (in the target's view the fused
  // lengths the lift was made with, so that a lifted limb of the source's length comes out the
  // target's), in the target's pixels. A scale keeps each frame's 2D exactly the source's up to
  // the ratio, where setting every frame's limb to one 3D length would move the 2D with every
  // change of the lift's (smoothed) depth.
  const auto lengths =
      turn_to_target
          ? target.lift.depth_lengths / source.lift.depth_lengths.clamp_min(1e-6) * size_ratio
          : target.lift.lengths / source.lift.lengths.clamp_min(1e-6) * size_ratio;
  // The hip path (x, depth, y): the source's 2D hip with the reconstruction's hip depth,
  // relative to its first frame, in target pixels.
  const auto path = HipPath(source_joints, source.lift.recon3d, size_ratio);  // [T, 3]
  const double turn =
      (turn_to_target ? YawBetweenFacings(source.lift.facing, target.lift.facing) : 0.0) + yaw;
  const float start[3] = {target.placement.start_x, 0.0f, target.placement.start_y};
  DecodedSequence result;
  RetargetLifted(source.lift.lifted3d, lengths, LimbChange::kScale, path, turn, start,
                 &result.joints3d, &result.joints2d);
  return result;
}

EncodedSequence Retargeter::OnSourceStage(const EncodedSequence& target,
                                          const EncodedSequence& source) {
  EncodedSequence staged = target;
  staged.placement = source.placement;
  return staged;
}

Retargeter::SceneResult Retargeter::RetargetScene(const std::vector<ScenePerson>& people) const {
  torch::InferenceMode guard;
  // One batch: every source, then the inline targets.
  std::vector<torch::Tensor> batch;
  std::vector<int64_t> inline_row(people.size(), -1);
  for (const ScenePerson& p : people) batch.push_back(p.source);
  std::map<const void*, int64_t> row_of;  // an inline target shared by people: one row
  for (size_t k = 0; k < people.size(); ++k) {
    TORCH_CHECK((people[k].target != nullptr) != people[k].target_joints.defined(),
                "RetargetScene: person ", k, " needs exactly one of a target and target joints");
    if (people[k].target != nullptr) continue;
    const void* data = people[k].target_joints.data_ptr();
    auto [it, added] = row_of.emplace(data, static_cast<int64_t>(batch.size()));
    if (added) batch.push_back(people[k].target_joints);
    inline_row[k] = it->second;
  }
  std::vector<EncodedSequence> encoded = EncodeWithLift(batch);
  SceneResult out;
  out.inline_targets.resize(people.size());
  for (size_t k = 0; k < people.size(); ++k) {
    if (inline_row[k] >= 0) out.inline_targets[k] = encoded[inline_row[k]];
    const EncodedSequence& target = inline_row[k] >= 0 ? out.inline_targets[k] : *people[k].target;
    out.people.push_back(RetargetLifted3d(people[k].source, encoded[k],
                                          OnSourceStage(target, encoded[k]),
                                          /*turn_to_target=*/false));
  }
  return out;
}

DecodedSequence Retargeter::Decode(const torch::Tensor& motion, const torch::Tensor& body,
                                   const torch::Tensor& view, const Placement& placement,
                                   int64_t frames, double yaw) const {
  torch::InferenceMode guard;
  if (DecodesFast(motion.size(0))) return DecodeFast(motion, body, view, placement, frames, yaw);
  auto out = DecodeLearning(motion, body, view);  // [1, 45, 8L]
  out = out.narrow(2, 0, std::min<int64_t>(frames, out.size(2)));
  auto local3d = Destandardize3d(out, model_.stats) * placement.scale;  // [1, T, 15, 3]
  // The velocity of frame 0 is 0 by definition (Localize): the first hip sits at `start`.
  local3d.select(1, 0).select(1, kNumJoints - 1).zero_();
  if (options_.rigid_bones) {
    // Hip-relative 15-joint layout (hip at the origin), made rigid, back to the local layout.
    auto joints =
        torch::cat({local3d.narrow(2, 0, kMidHip), torch::zeros_like(local3d.narrow(2, 0, 1)),
                    local3d.narrow(2, kMidHip, 6)},
                   2);
    auto rigid = MakeBonesRigid(joints);
    local3d = torch::cat({rigid.narrow(2, 0, kMidHip), rigid.narrow(2, kMidHip + 1, 6),
                          local3d.narrow(2, kNumJoints - 1, 1)},
                         2);
  }
  auto start3 = torch::tensor({placement.start_x, 0.0f, placement.start_y}).view({1, 3});
  auto start2 = torch::tensor({placement.start_x, placement.start_y}).view({1, 2});
  DecodedSequence result;
  result.joints3d = Globalize(local3d, start3).squeeze(0);
  auto rotated = yaw == 0 ? local3d : RotateYaw(local3d, torch::tensor({static_cast<float>(yaw)}));
  result.joints2d = Globalize(ProjectOrthographic(rotated), start2).squeeze(0);
  return result;
}

DecodedSequence Retargeter::Retarget(const EncodedSequence& source, const EncodedSequence& target,
                                     const torch::Tensor& view, double yaw) const {
  return Decode(source.motion, target.body, view, target.placement, source.frames, yaw);
}

}  // namespace transmomo
