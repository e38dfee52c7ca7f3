// An in-process transmomo server on 127.0.0.1 (a free port) for the service tests, with a
// random-weights model, plus client stubs on a loopback channel.
#ifndef TRANSMOMO_TESTS_SERVICE_TEST_SERVER_H_
#define TRANSMOMO_TESTS_SERVICE_TEST_SERVER_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "server/api/server.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::testing {

// Test defaults: memory store, 1 slot x 1 thread, 1 warm-up pass, limits as the server's;
// no authentication (every caller the tenant "") and plain text, as ServerOptions' own defaults.
server::ServerOptions TestServerOptions(const std::string& model_path);

class TestServer {
 public:
  explicit TestServer(const server::ServerOptions& options);
  ~TestServer();

  server::TransmomoServer& server() { return *server_; }
  std::shared_ptr<grpc::Channel> channel(const grpc::ChannelArguments& args = {});
  std::unique_ptr<v1::Retargeter::Stub> stub() { return v1::Retargeter::NewStub(channel()); }
  std::string address() const;
  void Stop();

 private:
  std::unique_ptr<server::TransmomoServer> server_;
};

// A ClientContext deadline `seconds` from now.
void SetDeadline(grpc::ClientContext* ctx, double seconds = 60);

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVICE_TEST_SERVER_H_
