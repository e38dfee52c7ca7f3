// c10d / Gloo gradient averaging; see distributed.h.
#include "training/distributed.h"

#include <cstdlib>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace transmomo {
namespace {

std::optional<std::string> Env(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::string(v);
}

}  // namespace

absl::StatusOr<std::optional<DistributedConfig>> DistributedConfigFromEnvironment() {
  auto world = Env("WORLD_SIZE");
  if (!world) return std::optional<DistributedConfig>();
  DistributedConfig c;
  auto number = [](const char* name, const std::optional<std::string>& v,
                   int* out) -> absl::Status {
    if (!v || !absl::SimpleAtoi(*v, out)) {
      return absl::InvalidArgumentError(absl::StrCat(name, " must be set to an integer"));
    }
    return absl::OkStatus();
  };
  if (auto s = number("WORLD_SIZE", world, &c.world_size); !s.ok()) return s;
  if (auto s = number("RANK", Env("RANK"), &c.rank); !s.ok()) return s;
  if (auto s = number("MASTER_PORT", Env("MASTER_PORT"), &c.master_port); !s.ok()) return s;
  c.master_addr = Env("MASTER_ADDR").value_or("");
  if (c.master_addr.empty()) return absl::InvalidArgumentError("MASTER_ADDR must be set");
  if (c.world_size < 1 || c.rank < 0 || c.rank >= c.world_size) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RANK ", c.rank, " is outside 0..WORLD_SIZE-1 (WORLD_SIZE ", c.world_size, ")"));
  }
  if (c.master_port < 1 || c.master_port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("MASTER_PORT ", c.master_port, " is not a port"));
  }
  if (auto t = Env("TRANSMOMO_DIST_TIMEOUT_S")) {
    int seconds = 0;
    if (!absl::SimpleAtoi(*t, &seconds) || seconds <= 0) {
      return absl::InvalidArgumentError("TRANSMOMO_DIST_TIMEOUT_S must be a positive integer");
    }
    c.timeout = std::chrono::seconds(seconds);
  }
  return std::optional<DistributedConfig>(c);
}

absl::StatusOr<std::unique_ptr<GradientAverager>> GradientAverager::Connect(
    const DistributedConfig& config) {
  std::unique_ptr<GradientAverager> g(new GradientAverager());
  g->rank_ = config.rank;
  g->world_size_ = config.world_size;
  try {
    c10d::TCPStoreOptions opts;
    opts.port = static_cast<uint16_t>(config.master_port);
    opts.isServer = config.rank == 0;
    opts.numWorkers = config.world_size;
    opts.waitWorkers = true;
    opts.timeout = config.timeout;
    g->store_ = c10::make_intrusive<c10d::TCPStore>(config.master_addr, opts);
    auto options = c10d::ProcessGroupGloo::Options::create(config.timeout);
    options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(
        config.master_addr == "localhost" ? "127.0.0.1" : config.master_addr));
    options->threads = 1;
    g->group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(g->store_, config.rank,
                                                            config.world_size, options);
  } catch (const std::exception& e) {
    return absl::UnavailableError(absl::StrCat("rank ", config.rank,
                                               " could not join the group at ", config.master_addr,
                                               ":", config.master_port, ": ", e.what()));
  }
  return g;
}

GradientAverager::~GradientAverager() = default;

void GradientAverager::AverageGradients(const std::vector<torch::Tensor>& parameters) {
  if (world_size_ == 1) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> flat;
  for (const auto& p : parameters) {
    flat.push_back(p.grad().defined() ? p.grad().reshape({-1}) : torch::zeros({p.numel()}));
  }
  std::vector<torch::Tensor> buffer = {torch::cat(flat)};
  group_->allreduce(buffer)->wait();
  buffer[0].div_(world_size_);
  int64_t offset = 0;
  for (const auto& p : parameters) {
    auto part = buffer[0].narrow(0, offset, p.numel()).view(p.sizes());
    if (p.grad().defined()) {
      p.mutable_grad().copy_(part);
    } else {
      p.mutable_grad() = part.clone();
    }
    offset += p.numel();
  }
}

void GradientAverager::Broadcast(const std::vector<torch::Tensor>& tensors) {
  if (world_size_ == 1) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> flat;
  for (const auto& t : tensors) flat.push_back(t.reshape({-1}));
  std::vector<torch::Tensor> buffer = {torch::cat(flat)};
  group_->broadcast(buffer)->wait();
  int64_t offset = 0;
  for (const auto& t : tensors) {
    t.copy_(buffer[0].narrow(0, offset, t.numel()).view(t.sizes()));
    offset += t.numel();
  }
}

double GradientAverager::Checksum(const std::vector<torch::Tensor>& tensors) {
  double sum = 0;
  for (const auto& t : tensors) sum += t.abs().sum().item<double>();
  return sum;
}

}  // namespace transmomo
