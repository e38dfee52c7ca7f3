// In-process test server; see test_server.h.
#include "tests/server/test_server.h"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <utility>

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

grpc::Status ReadAll(v1::Retargeter::Stub* stub, grpc::ClientContext* ctx,
                     const v1::RenderViewRequest& req, int* frames) {
  auto reader = stub->RenderView(ctx, req);
  v1::RenderViewResponse msg;
  int n = 0;
  while (reader->Read(&msg)) ++n;
  if (frames != nullptr) *frames = n;
  return reader->Finish();
}

grpc::Status RenderAll(v1::Retargeter::Stub* stub, const v1::RenderViewRequest& req,
                       std::vector<v1::RenderViewResponse>* out, double seconds) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx, seconds);
  auto reader = stub->RenderView(&ctx, req);
  v1::RenderViewResponse msg;
  while (reader->Read(&msg)) {
    if (out != nullptr) out->push_back(msg);
  }
  return reader->Finish();
}

grpc::Status CreateActor(v1::Retargeter::Stub* stub, const std::string& id,
                         const v1::KeypointSequence& sequence, bool overwrite,
                         v1::CreateActorResponse* out) {
  v1::CreateActorRequest req;
  req.set_actor_id(id);
  *req.mutable_sequence() = sequence;
  req.set_overwrite(overwrite);
  return Call(stub, &v1::Retargeter::Stub::CreateActor, req, out);
}

std::vector<v1::ListActorsResponse> ListActorPages(v1::Retargeter::Stub* stub, int page_size) {
  return ListActorPages(
      [stub](const v1::ListActorsRequest& req, v1::ListActorsResponse* resp) {
        return Call(stub, &v1::Retargeter::Stub::ListActors, req, resp);
      },
      page_size);
}

std::vector<v1::ListActorsResponse> ListActorPages(const ListActorsCall& list, int page_size) {
  std::vector<v1::ListActorsResponse> pages;
  std::string token;
  do {
    v1::ListActorsRequest req;
    req.set_page_size(page_size);
    req.set_page_token(token);
    v1::ListActorsResponse resp;
    const grpc::Status s = list(req, &resp);
    EXPECT_TRUE(s.ok()) << "ListActors: " << s.error_message();
    if (!s.ok()) break;
    token = resp.next_page_token();
    pages.push_back(std::move(resp));
  } while (!token.empty());
  return pages;
}

server::ActorProfile StoredProfile(const std::string& id, const std::string& model_version) {
  server::ActorProfile p;
  p.id = id;
  p.codes.body.assign(256, 0.f);
  p.codes.view.assign(8, 0.f);
  p.codes.placement = {300, 320, 300};
  p.codes.width = 640, p.codes.height = 480, p.codes.fps = 30, p.frames = 32;
  p.model_version = model_version;
  return p;
}

}  // namespace transmomo::testing
