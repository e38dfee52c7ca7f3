// In-process test server; see test_server.h.
#include "tests/service/test_server.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace transmomo::testing {

server::ServerOptions TestServerOptions(const std::string& model_path) {
  // Quiet servers; TRANSMOMO_TEST_LOG=1 shows their logs.
  if (std::getenv("TRANSMOMO_TEST_LOG") == nullptr) spdlog::set_level(spdlog::level::warn);
  server::ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.model_path = model_path;
  o.store = "memory";
  o.warmup_iterations = 1;
  return o;
}

TestServer::TestServer(const server::ServerOptions& options) {
  auto s = server::TransmomoServer::Start(options);
  if (!s.ok()) {
    std::fprintf(stderr, "TestServer: %s\n", s.status().ToString().c_str());
    std::abort();
  }
  server_ = *std::move(s);
}

TestServer::~TestServer() { Stop(); }

void TestServer::Stop() {
  if (server_ != nullptr) server_->Shutdown(absl::Seconds(2));
}

std::string TestServer::address() const { return "127.0.0.1:" + std::to_string(server_->port()); }

std::shared_ptr<grpc::Channel> TestServer::channel(const grpc::ChannelArguments& args) {
  return grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args);
}

void SetDeadline(grpc::ClientContext* ctx, double seconds) {
  ctx->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
}

}  // namespace transmomo::testing
