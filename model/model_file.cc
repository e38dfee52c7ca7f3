// Saving and loading the model bundle; see model_file.h.
#include "model/model_file.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

constexpr char kAePrefix[] = "autoencoder.";
constexpr char kDiscPrefix[] = "discriminator.";

std::string ShapeString(const torch::Tensor& t) {
  return absl::StrCat("[", absl::StrJoin(t.sizes().vec(), ", "), "]");
}

// Copies tensors named prefix + parameter name into the module; collects problems.
void LoadInto(torch::nn::Module& module, const std::string& prefix, const TensorFile& file,
              std::vector<std::string>* problems) {
  torch::NoGradGuard no_grad;
  for (auto& item : module.named_parameters(/*recurse=*/true)) {
    const std::string name = prefix + item.key();
    auto it = file.tensors.find(name);
    if (it == file.tensors.end()) {
      problems->push_back(absl::StrCat("missing tensor '", name, "' ", ShapeString(item.value())));
      continue;
    }
    if (it->second.sizes() != item.value().sizes()) {
      problems->push_back(absl::StrCat("tensor '", name, "' has shape ", ShapeString(it->second),
                                       ", expected ", ShapeString(item.value())));
      continue;
    }
    if (it->second.scalar_type() != torch::kFloat32) {
      problems->push_back(absl::StrCat("tensor '", name, "' is not float32"));
      continue;
    }
    item.value().copy_(it->second);
  }
}

bool HasPrefix(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

std::string ModelBundle::version() const {
  auto it = metadata.find("model_version");
  return it == metadata.end() ? "unversioned" : it->second;
}

ModelBundle NewModel(uint64_t seed) {
  torch::manual_seed(seed);
  ModelBundle m;
  InitKaiming(*m.autoencoder);
  InitGaussian(*m.discriminator, 0.02);
  return m;
}

void AddModelToFile(const ModelBundle& model, TensorFile* file) {
  for (const auto& item : model.autoencoder->named_parameters(true)) {
    file->tensors[kAePrefix + item.key()] = item.value().detach().clone();
  }
  if (model.has_discriminator) {
    for (const auto& item : model.discriminator->named_parameters(true)) {
      file->tensors[kDiscPrefix + item.key()] = item.value().detach().clone();
    }
  }
  file->tensors["norm.mean"] = model.stats.mean.to(torch::kFloat32).contiguous();
  file->tensors["norm.std"] = model.stats.std.to(torch::kFloat32).contiguous();
  for (const auto& [k, v] : model.metadata) file->metadata[k] = v;
  file->metadata["format"] = kModelFormat;
}

absl::StatusOr<ModelBundle> ModelFromFile(const TensorFile& file) {
  auto fmt = file.metadata.find("format");
  if (fmt == file.metadata.end() || fmt->second != kModelFormat) {
    return absl::InvalidArgumentError(absl::StrCat(
        "not a transmomo model: metadata 'format' is '",
        fmt == file.metadata.end() ? std::string("(absent)") : fmt->second, "', expected '",
        kModelFormat, "'"));
  }
  ModelBundle m;
  std::vector<std::string> problems;
  LoadInto(*m.autoencoder, kAePrefix, file, &problems);
  bool any_disc = false;
  for (const auto& [name, t] : file.tensors) any_disc |= HasPrefix(name, kDiscPrefix);
  m.has_discriminator = any_disc;
  if (any_disc) LoadInto(*m.discriminator, kDiscPrefix, file, &problems);
  // Unexpected tensors of the model's own namespaces are errors too (a different architecture).
  auto ae_params = m.autoencoder->named_parameters(true);
  auto disc_params = m.discriminator->named_parameters(true);
  for (const auto& [name, t] : file.tensors) {
    if (HasPrefix(name, kAePrefix) && !ae_params.contains(name.substr(sizeof(kAePrefix) - 1))) {
      problems.push_back(absl::StrCat("unexpected tensor '", name, "'"));
    }
    if (HasPrefix(name, kDiscPrefix) &&
        !disc_params.contains(name.substr(sizeof(kDiscPrefix) - 1))) {
      problems.push_back(absl::StrCat("unexpected tensor '", name, "'"));
    }
  }
  for (const char* name : {"norm.mean", "norm.std"}) {
    auto it = file.tensors.find(name);
    if (it == file.tensors.end()) {
      problems.push_back(absl::StrCat("missing tensor '", name, "' [15, 2]"));
    } else if (it->second.sizes() != torch::IntArrayRef({kNumJoints, 2})) {
      problems.push_back(absl::StrCat("tensor '", name, "' has shape ", ShapeString(it->second),
                                      ", expected [15, 2]"));
    }
  }
  if (!problems.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("model file does not match this build's network: ",
                     absl::StrJoin(problems, "; ")));
  }
  m.stats.mean = file.tensors.at("norm.mean").to(torch::kFloat32);
  m.stats.std = file.tensors.at("norm.std").to(torch::kFloat32);
  if (!(m.stats.std > 0).all().item<bool>() || !torch::isfinite(m.stats.mean).all().item<bool>()) {
    return absl::InvalidArgumentError("model file: norm.std must be positive and norm.mean finite");
  }
  for (const auto& [k, v] : file.metadata) {
    if (k != "format") m.metadata[k] = v;
  }
  return m;
}

absl::Status SaveModel(const std::string& path, const ModelBundle& model) {
  TensorFile file;
  AddModelToFile(model, &file);
  return WriteSafetensors(path, file);
}

absl::StatusOr<ModelBundle> LoadModel(const std::string& path) {
  auto file = ReadSafetensors(path);
  if (!file.ok()) return file.status();
  auto model = ModelFromFile(*file);
  if (!model.ok()) {
    return absl::Status(model.status().code(), absl::StrCat(path, ": ", model.status().message()));
  }
  return model;
}

}  // namespace transmomo
