// The training step; see trainer.h.
#include "training/trainer.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "absl/strings/str_cat.h"
#include "model/learning_space.h"
#include "model/perturbation.h"
#include "model/skeleton.h"
#include "training/losses.h"

namespace transmomo {
namespace {

constexpr char kOptAe[] = "optimizer.autoencoder.";
constexpr char kOptDisc[] = "optimizer.discriminator.";

torch::optim::AdamOptions MakeAdamOptions(const TrainOptions& o) {
  return torch::optim::AdamOptions(o.lr).betas({0.5, 0.999}).weight_decay(o.weight_decay);
}

void SaveAdam(torch::optim::Adam& opt, const torch::nn::Module& module, const std::string& prefix,
              TensorFile* file) {
  for (const auto& item : module.named_parameters(true)) {
    auto key = c10::guts::to_string(item.value().unsafeGetTensorImpl());
    auto it = opt.state().find(key);
    if (it == opt.state().end()) continue;
    auto& s = static_cast<torch::optim::AdamParamState&>(*it->second);
    file->tensors[prefix + item.key() + ".exp_avg"] = s.exp_avg().clone();
    file->tensors[prefix + item.key() + ".exp_avg_sq"] = s.exp_avg_sq().clone();
    file->tensors[prefix + item.key() + ".step"] = torch::tensor({s.step()}, torch::kInt64);
  }
}

absl::Status LoadAdam(torch::optim::Adam& opt, const torch::nn::Module& module,
                      const std::string& prefix, const TensorFile& file) {
  opt.state().clear();
  for (const auto& item : module.named_parameters(true)) {
    auto a = file.tensors.find(prefix + item.key() + ".exp_avg");
    auto b = file.tensors.find(prefix + item.key() + ".exp_avg_sq");
    auto s = file.tensors.find(prefix + item.key() + ".step");
    if (a == file.tensors.end() && b == file.tensors.end() && s == file.tensors.end()) continue;
    if (a == file.tensors.end() || b == file.tensors.end() || s == file.tensors.end() ||
        a->second.sizes() != item.value().sizes() || b->second.sizes() != item.value().sizes()) {
      return absl::DataLossError(
          absl::StrCat("checkpoint: optimizer state of '", item.key(), "' is incomplete"));
    }
    auto state = std::make_unique<torch::optim::AdamParamState>();
    state->step(s->second.item<int64_t>());
    state->exp_avg(a->second.clone());
    state->exp_avg_sq(b->second.clone());
    opt.state()[c10::guts::to_string(item.value().unsafeGetTensorImpl())] = std::move(state);
  }
  return absl::OkStatus();
}

}  // namespace

void CopyParameters(const torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  auto src = from.named_parameters(true);
  for (auto& item : to.named_parameters(true)) item.value().copy_(src[item.key()]);
}

struct Trainer::Forward {
  LossValues values;
  torch::Tensor total;
  torch::Tensor fakes;  // rotated reconstructions R_k(D(m, b, v)) [B*K, 30, T], for D
  torch::Tensor reals;  // x, the real windows [B, 30, T]
};

namespace {

// The decoder's one batched pass over every (motion, body, view) mix a step scores: self
// (x, x'), cross (x' from x's motion, x from x''s), cross-motion and cross-view rows when on.
// Returns the decoded 3D [rows, 45, T] and its learning-space projection split per mix.
std::pair<torch::Tensor, std::vector<torch::Tensor>> DecodePairs(
    AutoEncoderImpl& ae, bool use_cross, bool cms, bool cvw, int64_t b, int64_t p,
    const std::vector<torch::Tensor>& motions, const std::vector<torch::Tensor>& bodies,
    const std::vector<torch::Tensor>& views,
    const std::function<torch::Tensor(const torch::Tensor&)>& paired) {
  const auto &m = motions[0], &ms = motions[1], &bd = bodies[0], &bs = bodies[1];
  const auto &v = views[0], &vs = views[1];
  std::vector<torch::Tensor> dm{m, ms}, db{bd, bs}, dv{v, vs};
  std::vector<int64_t> rows{b, b};
  if (use_cross) {
    dm.insert(dm.end(), {m, ms});
    db.insert(db.end(), {bs, bd});
    dv.insert(dv.end(), {vs, v});
    rows.insert(rows.end(), {b, b});
  }
  if (cms) {
    dm.push_back(paired(m));
    db.push_back(bodies[2]);
    dv.push_back(paired(v));
    rows.push_back(p);
  }
  if (cvw) {
    dm.push_back(paired(m));
    db.push_back(paired(bd));
    dv.push_back(views[2]);
    rows.push_back(p);
  }
  auto decoded = ae.decoder->forward(torch::cat(dm, 0), torch::cat(db, 0), torch::cat(dv, 0));
  auto projected = p == b || p == 0 ? ProjectLearning(decoded).split(b, 0)
                                    : ProjectLearning(decoded).split_with_sizes(rows, 0);
  return {decoded, projected};
}

// The rotation terms: the 3D reconstructions of x and x' (the first 2B decoded rows) turned by
// `yaws` (K views each) and re-encoded, their motion and body codes held to the unturned ones,
// the turned views' triplet, and the generator's adversarial term; *fakes gets the turned
// reconstructions of x, [B*K, 30, T], for the discriminator.
template <typename Add>
void AddRotationLosses(AutoEncoderImpl& ae, ModelBundle& model, const TrainOptions& o,
                       const torch::Tensor& decoded, const torch::Tensor& yaws, int64_t b,
                       const torch::Tensor& m, const torch::Tensor& ms, const torch::Tensor& bd,
                       const torch::Tensor& bs, const torch::Tensor& view_seq_x, const Add& add,
                       torch::Tensor* fakes) {
  const auto& w = o.weights;
  const int64_t k = yaws.size(0);
  auto recon3d = decoded.split_with_sizes({2 * b, decoded.size(0) - 2 * b}, 0)[0];
  auto rotated = RotateAndProject(recon3d, yaws, model.stats);  // [2BK, 30, T]
  const int64_t bk = b * k;
  auto rot_motion = ae.motion_encoder->forward(rotated).split(bk, 0);
  auto rot_body = ae.body_encoder->forward(rotated).split(bk, 0);
  auto rep = [k](const torch::Tensor& t) { return t.repeat_interleave(k, 0); };
  add("inv_motion_rot", w.inv_motion_rot,
      0.5 * L1(rot_motion[0], rep(m)) + 0.5 * L1(rot_motion[1], rep(ms)));
  add("inv_body_rot", w.inv_body_rot,
      0.5 * L1(rot_body[0], rep(bd)) + 0.5 * L1(rot_body[1], rep(bs)));
  *fakes = rotated.split(bk, 0)[0];
  if (o.use_triplet) {
    auto rot_view_seq = ae.view_encoder->ForwardSequence(*fakes);
    add("triplet_view", w.triplet_view, TemporalTripletLoss(rep(view_seq_x), rot_view_seq));
  }
  if (o.use_adversarial) add("gan", w.gan, LsganGenerator(model.discriminator->forward(*fakes)));
}

}  // namespace

Trainer::Trainer(ModelBundle* model, const TrainOptions& options, uint64_t seed)
    : model_(model), options_(options), generator_(at::make_generator<at::CPUGeneratorImpl>(seed)) {
  if (options_.lr_step <= 0) options_.lr_step = std::max<int64_t>(1, options_.total_steps / 10);
  ae_opt_ = std::make_unique<torch::optim::Adam>(model_->autoencoder->parameters(),
                                                 MakeAdamOptions(options_));
  disc_opt_ = std::make_unique<torch::optim::Adam>(model_->discriminator->parameters(),
                                                   MakeAdamOptions(options_));
}

double Trainer::learning_rate() const {
  return options_.lr * std::pow(options_.lr_gamma, static_cast<double>(step_ / options_.lr_step));
}

void Trainer::UpdateLearningRate() {
  const double lr = learning_rate();
  for (auto* opt : {ae_opt_.get(), disc_opt_.get()}) {
    for (auto& group : opt->param_groups()) group.options().set_lr(lr);
  }
}

Trainer::Forward Trainer::RunForward(const TrainBatch& batch, const torch::Tensor& yaws) {
  auto& ae = *model_->autoencoder;
  const auto& w = options_.weights;
  const int64_t b = batch.x.size(0);
  // Rows [0, p) carry mocap pairs (ys, and xv when defined); the rest are 2D-only (batch_mix.h).
  const int64_t p = batch.ys.defined() ? batch.ys.size(0) : 0;
  TORCH_CHECK(p <= b, "TrainBatch: ys has ", p, " rows, x only ", b);
  TORCH_CHECK(!batch.xv.defined() || batch.xv.size(0) == p,
              "TrainBatch: xv must have as many rows as ys (", p, "), has ", batch.xv.size(0));
  const bool cms = options_.use_cross_motion && p > 0;
  const bool cvw = options_.use_cross_view && p > 0 && batch.xv.defined();
  Forward f;
  auto add = [&](const std::string& name, double weight, const torch::Tensor& loss) {
    f.values[name] = loss.item<double>();
    f.total = f.total.defined() ? f.total + weight * loss : weight * loss;
  };
  // The mocap rows; all of them (the tensor itself, so that a mocap-only batch runs exactly the
  // graph it always did) when every row is paired.
  auto paired = [p, b](const torch::Tensor& t) { return p == b ? t : t.narrow(0, 0, p); };

  // Encoders, batched: x and x' (and y' for the body code).
  auto pair = torch::cat({batch.x, batch.xs}, 0);
  auto motion = ae.motion_encoder->forward(cvw ? torch::cat({pair, batch.xv}, 0) : pair);
  auto body_seq = ae.body_encoder->ForwardSequence(cms ? torch::cat({pair, batch.ys}, 0) : pair);
  auto body = ae.body_encoder->Pool(body_seq);
  auto view_seq = ae.view_encoder->ForwardSequence(cvw ? torch::cat({pair, batch.ys}, 0) : pair);
  auto view = ae.view_encoder->Pool(view_seq);
  // split (not narrow): one concatenation in the backward pass instead of a zero-filled
  // full-size gradient per slice. Chunks of b rows: x, x', then the p paired rows.
  auto motions = motion.split(b, 0), bodies = body.split(b, 0), views = view.split(b, 0);
  auto body_seqs = body_seq.split(b, 0), view_seqs = view_seq.split(b, 0);
  auto m = motions[0], ms = motions[1];
  auto bd = bodies[0], bs = bodies[1];
  auto v = views[0], vs = views[1];

  // Decoder, batched: self (x, x'), cross (x' from x's motion, x from x''s motion), cross-motion.
  auto [decoded, projected] =
      DecodePairs(ae, options_.use_cross, cms, cvw, b, p, motions, bodies, views, paired);
  auto part = [&](int i) { return projected[i]; };
  add("recon", w.recon, 0.5 * L1(part(0), batch.x) + 0.5 * L1(part(1), batch.xs));
  int next = 2;
  if (options_.use_cross) {
    add("cross", w.cross, 0.5 * L1(part(2), batch.xs) + 0.5 * L1(part(3), batch.x));
    next = 4;
  }
  if (!model_->autoencoder->is_training()) {
    // Reconstruction error of x in body heights (stats-independent, so comparable across
    // models): mean distance of the 14 hip-relative joints, the velocity row left out.
    auto d = (Destandardize2d(part(0), model_->stats) - Destandardize2d(batch.x, model_->stats))
                 .narrow(2, 0, kNumJoints - 1);
    f.values["recon_error_bh"] = d.norm(2, -1).mean().item<double>();
  }
  if (cms && !model_->autoencoder->is_training() && options_.use_cross) {
    // The cross-motion diagnostic, in the benchmark's unit (MSE in body heights, hip-aligned: the
    // localized joints are hip-relative, the hip itself counts with zero error): the retarget
    // of x's motion onto x''s body with a same-motion target (x') and a different-motion one (y').
    auto xs_truth = Destandardize2d(paired(batch.xs), model_->stats);
    auto mse = [&](const torch::Tensor& pred) {
      auto d = (Destandardize2d(pred, model_->stats) - xs_truth).narrow(2, 0, kNumJoints - 1);
      return d.pow(2).sum().item<double>() / (static_cast<double>(d.numel()) * 15.0 / 14.0);
    };
    f.values["retarget_mse_same_motion"] = mse(paired(part(2)));
    f.values["retarget_mse_different_motion"] = mse(part(next));
  }
  if (cms) {
    add("cross_motion", w.cross_motion, L1(part(next), paired(batch.xs)));
    add("cross_motion_inv", w.cross_motion_inv, L1(bodies[2], paired(bs)));
    ++next;
  }
  if (cvw) {
    add("cross_view", w.cross_view, L1(part(next), batch.xv));
    add("inv_motion_view", w.inv_motion_view, L1(motions[2], paired(m)));
    ++next;
  }
  add("inv_view_ls", w.inv_view_ls, L1(v, vs));
  add("inv_motion_ls", w.inv_motion_ls, L1(m, ms));
  if (options_.use_triplet) {
    add("triplet_body", w.triplet_body, TemporalTripletLoss(body_seqs[0], body_seqs[1]));
  }

  // Rotations of the 3D reconstructions of x and x' (K views each), re-encoded.
  AddRotationLosses(ae, *model_, options_, decoded, yaws, b, m, ms, bd, bs, view_seqs[0], add,
                    &f.fakes);
  // The real windows once, not repeated K times like the fakes: the mean of K identical copies
  // is the mean of one, in value and in gradient.
  if (options_.use_adversarial) f.reals = batch.x;
  f.values["total"] = f.total.item<double>();
  return f;
}

LossValues Trainer::Step(const TrainBatch& batch) {
  UpdateLearningRate();
  model_->autoencoder->train();
  model_->discriminator->train();
  model_->autoencoder->decoder->SetDropout(options_.dropout ? 0.2 : 0.0);
  const double kPi = std::acos(-1.0);
  const double unit = kPi / (options_.num_views + 1);
  auto eps = torch::randn({1}, generator_) * unit;
  auto yaws = torch::arange(1, options_.num_views + 1, torch::kFloat32) * unit + eps;

  // Auto-encoder update. The discriminator's weights are frozen meanwhile, so the backward pass
  // computes no gradients for them (they would be discarded).
  ae_opt_->zero_grad();
  for (auto& p : model_->discriminator->parameters()) p.requires_grad_(false);
  Forward f = RunForward(batch, yaws);
  f.total.backward();
  for (auto& p : model_->discriminator->parameters()) p.requires_grad_(true);
  if (gradient_hook_) gradient_hook_(model_->autoencoder->parameters());
  ae_opt_->step();

  // Discriminator update on the same (detached) rotated reconstructions.
  if (options_.use_adversarial) {
    disc_opt_->zero_grad();
    auto& disc = *model_->discriminator;
    auto loss = options_.weights.gan *
                LsganDiscriminator(disc.forward(f.fakes.detach()), disc.forward(f.reals));
    loss.backward();
    if (gradient_hook_) gradient_hook_(model_->discriminator->parameters());
    disc_opt_->step();
    f.values["disc"] = loss.item<double>();
  }
  ++step_;
  return f.values;
}

LossValues Trainer::Evaluate(const TrainBatch& batch) {
  torch::NoGradGuard no_grad;
  model_->autoencoder->eval();
  model_->discriminator->eval();
  const double unit = std::acos(-1.0) / (options_.num_views + 1);
  auto yaws = torch::arange(1, options_.num_views + 1, torch::kFloat32) * unit;
  Forward f = RunForward(batch, yaws);
  model_->autoencoder->train();
  model_->discriminator->train();
  return f.values;
}

absl::Status Trainer::SaveCheckpoint(const std::string& path) const {
  TensorFile file;
  ModelBundle copy = *model_;
  copy.metadata["steps"] = std::to_string(step_);
  AddModelToFile(copy, &file);
  SaveAdam(*ae_opt_, *model_->autoencoder, kOptAe, &file);
  SaveAdam(*disc_opt_, *model_->discriminator, kOptDisc, &file);
  file.tensors["trainer.generator"] = generator_.get_state();
  file.tensors["trainer.global_generator"] = at::detail::getDefaultCPUGenerator().get_state();
  file.tensors["trainer.step"] = torch::tensor({step_}, torch::kInt64);
  return WriteSafetensors(path, file);
}

absl::Status Trainer::LoadCheckpoint(const std::string& path) {
  auto file = ReadSafetensors(path);
  if (!file.ok()) return file.status();
  auto loaded = ModelFromFile(*file);
  if (!loaded.ok()) return loaded.status();
  if (!loaded->has_discriminator) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": checkpoint has no discriminator"));
  }
  CopyParameters(*loaded->autoencoder, *model_->autoencoder);
  CopyParameters(*loaded->discriminator, *model_->discriminator);
  model_->stats = loaded->stats;
  model_->metadata = loaded->metadata;
  if (auto s = LoadAdam(*ae_opt_, *model_->autoencoder, kOptAe, *file); !s.ok()) return s;
  if (auto s = LoadAdam(*disc_opt_, *model_->discriminator, kOptDisc, *file); !s.ok()) return s;
  for (const char* name : {"trainer.generator", "trainer.global_generator", "trainer.step"}) {
    if (!file->tensors.count(name)) {
      return absl::DataLossError(absl::StrCat(path, ": not a training checkpoint (no ", name, ")"));
    }
  }
  generator_.set_state(file->tensors.at("trainer.generator"));
  at::Generator global = at::detail::getDefaultCPUGenerator();  // shares the default's state
  global.set_state(file->tensors.at("trainer.global_generator"));
  step_ = file->tensors.at("trainer.step").item<int64_t>();
  return absl::OkStatus();
}

}  // namespace transmomo
