// The CLI's commands end to end against an in-process server (random-weights model): the
// videos (side-by-side, turntable, interpolate) open again with OpenCV with the right frame
// count and size, a retarget written as .npy / an OpenPose folder reads back to the same
// sequence as its JSON output, and --method lifted reaches the server (retarget, render,
// side-by-side) and is refused where it cannot apply.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/proto_json.h"
#include "tests/service/shared_server_test.h"
#include "tests/service/test_clips.h"
#include "tests/service/test_model.h"
#include "tests/service/test_server.h"

namespace transmomo::testing {
namespace {
namespace fs = std::filesystem;

class ClientCommandsTest : public SharedServerTest {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("transmomo-client-test-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    source_ = WriteClip("dancer.json", MakeSequence(Figure::kDancer, 40));
    target_ = WriteClip("walker.json", MakeSequence(Figure::kWalker, 50));
    options_.connection.server = server_->address();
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

  fs::path dir_;
  std::string source_, target_;
  client::CliOptions options_;
};

TEST_F(ClientCommandsTest, SideBySideHasThreePanelsAndTheResultsLength) {
  options_.target = target_;
  options_.out = (dir_ / "side.mp4").string();
  ASSERT_EQ(client::RunVideo(options_, {"side-by-side", source_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);  // the result's length (the 50-frame target is cut)
  EXPECT_EQ(v.width, 3 * 120);
  EXPECT_EQ(v.height, 160);
}

// The still | dance | transmomo | MusePose rule panels, drawn OpenPose-style (black panels).
TEST_F(ClientCommandsTest, VersusRuleHasFourOpenPosePanelsOnAOneFrameStill) {
  options_.target = WriteClip("still.json", MakeSequence(Figure::kWalker, 1));
  options_.out = (dir_ / "versus.mp4").string();
  ASSERT_EQ(client::RunVideo(options_, {"versus-rule", source_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);  // the dance's length
  EXPECT_EQ(v.width, 4 * 120);
  EXPECT_EQ(v.height, 160);
  cv::VideoCapture cap(options_.out);
  cv::Mat frame;
  ASSERT_TRUE(cap.read(frame));
  for (int panel = 0; panel < 4; ++panel) {
    const cv::Vec3b corner = frame.at<cv::Vec3b>(150, panel * 120 + 4);
    EXPECT_LT(corner[0] + corner[1] + corner[2], 60) << "panel " << panel << " is not black";
  }
  options_.target.clear();
  options_.actor = "anyone";
  EXPECT_EQ(client::RunVideo(options_, {"versus-rule", source_}), 1) << "needs --target";
}

// POSE_KEYPOINT in (normalized, as ComfyUI's OpenPose node writes), POSE_KEYPOINT out:
// normalized to the target's canvas, one frame per source frame, the canvas the target's.
TEST_F(ClientCommandsTest, RetargetWritesPoseKeypointNormalizedLikeItsInput) {
  client::ClipFile dance = client::ClipFileFromProto(MakeBody25Sequence(Figure::kDancer, 30));
  dance.normalized_input = true;
  const std::string dance_path = (dir_ / "dance.pose.json").string();
  ASSERT_TRUE(client::WritePoseKeypoint(dance, dance_path).ok());
  v1::KeypointSequence still = MakeSequence(Figure::kWalker, 1);
  still.set_width(900);
  still.set_height(700);
  options_.target = WriteClip("still.json", still);
  options_.out = (dir_ / "out.pose.json").string();
  ASSERT_EQ(client::RunRetarget(options_, {dance_path}), 0);
  auto out = client::LoadClip(options_.out, {});
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_TRUE(out->normalized_input);
  EXPECT_EQ(out->frames, 30);
  EXPECT_EQ(out->width, 900);
  EXPECT_EQ(out->height, 700);
  EXPECT_EQ(out->layout, "coco18");
  auto raw = client::ReadJsonFile(options_.out);
  ASSERT_TRUE(raw.ok());
  for (float v : (*raw)[0]["people"][0]["pose_keypoints_2d"].get<std::vector<float>>()) {
    EXPECT_LE(std::abs(v), 1.0f) << "the file holds normalized coordinates";
  }
  // The same retarget in pixels when the input was in pixels (LoadClip reads both as pixels).
  dance.normalized_input = false;
  ASSERT_TRUE(client::WritePoseKeypoint(dance, dance_path).ok());
  ASSERT_EQ(client::RunRetarget(options_, {dance_path}), 0);
  auto pixels = client::LoadClip(options_.out, {});
  ASSERT_TRUE(pixels.ok()) << pixels.status();
  EXPECT_FALSE(pixels->normalized_input);
  ASSERT_EQ(pixels->data.size(), out->data.size());
  for (size_t i = 0; i < out->data.size(); i += 3) {
    if (out->data[i + 2] == 0) continue;
    EXPECT_NEAR(out->data[i], pixels->data[i], 1.0) << i;
    EXPECT_NEAR(out->data[i + 1], pixels->data[i + 1], 1.0) << i;
  }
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

// --method lifted of a clip onto itself: the JSON output says the method and is the clip itself
// (the lifted method keeps the source's own keypoints when the bodies are equal; the file keeps
// 3 decimals). The default (--method decoder) gives something else.
TEST_F(ClientCommandsTest, RetargetWithMethodLiftedOntoItselfGivesTheSourceBack) {
  options_.target = source_;
  options_.method = "lifted";
  options_.smoothing = "off";  // the points as detected: the source comes back as it is
  options_.out = (dir_ / "lifted.json").string();
  ASSERT_EQ(client::RunRetarget(options_, {source_}), 0);
  auto json = client::ReadJsonFile(options_.out);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(json->at("method"), "lifted");
  client::LoadOptions load;
  auto result = client::LoadClip(options_.out, load);
  auto source = client::LoadClip(source_, load);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_TRUE(source.ok()) << source.status();
  ASSERT_EQ(result->frames, 40);
  ASSERT_EQ(result->data.size(), source->data.size());
  auto max_diff = [&](const client::ClipFile& a) {
    float m = 0;
    for (size_t i = 0; i < a.data.size(); i += 3) {
      const int joint = static_cast<int>(i / 3 % 15);
      if (joint == 1 || joint == 8) continue;  // neck, mid-hip: recomputed by the cleaning
      for (int d = 0; d < 2; ++d) m = std::max(m, std::abs(a.data[i + d] - source->data[i + d]));
    }
    return m;
  };
  EXPECT_LT(max_diff(*result), 2e-3f);

  options_.method = "decoder";
  options_.out = (dir_ / "decoder.json").string();
  ASSERT_EQ(client::RunRetarget(options_, {source_}), 0);
  json = client::ReadJsonFile(options_.out);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(json->at("method"), "decoder");
  auto decoded = client::LoadClip(options_.out, load);
  ASSERT_TRUE(decoded.ok());
  EXPECT_GT(max_diff(*decoded), 1.f);
}

TEST_F(ClientCommandsTest, MethodLiftedRendersAndMakesASideBySide) {
  options_.target = target_;
  options_.method = "lifted";
  options_.out = (dir_ / "frames").string();
  options_.width = 64, options_.height = 48;
  ASSERT_EQ(client::RunRender(options_, {source_}), 0);
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "000039.png"));
  EXPECT_FALSE(fs::exists(dir_ / "frames" / "000040.png"));
  options_.out = (dir_ / "side.mp4").string();
  ASSERT_EQ(client::RunVideo(options_, {"side-by-side", source_}), 0);
  const VideoFacts v = Inspect(options_.out);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 3 * 120);
}

TEST_F(ClientCommandsTest, MethodLiftedIsRefusedWhereItCannotApply) {
  options_.target = target_;
  options_.out = (dir_ / "r.json").string();
  options_.method = "sideways";  // not a method
  EXPECT_EQ(client::RunRetarget(options_, {source_}), 1);
  options_.method = "lifted";
  options_.view = "target";  // the server: it keeps the source's view
  EXPECT_EQ(client::RunRetarget(options_, {source_}), 1);
  options_.view = "source";  // the one view it has
  EXPECT_EQ(client::RunRetarget(options_, {source_}), 0);
  options_.view.clear();
  options_.out = (dir_ / "turn.mp4").string();  // a turntable turns: not with lifted limbs
  EXPECT_EQ(client::RunVideo(options_, {"turntable", source_}), 1);
  EXPECT_FALSE(fs::exists(options_.out));
  options_.target.clear();  // a plain render is no retarget
  options_.out = (dir_ / "frames").string();
  EXPECT_EQ(client::RunRender(options_, {source_}), 2);
}

// A server older than RetargetRequest.method ignores it and answers with the decoder (method
// unset in the response): a lifted request must not take that for its answer.
TEST(CheckMethodUsedTest, LiftedAnsweredByTheDecoderIsAnError) {
  v1::RetargetRequest req;
  req.set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
  EXPECT_EQ(client::CheckMethodUsed(req, v1::RETARGET_METHOD_UNSPECIFIED).code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(client::CheckMethodUsed(req, v1::RETARGET_METHOD_DECODER).code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(client::CheckMethodUsed(req, v1::RETARGET_METHOD_LIFTED_LIMBS).ok());
  req.set_method(v1::RETARGET_METHOD_DECODER);
  EXPECT_TRUE(client::CheckMethodUsed(req, v1::RETARGET_METHOD_UNSPECIFIED).ok());
  req.clear_method();
  EXPECT_TRUE(client::CheckMethodUsed(req, v1::RETARGET_METHOD_UNSPECIFIED).ok());
  EXPECT_TRUE(client::CheckMethodUsed(req, v1::RETARGET_METHOD_LIFTED_3D).ok());  // auto
  req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
  EXPECT_EQ(client::CheckMethodUsed(req, v1::RETARGET_METHOD_DECODER).code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(client::CheckMethodUsed(req, v1::RETARGET_METHOD_LIFTED_3D).ok());
}

TEST_F(ClientCommandsTest, ConvertNeedsNoServer) {
  options_.connection.server = "127.0.0.1:1";  // nothing listens there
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

TEST_F(ClientCommandsTest, BenchSummarizesFailuresOneLinePerMethodAndCode) {
  // A server that refuses every RenderView (no render slots): each one fails the same way.
  server::ServerOptions refusing = TestServerOptions(*model_);
  refusing.limits.max_concurrent_renders = 0;
  TestServer other(refusing);
  options_.connection.server = other.address();
  options_.quiet = false;
  options_.callers = 2;
  options_.calls = 20;
  options_.mix = "retarget=1,render=1";
  options_.target = target_;
  options_.json = true;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int rc = client::RunBench(options_, {source_});
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 1) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  const int64_t renders = j["by_method"]["RenderView"]["calls"].get<int64_t>();
  ASSERT_GT(renders, 0) << out;
  EXPECT_EQ(j["errors"]["RESOURCE_EXHAUSTED"].get<int64_t>(), renders);
  EXPECT_EQ(j["by_method"]["Retarget"]["ok"], j["by_method"]["Retarget"]["calls"]);
  // Exactly one stderr line for them, with the count and the server's message.
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_TRUE(absl::StrContains(err, absl::StrCat("bench: RenderView RESOURCE_EXHAUSTED: ", renders,
                                                  " of ", renders, " calls, first: ")))
      << err;
  EXPECT_TRUE(absl::StrContains(err, "--max_concurrent_renders")) << err;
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
  options_.connection.server = dead + "," + server_->address();
  options_.target = target_;
  options_.out = (dir_ / "r.json").string();
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(client::RunRetarget(options_, {source_}), 0) << "call " << i;
  }
}

}  // namespace
}  // namespace transmomo::testing
