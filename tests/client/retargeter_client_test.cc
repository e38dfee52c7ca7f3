// The client library (client/lib/retargeter_client.h) against an in-process server with a
// random-weights model: every RPC answers with the server's result or its status (code and
// message), ListAllActors walks every page, RenderView hands each frame to the sink in order
// and a sink's error cancels the stream, RESOURCE_EXHAUSTED is retried within the deadline, and
// Connect refuses options that cannot make a channel.
#include "client/lib/retargeter_client.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/engine/slot_pool.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"
#include "tests/server/wait_for.h"

namespace transmomo::testing {
namespace {

using client::ClientOptions;
using client::RetargeterClient;

class RetargeterClientTest : public SharedServerTest {
 protected:
  static RetargeterClient Client() {
    ClientOptions options;
    options.server = server_->address();
    options.deadline = absl::Seconds(60);
    auto client = RetargeterClient::Connect(options);
    EXPECT_TRUE(client.ok()) << client.status();
    return *std::move(client);
  }

  static v1::CreateActorRequest Create(const std::string& id) {
    v1::CreateActorRequest req;
    req.set_actor_id(id);
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 30);
    return req;
  }
};

TEST_F(RetargeterClientTest, CallsAnswerWithTheServersResultsAndStatuses) {
  const RetargeterClient client = Client();
  auto health = client.Health();
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, grpc::health::v1::HealthCheckResponse::SERVING);

  v1::EncodeRequest encode;
  *encode.mutable_sequence() = MakeSequence(Figure::kDancer, 40);
  auto codes = client.Encode(encode);
  ASSERT_TRUE(codes.ok()) << codes.status();
  EXPECT_EQ(codes->codes().motion().frames(), 40);

  v1::DecodeRequest decode;
  *decode.mutable_codes() = codes->codes();
  auto decoded = client.Decode(decode);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  EXPECT_EQ(decoded->joints2d().frames(), 40);

  ASSERT_TRUE(client.CreateActor(Create("client-walker")).ok());
  v1::RetargetRequest retarget;
  *retarget.mutable_source() = MakeSequence(Figure::kDancer, 40);
  retarget.set_actor_id("client-walker");
  auto result = client.Retarget(retarget);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->joints2d().frames(), 40);
  auto got = client.GetActor("client-walker");
  ASSERT_TRUE(got.ok()) << got.status();
  EXPECT_EQ(got->profile().actor_id(), "client-walker");

  // The server's refusals come back with their code and message.
  auto again = client.CreateActor(Create("client-walker"));
  EXPECT_EQ(again.status().code(), absl::StatusCode::kAlreadyExists) << again.status();
  ASSERT_TRUE(client.DeleteActor("client-walker").ok());
  auto gone = client.GetActor("client-walker");
  EXPECT_EQ(gone.status().code(), absl::StatusCode::kNotFound) << gone.status();
  EXPECT_TRUE(absl::StrContains(gone.status().message(), "client-walker")) << gone.status();
  retarget.set_actor_id("client-walker");
  EXPECT_EQ(client.Retarget(retarget).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(RetargeterClientTest, ListAllActorsWalksEveryPage) {
  const RetargeterClient client = Client();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(client.CreateActor(Create(absl::StrCat("page-actor-", i))).ok());
  }
  v1::ListActorsRequest first;
  first.set_page_size(2);
  auto page = client.ListActors(first);
  ASSERT_TRUE(page.ok()) << page.status();
  EXPECT_EQ(page->actors_size(), 2);
  EXPECT_FALSE(page->next_page_token().empty());

  auto all = client.ListAllActors(/*page_size=*/2);
  ASSERT_TRUE(all.ok()) << all.status();
  std::vector<std::string> ids;
  for (const v1::ActorProfile& p : *all) {
    if (absl::StartsWith(p.actor_id(), "page-actor-")) ids.push_back(p.actor_id());
  }
  EXPECT_EQ(ids.size(), 5u);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(client.DeleteActor(absl::StrCat("page-actor-", i)).ok());
}

TEST_F(RetargeterClientTest, RenderViewStreamsFramesInOrderAndASinkErrorCancels) {
  const RetargeterClient client = Client();
  v1::RenderViewRequest req;
  *req.mutable_sequence() = MakeSequence(Figure::kDancer, 6);
  req.set_width(64);
  req.set_height(64);
  std::vector<int> indices;
  const absl::Status streamed =
      client.RenderView(req, absl::ZeroDuration(), [&](const v1::RenderViewResponse& frame) {
        indices.push_back(frame.frame_index());
        EXPECT_FALSE(frame.png().empty());
        return absl::OkStatus();
      });
  ASSERT_TRUE(streamed.ok()) << streamed;
  EXPECT_EQ(indices, (std::vector<int>{0, 1, 2, 3, 4, 5}));

  int seen = 0;
  const absl::Status stopped =
      client.RenderView(req, absl::ZeroDuration(), [&](const v1::RenderViewResponse&) {
        ++seen;
        return absl::DataLossError("disk full");
      });
  EXPECT_EQ(stopped.code(), absl::StatusCode::kDataLoss) << stopped;
  EXPECT_EQ(seen, 1);

  // A server-side refusal arrives as the stream's status.
  req.set_width(-1);
  const absl::Status refused = client.RenderView(
      req, absl::ZeroDuration(), [](const v1::RenderViewResponse&) { return absl::OkStatus(); });
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << refused;
}

// The options' deadline bounds each call: with the server's one slot held, a call with a
// 200 ms deadline ends DEADLINE_EXCEEDED after about that long.
TEST_F(RetargeterClientTest, TheOptionsDeadlineBoundsEachCall) {
  ClientOptions options;
  options.server = server_->address();
  options.deadline = absl::Milliseconds(200);
  auto client = RetargeterClient::Connect(options);
  ASSERT_TRUE(client.ok()) << client.status();
  v1::EncodeRequest encode;
  *encode.mutable_sequence() = MakeSequence(Figure::kDancer, 40);
  auto lease = server_->server().engine().HoldSlotForTesting();
  const absl::Time start = absl::Now();
  EXPECT_EQ(client->Encode(encode).status().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_GE(absl::Now() - start, absl::Milliseconds(150));
  EXPECT_LT(absl::Now() - start, absl::Seconds(5));
}

// A server too busy to admit a call (its one slot held, no room to wait) answers
// RESOURCE_EXHAUSTED; the client's retry policy tries again with backoff within the deadline,
// and the call is served once the slot frees, where a bare stub fails at once.
TEST(RetargeterClientRetryTest, ResourceExhaustedIsRetriedWithinTheDeadline) {
  const std::string model = MakeTestModelFile();
  server::ServerOptions options = TestServerOptions(model);
  options.engine.slots = 1;
  options.engine.max_queued_calls = 0;
  TestServer busy(options);
  auto lease = busy.server().engine().HoldSlotForTesting();
  v1::EncodeRequest encode;
  *encode.mutable_sequence() = MakeSequence(Figure::kDancer, 40);
  {
    grpc::ClientContext ctx;
    SetDeadline(&ctx, 30);
    v1::EncodeResponse resp;
    EXPECT_EQ(busy.stub()->Encode(&ctx, encode, &resp).error_code(), grpc::RESOURCE_EXHAUSTED);
  }
  ClientOptions client_options;
  client_options.server = busy.address();
  client_options.deadline = absl::Seconds(30);
  auto client = RetargeterClient::Connect(client_options);
  ASSERT_TRUE(client.ok()) << client.status();
  std::thread release([&] {
    absl::SleepFor(absl::Milliseconds(30));
    lease.reset();
  });
  auto codes = client->Encode(encode);
  release.join();
  ASSERT_TRUE(codes.ok()) << codes.status();
  EXPECT_EQ(codes->codes().motion().frames(), 40);
}

// The OK Encode calls `server` has answered, from its metrics.
int EncodesServed(TestServer& server) {
  const std::string text = server.server().metrics()->TextExposition();
  const std::string series = "transmomo_rpc_total{code=\"OK\",method=\"Encode\"} ";
  const size_t at = text.find(series);
  return at == std::string::npos ? 0 : std::atoi(text.c_str() + at + series.size());
}

// Two replicas; one begins its shutdown with a lame-duck period. Once it answers NOT_SERVING,
// the client's health watch takes it out of the rotation: every call goes to the other one,
// although the first still serves (so no call can meet its gRPC Shutdown unanswered).
TEST(RetargeterClientDrainTest, AReplicaInItsLameDuckPeriodGetsNoNewCalls) {
  const std::string model = MakeTestModelFile();
  server::ServerOptions options = TestServerOptions(model);
  options.metrics_listen = "127.0.0.1:0";
  TestServer leaving(options);
  TestServer staying(options);
  ClientOptions client_options;
  client_options.server = absl::StrCat(leaving.address(), ",", staying.address());
  client_options.deadline = absl::Seconds(30);
  auto client = RetargeterClient::Connect(client_options);
  ASSERT_TRUE(client.ok()) << client.status();
  v1::EncodeRequest encode;
  *encode.mutable_sequence() = MakeSequence(Figure::kDancer, 16);
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(client->Encode(encode).ok());
  ASSERT_GT(EncodesServed(leaving), 0);
  ASSERT_GT(EncodesServed(staying), 0);

  std::thread shutdown([&] { leaving.server().Shutdown(absl::Seconds(5), absl::Seconds(4)); });
  auto health = grpc::health::v1::Health::NewStub(leaving.channel());
  ASSERT_TRUE(WaitFor(
      [&] {
        grpc::ClientContext ctx;
        SetDeadline(&ctx, 5);
        grpc::health::v1::HealthCheckRequest req;
        req.set_service(server::kServiceName);
        grpc::health::v1::HealthCheckResponse resp;
        return health->Check(&ctx, req, &resp).ok() &&
               resp.status() == grpc::health::v1::HealthCheckResponse::NOT_SERVING;
      },
      absl::Seconds(10)));
  absl::SleepFor(absl::Milliseconds(500));  // the watch stream's update reaches the client
  const int before = EncodesServed(leaving);
  const int staying_before = EncodesServed(staying);
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(client->Encode(encode).ok());
  EXPECT_EQ(EncodesServed(leaving), before);
  EXPECT_EQ(EncodesServed(staying), staying_before + 20);
  shutdown.join();
}

TEST(RetargeterClientConnectTest, RefusesOptionsThatCannotMakeAChannel) {
  ClientOptions options;
  options.server = "";
  EXPECT_EQ(RetargeterClient::Connect(options).status().code(), absl::StatusCode::kInvalidArgument);
  options.server = "localhost:1";
  options.api_key = "two words";
  auto key = RetargeterClient::Connect(options);
  EXPECT_EQ(key.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(key.status().message(), "--api-key")) << key.status();
  options.api_key.clear();
  options.tls_cert = "/nonexistent/client.pem";
  EXPECT_TRUE(absl::StrContains(RetargeterClient::Connect(options).status().message(),
                                "--tls-cert and --tls-key go together"));
  // A server nobody listens on: the channel is made, the call is UNAVAILABLE.
  options.tls_cert.clear();
  options.deadline = absl::Seconds(5);
  auto nobody = RetargeterClient::Connect(options);
  ASSERT_TRUE(nobody.ok()) << nobody.status();
  EXPECT_EQ(nobody->GetActor("x").status().code(), absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace transmomo::testing
