// RenderView over loopback TCP: a slow reader holds the server back (flow control: the server
// never runs ahead of the client by more than the transport's buffers), and cancellation
// stops the server's loop at once.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

constexpr int kFrames = 1000;

// Small client receive windows so that the transport buffers stay small and fixed.
grpc::ChannelArguments SmallWindows() {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 16 << 10);
  return args;
}

v1::RenderViewRequest BigRender() {
  v1::RenderViewRequest req;
  *req.mutable_sequence() = MakeSequence(Figure::kDancer, kFrames);  // drawn as it is
  req.set_width(512);
  req.set_height(512);
  return req;
}

// Polls `value()` until it stops changing for `quiet`; returns the last value.
template <typename F>
int64_t WaitUntilStable(F value, std::chrono::milliseconds quiet) {
  int64_t last = value();
  for (int i = 0; i < 100; ++i) {
    std::this_thread::sleep_for(quiet);
    const int64_t now = value();
    if (now == last) return now;
    last = now;
  }
  return last;
}

class StreamingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new std::string(MakeTestModelFile()); }
  void SetUp() override {
    server_ = std::make_unique<TestServer>(TestServerOptions(*model_));
    stub_ = v1::Retargeter::NewStub(server_->channel(SmallWindows()));
  }
  int64_t Streamed() { return server_->server().service().counters().frames_streamed.load(); }
  // Starts BigRender() on a small-window channel with ctx_, a 120 s deadline.
  std::unique_ptr<grpc::ClientReader<v1::RenderViewResponse>> StartBigRender() {
    SetDeadline(&ctx_, 120);
    return stub_->RenderView(&ctx_, BigRender());
  }

  static std::string* model_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
  grpc::ClientContext ctx_;
};
std::string* StreamingTest::model_ = nullptr;

TEST_F(StreamingTest, SlowReaderHoldsTheServerBack) {
  auto reader = StartBigRender();
  v1::RenderViewResponse msg;
  ASSERT_TRUE(reader->Read(&msg));
  const size_t frame_bytes = msg.png().size();
  // The reader pauses: the server must stall well before the end of the video.
  const int64_t stalled =
      WaitUntilStable([&] { return Streamed(); }, std::chrono::milliseconds(400));
  EXPECT_LT(stalled, kFrames / 2) << "frames of " << frame_bytes << " bytes";
  std::cerr << "server stalled at frame " << stalled << " of " << kFrames << " (" << frame_bytes
            << " bytes per frame)\n";
  // Reading on lets it continue, and every frame arrives in order.
  int read = 1;
  while (reader->Read(&msg)) {
    ASSERT_EQ(msg.frame_index(), read);
    ++read;
    if (read == 200) {
      // A second pause mid-stream: again the server waits for us.
      const int64_t again =
          WaitUntilStable([&] { return Streamed(); }, std::chrono::milliseconds(300));
      EXPECT_LT(again, read + kFrames / 2);
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_EQ(read, kFrames);
  EXPECT_EQ(Streamed(), kFrames);
  EXPECT_EQ(server_->server().service().counters().renders_finished.load(), 1);
}

TEST_F(StreamingTest, CancellationStopsTheServer) {
  auto reader = StartBigRender();
  v1::RenderViewResponse msg;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(reader->Read(&msg));
  ctx_.TryCancel();
  while (reader->Read(&msg)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::CANCELLED);
  // The server notices and stops: its handler ends, its count stops far short of the end.
  const auto& counters = server_->server().service().counters();
  for (int i = 0; i < 100 && counters.renders_cancelled.load() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(counters.renders_cancelled.load(), 1);
  const int64_t final_count =
      WaitUntilStable([&] { return Streamed(); }, std::chrono::milliseconds(200));
  EXPECT_LT(final_count, kFrames / 2);
  EXPECT_EQ(counters.renders_finished.load(), 0);
}

}  // namespace
}  // namespace transmomo::testing
