// The CLI's commands end to end against an in-process server (random-weights model): the
// videos (side-by-side, turntable, interpolate) open again with OpenCV with the right frame
// count and size, and a retarget written as .npy / an OpenPose folder reads back to the same
// sequence as its JSON output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "client/clip_io.h"
#include "client/commands.h"
#include "client/proto_json.h"
#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

namespace transmomo::testing {
namespace {
namespace fs = std::filesystem;

class ClientCommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new std::string(MakeTestModelFile());
    server_ = new TestServer(TestServerOptions(*model_));
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }

  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("transmomo-client-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    source_ = WriteClip("dancer.json", MakeSequence(Figure::kDancer, 40));
    target_ = WriteClip("walker.json", MakeSequence(Figure::kWalker, 50));
    options_.server = server_->address();
    options_.quiet = true;
    options_.panel_width = 120;
    options_.panel_height = 160;
  }

  std::string WriteClip(const std::string& name, const v1::KeypointSequence& seq) {
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(
        client::WriteTextFile(path, client::ClipToJson(client::ClipFileFromProto(seq)).dump())
            .ok());
    return path;
  }

  struct VideoFacts {
    int frames = 0, width = 0, height = 0;
  };
  static VideoFacts Inspect(const fs::path& path) {
    VideoFacts v;
    cv::VideoCapture cap(path.string());
    cv::Mat frame;
    while (cap.read(frame)) ++v.frames, v.width = frame.cols, v.height = frame.rows;
    return v;
  }

  static std::string* model_;
  static TestServer* server_;
  fs::path dir_;
  std::string source_, target_;
  client::CliOptions options_;
};

std::string* ClientCommandsTest::model_ = nullptr;
TestServer* ClientCommandsTest::server_ = nullptr;

TEST_F(ClientCommandsTest, SideBySideHasThreePanelsAndTheResultsLength) {
  options_.target = target_;
  options_.out = (dir_ / "side.mp4").string();
  ASSERT_EQ(client::RunVideo(options_, {"side-by-side", source_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);  // the result's length (the 50-frame target is cut)
  EXPECT_EQ(v.width, 3 * 120);
  EXPECT_EQ(v.height, 160);
}

TEST_F(ClientCommandsTest, TurntableShowsEveryView) {
  options_.views = 6;
  options_.out = (dir_ / "turn.avi").string();
  ASSERT_EQ(client::RunVideo(options_, {"turntable", source_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 4 * 120);  // 4 columns, 2 rows
  EXPECT_EQ(v.height, 2 * 160);
}

TEST_F(ClientCommandsTest, InterpolateGridCutsToTheShorterClip) {
  options_.steps = 3;
  options_.out = (dir_ / "grid.mp4").string();
  ASSERT_EQ(client::RunVideo(options_, {"interpolate", source_, target_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 3 * 120);
  EXPECT_EQ(v.height, 3 * 160);
}

TEST_F(ClientCommandsTest, VideoRefusesANonVideoOutAndLeavesNothing) {
  options_.target = target_;
  options_.out = (dir_ / "side.gif").string();
  EXPECT_EQ(client::RunVideo(options_, {"side-by-side", source_}), 1);
  EXPECT_FALSE(fs::exists(options_.out));
  options_.out = (dir_ / "side.mp4").string();
  EXPECT_EQ(client::RunVideo(options_, {"side-by-side"}), 2);  // usage
  options_.target = (dir_ / "missing.json").string();
  EXPECT_EQ(client::RunVideo(options_, {"side-by-side", source_}), 1);
  EXPECT_FALSE(fs::exists(options_.out));
}

TEST_F(ClientCommandsTest, RetargetOutputsReadBackAlike) {
  options_.target = target_;
  options_.out = (dir_ / "result.json").string();
  ASSERT_EQ(client::RunRetarget(options_, {source_}), 0);
  options_.out = (dir_ / "result.npy").string();
  ASSERT_EQ(client::RunRetarget(options_, {source_}), 0);
  options_.out = (dir_ / "result_openpose").string();
  ASSERT_EQ(client::RunRetarget(options_, {source_}), 0);

  client::LoadOptions load;
  load.width = 640, load.height = 480, load.fps = 30;
  auto json = client::LoadClip((dir_ / "result.json").string(), load);
  auto npy = client::LoadClip((dir_ / "result.npy").string(), load);
  auto openpose = client::LoadClip((dir_ / "result_openpose").string(), load);
  ASSERT_TRUE(json.ok()) << json.status();
  ASSERT_TRUE(npy.ok()) << npy.status();
  ASSERT_TRUE(openpose.ok()) << openpose.status();
  const client::ClipFile a = client::ToOurJoints(*json), b = client::ToOurJoints(*npy),
                         c = client::ToOurJoints(*openpose);
  ASSERT_EQ(a.frames, 40);
  ASSERT_EQ(b.frames, a.frames);
  ASSERT_EQ(c.frames, a.frames);
  for (size_t i = 0; i < a.data.size(); i += 3) {
    for (int d = 0; d < 2; ++d) {  // x, y: the JSON keeps 3 decimals
      ASSERT_NEAR(b.data[i + d], a.data[i + d], 2e-3) << "npy point " << i / 3;
      ASSERT_NEAR(c.data[i + d], a.data[i + d], 2e-3) << "openpose point " << i / 3;
    }
  }
}

TEST_F(ClientCommandsTest, ConvertNeedsNoServer) {
  options_.server = "127.0.0.1:1";  // nothing listens there
  options_.out = (dir_ / "walker.npy").string();
  ASSERT_EQ(client::RunConvert(options_, {target_}), 0);
  options_.out = (dir_ / "walker.avi").string();
  ASSERT_EQ(client::RunVideo(options_, {"skeleton", target_}), 0);
  EXPECT_EQ(Inspect(options_.out).frames, 50);
  client::LoadOptions load;
  load.width = 640, load.height = 480;
  auto back = client::LoadClip((dir_ / "walker.npy").string(), load);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->frames, 50);
}

TEST_F(ClientCommandsTest, BenchReportsEveryCallAndCleansUp) {
  options_.callers = 2;
  options_.calls = 24;
  options_.target = target_;
  options_.json = true;
  ::testing::internal::CaptureStdout();
  const int rc = client::RunBench(options_, {source_});
  const std::string out = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["calls"], 24);
  EXPECT_EQ(j["ok"], 24);
  EXPECT_TRUE(j["errors"].empty());
  EXPECT_GT(j["latency_ms"]["p99"].get<double>(), 0);
  EXPECT_GE(j["latency_ms"]["p99"].get<double>(), j["latency_ms"]["p50"].get<double>());
  int64_t by_method = 0;
  for (const auto& [name, m] : j["by_method"].items()) by_method += m["calls"].get<int64_t>();
  EXPECT_EQ(by_method, 24);
  // The bench actor is gone afterwards.
  auto stub = server_->stub();
  grpc::ClientContext ctx;
  SetDeadline(&ctx);
  v1::ListActorsResponse list;
  ASSERT_TRUE(stub->ListActors(&ctx, v1::ListActorsRequest(), &list).ok());
  EXPECT_EQ(list.actors_size(), 0);
}

TEST_F(ClientCommandsTest, BenchRefusesBadOptions) {
  options_.calls = 5;
  options_.mix = "retarget=1,teleport=2";
  EXPECT_EQ(client::RunBench(options_, {source_}), 1);
  options_.mix = "retarget=1";
  options_.seconds = 1;  // both --seconds and --calls
  EXPECT_EQ(client::RunBench(options_, {source_}), 2);
}

// A replica list with a dead address: round robin and retries still answer every call.
TEST_F(ClientCommandsTest, DeadReplicaIsAbsorbedByRetries) {
  const std::string dead = "127.0.0.1:1";  // nothing listens on port 1
  options_.server = dead + "," + server_->address();
  options_.target = target_;
  options_.out = (dir_ / "r.json").string();
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(client::RunRetarget(options_, {source_}), 0) << "call " << i;
  }
}

}  // namespace
}  // namespace transmomo::testing
