// An in-process transmomo server on 127.0.0.1 (a free port) for the service tests, with a
// random-weights model, plus client stubs on a loopback channel and short-hands for the calls
// the tests make again and again: a unary call with a deadline, a drained RenderView, creating
// an actor, every page of ListActors, and a profile as the store holds it.
#ifndef TRANSMOMO_TESTS_SERVER_TEST_SERVER_H_
#define TRANSMOMO_TESTS_SERVER_TEST_SERVER_H_

#include <grpcpp/grpcpp.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "server/api/server.h"
#include "server/types/actor_profile.h"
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

// The unary RPC `method` of `stub` (&v1::Retargeter::Stub::Encode, ...) with `request` and a
// deadline `seconds` from now; the answer lands in *response where one is given. (The types
// come from `method` alone, so that a nullptr response needs no cast.)
template <typename Request, typename Response>
grpc::Status Call(v1::Retargeter::Stub* stub,
                  grpc::Status (v1::Retargeter::Stub::*method)(grpc::ClientContext*, const Request&,
                                                               Response*),
                  const std::common_type_t<Request>& request,
                  std::common_type_t<Response>* response = nullptr, double seconds = 60) {
  grpc::ClientContext ctx;
  SetDeadline(&ctx, seconds);
  Response ignored;
  return (stub->*method)(&ctx, request, response != nullptr ? response : &ignored);
}

// Drains a RenderView stream started with `ctx`; returns its status and the frames read.
grpc::Status ReadAll(v1::Retargeter::Stub* stub, grpc::ClientContext* ctx,
                     const v1::RenderViewRequest& req, int* frames = nullptr);

// Every message of a RenderView with a deadline `seconds` from now, into *out where one is
// given; returns the stream's status.
grpc::Status RenderAll(v1::Retargeter::Stub* stub, const v1::RenderViewRequest& req,
                       std::vector<v1::RenderViewResponse>* out, double seconds = 60);

// CreateActor of `id` from `sequence`; the answer lands in *out where one is given.
grpc::Status CreateActor(v1::Retargeter::Stub* stub, const std::string& id,
                         const v1::KeypointSequence& sequence, bool overwrite = false,
                         v1::CreateActorResponse* out = nullptr);

// Every page of ListActors with `page_size`, following the page tokens to the end, each page
// asked for with `list` (or with Call on `stub`). A failed call fails the test (EXPECT) and
// ends the list.
using ListActorsCall =
    std::function<grpc::Status(const v1::ListActorsRequest&, v1::ListActorsResponse*)>;
std::vector<v1::ListActorsResponse> ListActorPages(const ListActorsCall& list, int page_size);
std::vector<v1::ListActorsResponse> ListActorPages(v1::Retargeter::Stub* stub, int page_size);

// A profile as the store holds it, made without the model and without limb lengths (as a
// server older than them stored it): zero codes of a 32-frame 640x480 clip at 30 fps.
server::ActorProfile StoredProfile(const std::string& id, const std::string& model_version);

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_TEST_SERVER_H_
