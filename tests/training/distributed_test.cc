// Data-parallel training with c10d/Gloo: two ranks on loopback hold identical weights after
// every step, and match a single process trained on the combined batch.
#include "training/distributed.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "model/synthetic_motion.h"
#include "training/mocap_sampler.h"
#include "training/trainer.h"
#include "tests/training/synthetic_clips.h"

namespace transmomo {
namespace {

int FreePort() {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

TrainBatch Half(const TrainBatch& b, int rank, int64_t n) {
  return {b.x.narrow(0, rank * n, n), b.xs.narrow(0, rank * n, n), b.ys.narrow(0, rank * n, n),
          b.xv.narrow(0, rank * n, n)};
}

TEST(DistributedTest, TwoRanksMatchASingleProcessOnTheCombinedBatch) {
  torch::set_num_threads(1);
  MocapSampler sampler(testing::SyntheticClips({SyntheticStyle::kWalk, SyntheticStyle::kDance}, 80),
                       SamplerOptions{}, 7);
  const NormStats stats = sampler.ComputeStats(256);
  std::vector<TrainBatch> batches;
  for (int i = 0; i < 3; ++i) batches.push_back(sampler.Sample(8, i, stats));
  TrainOptions options;
  options.total_steps = 100;
  options.lr = 1e-3;
  options.dropout = false;  // dropout masks would differ between the two set-ups

  // Single process, batch 8.
  ModelBundle single = NewModel(3);
  single.stats = stats;
  {
    Trainer trainer(&single, options, 3);
    for (const auto& b : batches) trainer.Step(b);
  }

  // Two ranks, 4 samples each; the models are made before the threads (seeding is global).
  ModelBundle ranks[2] = {NewModel(3), NewModel(11)};  // rank 1 starts different: broadcast
  const int port = FreePort();
  double checksums[2][3] = {};
  std::string errors[2];
  auto run = [&](int rank) {
    DistributedConfig config;
    config.master_addr = "127.0.0.1";
    config.master_port = port;
    config.rank = rank;
    config.world_size = 2;
    config.timeout = std::chrono::seconds(60);
    auto group = GradientAverager::Connect(config);
    if (!group.ok()) {
      errors[rank] = group.status().ToString();
      return;
    }
    ModelBundle& model = ranks[rank];
    model.stats = stats;
    auto params = model.autoencoder->parameters();
    auto disc = model.discriminator->parameters();
    params.insert(params.end(), disc.begin(), disc.end());
    (*group)->Broadcast(params);
    Trainer trainer(&model, options, 3);
    trainer.set_gradient_hook(
        [&](const std::vector<torch::Tensor>& p) { (*group)->AverageGradients(p); });
    for (int s = 0; s < 3; ++s) {
      trainer.Step(Half(batches[s], rank, 4));
      checksums[rank][s] = GradientAverager::Checksum(params);
    }
  };
  std::thread t0(run, 0), t1(run, 1);
  t0.join();
  t1.join();
  ASSERT_EQ(errors[0], "");
  ASSERT_EQ(errors[1], "");
  for (int s = 0; s < 3; ++s) EXPECT_EQ(checksums[0][s], checksums[1][s]) << "step " << s;
  auto a = single.autoencoder->named_parameters(), b = ranks[0].autoencoder->named_parameters();
  for (const auto& item : a) {
    EXPECT_TRUE(torch::allclose(item.value(), b[item.key()], 1e-4, 1e-5)) << item.key();
  }
}

TEST(DistributedTest, EnvironmentIsValidated) {
  ::unsetenv("WORLD_SIZE");
  auto none = DistributedConfigFromEnvironment();
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  ::setenv("WORLD_SIZE", "2", 1);
  ::setenv("RANK", "2", 1);
  ::setenv("MASTER_ADDR", "127.0.0.1", 1);
  ::setenv("MASTER_PORT", "29555", 1);
  auto bad = DistributedConfigFromEnvironment();
  EXPECT_FALSE(bad.ok());
  ::setenv("RANK", "1", 1);
  auto good = DistributedConfigFromEnvironment();
  ASSERT_TRUE(good.ok()) << good.status();
  EXPECT_EQ((*good)->rank, 1);
  ::unsetenv("WORLD_SIZE");
  ::unsetenv("RANK");
}

TEST(DistributedTest, ADeadPeerMakesTheOtherRankFailNotHang) {
  DistributedConfig config;
  config.master_addr = "127.0.0.1";
  config.master_port = FreePort();
  config.rank = 0;
  config.world_size = 2;
  config.timeout = std::chrono::seconds(2);  // rank 1 never comes
  auto start = std::chrono::steady_clock::now();
  auto group = GradientAverager::Connect(config);
  EXPECT_FALSE(group.ok());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

}  // namespace
}  // namespace transmomo
