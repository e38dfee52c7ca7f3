// The server's Prometheus metrics: the metric module on its own (no gRPC), its HTTP endpoint
// (GET /metrics over a plain loopback socket), and in-process servers with metrics on an
// ephemeral port whose scrapes must show exactly the calls made: counts by method and status
// code (UNAUTHENTICATED from the key check, RESOURCE_EXHAUSTED from admission control included),
// latency and inference histograms, profile cache hits and misses, slot and queue gauges,
// RenderView frames, and the build info.
#include "server/metrics/metrics.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/auth/api_keys.h"
#include "server/engine/slot_pool.h"
#include "server/metrics/metrics_exposer.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"
#include "tests/server/wait_for.h"

namespace transmomo::testing {
namespace {

using server::MetricsExposer;
using server::ServerMetrics;

const std::string& Model() {
  static const std::string* model = new std::string(MakeTestModelFile());
  return *model;
}

struct HttpResponse {
  std::string status_line;  // "HTTP/1.1 200 OK"; empty when nothing came back
  std::string head;         // the header lines
  std::string body;
};

// `request_line` ("GET /metrics HTTP/1.1") to 127.0.0.1:port over a plain socket, read to EOF
// (the endpoint closes every connection).
HttpResponse HttpRequest(int port, const std::string& request_line) {
  HttpResponse out;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return out;
  timeval timeout{30, 0};  // a broken endpoint cannot hang the test
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    close(fd);
    return out;
  }
  const std::string request =
      absl::StrCat(request_line, "\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  if (send(fd, request.data(), request.size(), MSG_NOSIGNAL) !=
      static_cast<ssize_t>(request.size())) {
    close(fd);
    return out;
  }
  std::string raw;
  char buf[4096];
  for (ssize_t n; (n = recv(fd, buf, sizeof(buf), 0)) > 0;) raw.append(buf, n);
  close(fd);
  const size_t head_end = raw.find("\r\n\r\n");
  if (head_end == std::string::npos) return out;
  const size_t line_end = raw.find("\r\n");
  out.status_line = raw.substr(0, line_end);
  out.head = raw.substr(line_end + 2, head_end - line_end - 2);
  out.body = raw.substr(head_end + 4);
  return out;
}

// The body of GET /metrics; fails the test unless it is a 200 in the text format.
std::string Scrape(int port) {
  const HttpResponse r = HttpRequest(port, "GET /metrics HTTP/1.1");
  EXPECT_EQ(r.status_line, "HTTP/1.1 200 OK");
  EXPECT_TRUE(absl::StrContains(r.head, "Content-Type: text/plain; version=0.0.4")) << r.head;
  EXPECT_TRUE(absl::StrContains(r.head, absl::StrCat("Content-Length: ", r.body.size()))) << r.head;
  return r.body;
}

// The value of the sample `series` (name and labels exactly as exposed, labels in name order),
// or nullopt when the scrape has no such line.
std::optional<double> Sample(const std::string& text, const std::string& series) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() > series.size() && absl::StartsWith(line, series) &&
        line[series.size()] == ' ') {
      double v = 0;
      if (absl::SimpleAtod(line.substr(series.size() + 1), &v)) return v;
    }
  }
  return std::nullopt;
}

std::string Rpc(const std::string& method, const std::string& code) {
  return absl::StrCat("transmomo_rpc_total{code=\"", code, "\",method=\"", method, "\"}");
}
std::string RpcCount(const std::string& method) {
  return absl::StrCat("transmomo_rpc_duration_seconds_count{method=\"", method, "\"}");
}
std::string InferenceCount(const std::string& operation) {
  return absl::StrCat("transmomo_inference_duration_seconds_count{operation=\"", operation, "\"}");
}

// Polls `done` until it holds or 30 s pass (waiting for a state, never asserting a duration).
bool Eventually(const std::function<bool()>& done) { return WaitFor(done, absl::Seconds(30)); }

// ---- The metric module, no gRPC and no HTTP -----------------------------------------------

TEST(MetricsModuleTest, CountsRpcsByMethodAndCodeWithLatencyBuckets) {
  ServerMetrics m({"1.2.3", "model-x"}, {});
  m.RecordRpc("Retarget", absl::StatusCode::kOk, absl::Milliseconds(3));
  m.RecordRpc("Retarget", absl::StatusCode::kOk, absl::Milliseconds(30));
  m.RecordRpc("Retarget", absl::StatusCode::kInvalidArgument, absl::Milliseconds(1));
  m.RecordRpc("Encode", absl::StatusCode::kResourceExhausted, absl::Seconds(20));
  const std::string text = m.TextExposition();
  EXPECT_EQ(Sample(text, Rpc("Retarget", "OK")), 2) << text;
  EXPECT_EQ(Sample(text, Rpc("Retarget", "INVALID_ARGUMENT")), 1);
  EXPECT_EQ(Sample(text, Rpc("Encode", "RESOURCE_EXHAUSTED")), 1);
  EXPECT_EQ(Sample(text, Rpc("Encode", "OK")), std::nullopt);  // never seen: no series
  EXPECT_EQ(Sample(text, RpcCount("Retarget")), 3);
  EXPECT_NEAR(*Sample(text, "transmomo_rpc_duration_seconds_sum{method=\"Retarget\"}"), 0.034,
              1e-9);
  // Cumulative buckets in seconds: 1 ms falls in le=0.001, 3 ms in le=0.005, 30 ms in le=0.05;
  // 20 s only in +Inf.
  const std::string bucket = "transmomo_rpc_duration_seconds_bucket{method=\"Retarget\",le=\"";
  EXPECT_EQ(Sample(text, bucket + "0.001\"}"), 1);
  EXPECT_EQ(Sample(text, bucket + "0.0025\"}"), 1);
  EXPECT_EQ(Sample(text, bucket + "0.005\"}"), 2);
  EXPECT_EQ(Sample(text, bucket + "0.05\"}"), 3);
  EXPECT_EQ(Sample(text, bucket + "10\"}"), 3);
  const std::string encode = "transmomo_rpc_duration_seconds_bucket{method=\"Encode\",le=\"";
  EXPECT_EQ(Sample(text, encode + "10\"}"), 0);
  EXPECT_EQ(Sample(text, encode + "+Inf\"}"), 1);
  EXPECT_EQ(Sample(text, "transmomo_build_info{model_version=\"model-x\",version=\"1.2.3\"}"), 1);
  EXPECT_TRUE(absl::StrContains(text, "# TYPE transmomo_rpc_total counter\n"));
  EXPECT_TRUE(absl::StrContains(text, "# TYPE transmomo_rpc_duration_seconds histogram\n"));
}

TEST(MetricsModuleTest, InferenceHistogramIsPerOperation) {
  ServerMetrics m({"1", "m"}, {});
  m.RecordInference("encode", absl::Milliseconds(2));
  m.RecordInference("encode", absl::Milliseconds(4));
  m.RecordInference("retarget", absl::Milliseconds(8));
  const std::string text = m.TextExposition();
  EXPECT_EQ(Sample(text, InferenceCount("encode")), 2) << text;
  EXPECT_EQ(Sample(text, InferenceCount("retarget")), 1);
  EXPECT_EQ(Sample(text, InferenceCount("decode")), std::nullopt);
  // le comes last, after the family's labels.
  EXPECT_EQ(
      Sample(text,
             "transmomo_inference_duration_seconds_bucket{operation=\"encode\",le=\"0.0025\"}"),
      1);
}

TEST(MetricsModuleTest, ScrapeTimeFiguresAreReadAtEachScrapeAndEmptyOnesLeftOut) {
  std::atomic<int64_t> frames{0}, waiting{0};
  server::MetricSources sources;
  sources.frames_streamed = [&] { return frames.load(); };
  sources.admission_queue_depth = [&] { return waiting.load(); };
  ServerMetrics m({"1", "m"}, sources);
  std::string text = m.TextExposition();
  EXPECT_EQ(Sample(text, "transmomo_renderview_frames_total"), 0) << text;
  EXPECT_EQ(Sample(text, "transmomo_admission_queue_depth"), 0);
  frames = 42;
  waiting = 3;
  text = m.TextExposition();
  EXPECT_EQ(Sample(text, "transmomo_renderview_frames_total"), 42);
  EXPECT_EQ(Sample(text, "transmomo_admission_queue_depth"), 3);
  EXPECT_TRUE(absl::StrContains(text, "# TYPE transmomo_renderview_frames_total counter\n"));
  EXPECT_TRUE(absl::StrContains(text, "# TYPE transmomo_admission_queue_depth gauge\n"));
  // No source, no series (a server without a profile cache has no cache figures).
  EXPECT_FALSE(absl::StrContains(text, "transmomo_profile_cache_hits_total"));
  EXPECT_FALSE(absl::StrContains(text, "transmomo_inference_slots_in_use"));
}

// ---- The HTTP endpoint ----------------------------------------------------------------------

TEST(MetricsExposerTest, ServesTheTextFormatOnAnEphemeralPort) {
  ServerMetrics m({"1.2.3", "model-x"}, {});
  m.RecordRpc("GetActor", absl::StatusCode::kNotFound, absl::Milliseconds(1));
  auto exposer = MetricsExposer::Start("127.0.0.1:0", m);
  ASSERT_TRUE(exposer.ok()) << exposer.status();
  const int port = (*exposer)->port();
  ASSERT_GT(port, 0);
  const std::string body = Scrape(port);
  EXPECT_EQ(body, m.TextExposition());
  EXPECT_EQ(Sample(body, Rpc("GetActor", "NOT_FOUND")), 1) << body;

  // A query string is fine; HEAD has the head only.
  EXPECT_EQ(HttpRequest(port, "GET /metrics?x=1 HTTP/1.0").status_line, "HTTP/1.1 200 OK");
  const HttpResponse head = HttpRequest(port, "HEAD /metrics HTTP/1.1");
  EXPECT_EQ(head.status_line, "HTTP/1.1 200 OK");
  EXPECT_EQ(head.body, "");
  EXPECT_EQ(HttpRequest(port, "GET / HTTP/1.1").status_line, "HTTP/1.1 404 Not Found");
  EXPECT_EQ(HttpRequest(port, "GET /metricsx HTTP/1.1").status_line, "HTTP/1.1 404 Not Found");
  const HttpResponse post = HttpRequest(port, "POST /metrics HTTP/1.1");
  EXPECT_EQ(post.status_line, "HTTP/1.1 405 Method Not Allowed");
  EXPECT_TRUE(absl::StrContains(post.head, "Allow: GET, HEAD")) << post.head;
  // A request that is not HTTP gets no metrics (libmicrohttpd closes the connection), and the
  // endpoint goes on serving.
  const std::string nonsense = HttpRequest(port, "nonsense").status_line;
  EXPECT_TRUE(nonsense.empty() || absl::StartsWith(nonsense, "HTTP/1.1 4")) << nonsense;
  EXPECT_EQ(HttpRequest(port, "GET /metrics HTTP/1.1").status_line, "HTTP/1.1 200 OK");

  // Stopped: the port is closed.
  exposer->reset();
  EXPECT_EQ(HttpRequest(port, "GET /metrics HTTP/1.1").status_line, "");
}

TEST(MetricsExposerTest, RefusesBadAddressesAndAPortInUse) {
  ServerMetrics m({"1", "m"}, {});
  for (const char* bad : {"localhost:9464", "0.0.0.0", "1.2.3:80", "0.0.0.0:65536", "0.0.0.0:-1",
                          "0.0.0.0:", "::1:9464", "[::1:9464"}) {
    auto e = MetricsExposer::Start(bad, m);
    EXPECT_EQ(e.status().code(), absl::StatusCode::kInvalidArgument) << bad;
  }
  auto first = MetricsExposer::Start("127.0.0.1:0", m);
  ASSERT_TRUE(first.ok()) << first.status();
  auto second = MetricsExposer::Start(absl::StrCat("127.0.0.1:", (*first)->port()), m);
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(absl::StrContains(second.status().message(), "cannot serve metrics on 127.0.0.1:"))
      << second.status();
}

// ---- In-process servers ---------------------------------------------------------------------

server::ServerOptions MetricsOptions() {
  server::ServerOptions options = TestServerOptions(Model());
  // A durable store, so that the LRU cache is in front of it (the memory store has none).
  options.store = "sqlite:" + MakeTempDir("metrics") + "/profiles.db";
  options.metrics_listen = "127.0.0.1:0";
  return options;
}

v1::RetargetRequest InlineRetarget() {
  v1::RetargetRequest req;
  *req.mutable_source() = MakeSequence(Figure::kDancer, 16);
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 16);
  return req;
}

grpc::Status Retarget(v1::Retargeter::Stub* stub, const v1::RetargetRequest& req,
                      const std::string& api_key = "") {
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  if (!api_key.empty()) ctx.AddMetadata("authorization", "Bearer " + api_key);
  v1::RetargetResponse resp;
  return stub->Retarget(&ctx, req, &resp);
}

TEST(MetricsServerTest, OffUnlessAsked) {
  TestServer server(TestServerOptions(Model()));
  EXPECT_EQ(server.server().metrics_port(), 0);
  EXPECT_EQ(server.server().metrics(), nullptr);
}

TEST(MetricsServerTest, ScrapeCountsExactlyTheCallsMade) {
  TestServer server(MetricsOptions());
  const int port = server.server().metrics_port();
  ASSERT_GT(port, 0);
  auto stub = server.stub();

  // Before any call: the build info and the gauges, no RPC series.
  std::string text = Scrape(port);
  EXPECT_EQ(Sample(text, "transmomo_build_info{model_version=\"test-model-1\",version=\"" +
                             std::string(TRANSMOMO_VERSION) + "\"}"),
            1)
      << text;
  EXPECT_EQ(Sample(text, "transmomo_inference_slots"), 1);
  EXPECT_EQ(Sample(text, "transmomo_inference_slots_in_use"), 0);
  EXPECT_EQ(Sample(text, "transmomo_admission_queue_depth"), 0);
  EXPECT_FALSE(absl::StrContains(text, "transmomo_rpc_total{"));
  // The warm-up passes are not counted as inference.
  EXPECT_FALSE(absl::StrContains(text, "transmomo_inference_duration_seconds_count{"));

  // Two OK retargets onto inline targets and one INVALID_ARGUMENT (no source).
  ASSERT_TRUE(Retarget(stub.get(), InlineRetarget()).ok());
  ASSERT_TRUE(Retarget(stub.get(), InlineRetarget()).ok());
  v1::RetargetRequest no_source = InlineRetarget();
  no_source.clear_source();
  ASSERT_EQ(Retarget(stub.get(), no_source).error_code(), grpc::INVALID_ARGUMENT);
  text = Scrape(port);
  EXPECT_EQ(Sample(text, Rpc("Retarget", "OK")), 2) << text;
  EXPECT_EQ(Sample(text, Rpc("Retarget", "INVALID_ARGUMENT")), 1);
  EXPECT_EQ(Sample(text, RpcCount("Retarget")), 3);
  EXPECT_EQ(Sample(text, "transmomo_rpc_duration_seconds_bucket{method=\"Retarget\",le=\"+Inf\"}"),
            3);
  // Each OK inline retarget (the lifted 3D method by default): one retarget pass that encodes
  // both sequences, no separate encode; the refused one none.
  EXPECT_FALSE(absl::StrContains(text, InferenceCount("encode"))) << text;
  EXPECT_EQ(Sample(text, InferenceCount("retarget")), 2);

  // An actor, then a retarget onto it: its profile comes from the cache (written by Put).
  {
    v1::CreateActorRequest req;
    req.set_actor_id("walker");
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 16);
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::CreateActorResponse resp;
    ASSERT_TRUE(stub->CreateActor(&ctx, req, &resp).ok());
  }
  v1::RetargetRequest onto_actor;
  *onto_actor.mutable_source() = MakeSequence(Figure::kDancer, 16);
  onto_actor.set_actor_id("walker");
  ASSERT_TRUE(Retarget(stub.get(), onto_actor).ok());
  // An unknown actor: a cache miss, then NOT_FOUND from the store.
  {
    v1::GetActorRequest req;
    req.set_actor_id("nobody");
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::GetActorResponse resp;
    ASSERT_EQ(stub->GetActor(&ctx, req, &resp).error_code(), grpc::NOT_FOUND);
  }
  text = Scrape(port);
  EXPECT_EQ(Sample(text, Rpc("CreateActor", "OK")), 1) << text;
  EXPECT_EQ(Sample(text, Rpc("Retarget", "OK")), 3);
  EXPECT_EQ(Sample(text, Rpc("GetActor", "NOT_FOUND")), 1);
  EXPECT_EQ(Sample(text, RpcCount("Retarget")), 4);
  EXPECT_EQ(Sample(text, RpcCount("CreateActor")), 1);
  EXPECT_EQ(Sample(text, "transmomo_profile_cache_hits_total"), 1);
  EXPECT_EQ(Sample(text, "transmomo_profile_cache_misses_total"), 1);
  EXPECT_EQ(Sample(text, "transmomo_profile_cache_evictions_total"), 0);
  EXPECT_EQ(Sample(text, InferenceCount("encode")), 1);    // CreateActor's
  EXPECT_EQ(Sample(text, InferenceCount("retarget")), 3);  // + the actor retarget

  // A RenderView of 5 frames of a sequence (no model call) streams 5 frames.
  {
    v1::RenderViewRequest req;
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 5);
    req.set_width(64);
    req.set_height(64);
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    auto reader = stub->RenderView(&ctx, req);
    v1::RenderViewResponse msg;
    int frames = 0;
    while (reader->Read(&msg)) ++frames;
    ASSERT_TRUE(reader->Finish().ok());
    ASSERT_EQ(frames, 5);
  }
  // Health checks are not Retargeter calls: not counted.
  {
    auto health = grpc::health::v1::Health::NewStub(server.channel());
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    grpc::health::v1::HealthCheckRequest req;
    grpc::health::v1::HealthCheckResponse resp;
    ASSERT_TRUE(health->Check(&ctx, req, &resp).ok());
  }
  text = Scrape(port);
  EXPECT_EQ(Sample(text, Rpc("RenderView", "OK")), 1) << text;
  EXPECT_EQ(Sample(text, RpcCount("RenderView")), 1);
  EXPECT_EQ(Sample(text, "transmomo_renderview_frames_total"), 5);
  EXPECT_EQ(Sample(text, "transmomo_renders_in_flight"), 0);
  EXPECT_FALSE(absl::StrContains(text, "method=\"Check\""));

  // Scrapable while draining, closed once stopped.
  server.Stop();
  EXPECT_EQ(server.server().metrics_port(), 0);
  EXPECT_EQ(HttpRequest(port, "GET /metrics HTTP/1.1").status_line, "");
}

TEST(MetricsServerTest, CountsUnauthenticatedFromTheKeyCheck) {
  server::ServerOptions options = MetricsOptions();
  auto keys = server::ApiKeys::Parse("metrics-test-key alice\n", "keys");
  ASSERT_TRUE(keys.ok()) << keys.status();
  options.api_keys = std::make_shared<const server::ApiKeys>(*std::move(keys));
  TestServer server(options);
  auto stub = server.stub();
  EXPECT_EQ(Retarget(stub.get(), InlineRetarget()).error_code(), grpc::UNAUTHENTICATED);
  EXPECT_EQ(Retarget(stub.get(), InlineRetarget(), "wrong-key").error_code(),
            grpc::UNAUTHENTICATED);
  EXPECT_TRUE(Retarget(stub.get(), InlineRetarget(), "metrics-test-key").ok());
  const std::string text = Scrape(server.server().metrics_port());
  EXPECT_EQ(Sample(text, Rpc("Retarget", "UNAUTHENTICATED")), 2) << text;
  EXPECT_EQ(Sample(text, Rpc("Retarget", "OK")), 1);
  EXPECT_EQ(Sample(text, RpcCount("Retarget")), 3);
  EXPECT_EQ(Sample(text, InferenceCount("retarget")), 1);  // the refused calls ran no model
}

// One slot, held by the test; room for one waiter. The gauges show the held slot and the
// waiter, the call after it is refused by admission control, and the counts show both.
TEST(MetricsServerTest, AdmissionQueueGaugesAndResourceExhausted) {
  server::ServerOptions options = MetricsOptions();
  options.engine.slots = 1;
  options.engine.max_queued_calls = 1;
  TestServer server(options);
  const int port = server.server().metrics_port();
  auto stub = server.stub();
  v1::EncodeRequest req;
  *req.mutable_sequence() = MakeSequence(Figure::kWalker, 32);
  auto encode = [&] {
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::EncodeResponse resp;
    return stub->Encode(&ctx, req, &resp);
  };

  auto lease = server.server().engine().HoldSlotForTesting();
  std::string text = Scrape(port);
  EXPECT_EQ(Sample(text, "transmomo_inference_slots_in_use"), 1) << text;
  EXPECT_EQ(Sample(text, "transmomo_admission_queue_depth"), 0);

  grpc::Status waiter_status;
  std::thread waiter([&] { waiter_status = encode(); });
  ASSERT_TRUE(Eventually([&] {
    return Sample(Scrape(port), "transmomo_admission_queue_depth") == std::optional<double>(1);
  }));
  const grpc::Status refused = encode();  // the queue is full
  EXPECT_EQ(refused.error_code(), grpc::RESOURCE_EXHAUSTED) << refused.error_message();
  lease.reset();
  waiter.join();
  EXPECT_TRUE(waiter_status.ok()) << waiter_status.error_message();

  text = Scrape(port);
  EXPECT_EQ(Sample(text, Rpc("Encode", "RESOURCE_EXHAUSTED")), 1) << text;
  EXPECT_EQ(Sample(text, Rpc("Encode", "OK")), 1);
  EXPECT_EQ(Sample(text, RpcCount("Encode")), 2);
  EXPECT_EQ(Sample(text, InferenceCount("encode")), 1);
  EXPECT_EQ(Sample(text, "transmomo_inference_slots_in_use"), 0);
  EXPECT_EQ(Sample(text, "transmomo_admission_queue_depth"), 0);
}

TEST(MetricsServerTest, StartFailsWhenTheMetricsPortCannotBeBound) {
  ServerMetrics other({"1", "m"}, {});
  auto taken = MetricsExposer::Start("127.0.0.1:0", other);
  ASSERT_TRUE(taken.ok()) << taken.status();
  server::ServerOptions options = TestServerOptions(Model());
  options.metrics_listen = absl::StrCat("127.0.0.1:", (*taken)->port());
  auto in_use = server::TransmomoServer::Start(options);
  EXPECT_EQ(in_use.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_TRUE(absl::StrContains(in_use.status().message(), "metrics")) << in_use.status();
  options.metrics_listen = "localhost:9464";
  EXPECT_EQ(server::TransmomoServer::Start(options).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace transmomo::testing
