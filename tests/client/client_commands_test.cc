// The CLI's commands end to end against an in-process server (random-weights model): the
// videos (side-by-side, turntable, interpolate) open again with OpenCV with the right frame
// count and size, a retarget written as .npy / an OpenPose folder reads back to the same
// sequence as its JSON output, and --method lifted reaches the server (retarget, render,
// side-by-side) and is refused where it cannot apply; `people` lists a file's tracked people.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/proto_json.h"
#include "formats/openpose_reader.h"
#include "formats/transmomo_json.h"
#include "tests/formats/keypoint_documents.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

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
    connection_.server = server_->address();
    retarget_.input.quiet = true;
    output_.quiet = true;
    bench_.quiet = true;
    output_.panel_width = 120;
    output_.panel_height = 160;
  }

  // Each command's options from the fixture's groups, as cli_flags.h fills them from the flags.
  client::RetargetCommand Retarget() const { return {connection_, retarget_, output_}; }
  client::RenderCommand Render() const { return {connection_, retarget_, render_, output_}; }
  client::ConvertCommand Convert() const { return {retarget_.input, output_}; }
  client::VideoCommand Video() const { return {connection_, retarget_, output_, views_, steps_}; }
  client::BenchCommand Bench() const { return {connection_, retarget_, bench_}; }

  // RunBench's exit code and its stdout, parsed (the bench with --json).
  std::pair<int, nlohmann::json> RunBenchForJson() const {
    ::testing::internal::CaptureStdout();
    const int rc = client::RunBench(Bench(), {source_});
    const std::string out = ::testing::internal::GetCapturedStdout();
    return {rc, nlohmann::json::parse(out)};
  }

  // The ids of the actors the server stores.
  std::vector<std::string> StoredActors() const {
    auto stub = server_->stub();
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::ListActorsResponse list;
    EXPECT_TRUE(stub->ListActors(&ctx, v1::ListActorsRequest(), &list).ok());
    std::vector<std::string> ids;
    for (const auto& actor : list.actors()) ids.push_back(actor.actor_id());
    return ids;
  }

  std::string WriteClip(const std::string& name, const v1::KeypointSequence& seq) {
    const std::string path = (dir_ / name).string();
    EXPECT_TRUE(
        client::WriteTextFile(path, formats::TransmomoJson(KeypointClipFromProto(seq)).dump())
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
  client::ClientOptions connection_;
  client::RetargetOptions retarget_;
  client::OutputOptions output_;
  client::RenderOptions render_;
  client::BenchOptions bench_;
  int views_ = 8, steps_ = 3;
};

TEST_F(ClientCommandsTest, SideBySideHasThreePanelsAndTheResultsLength) {
  retarget_.target = target_;
  output_.path = (dir_ / "side.mp4").string();
  ASSERT_EQ(client::RunVideo(Video(), {"side-by-side", source_}), 0);
  const VideoFacts v = Inspect(output_.path);
  EXPECT_EQ(v.frames, 40);  // the result's length (the 50-frame target is cut)
  EXPECT_EQ(v.width, 3 * 120);
  EXPECT_EQ(v.height, 160);
}

// The still | dance | transmomo | MusePose rule panels, drawn OpenPose-style (black panels).
TEST_F(ClientCommandsTest, VersusRuleHasFourOpenPosePanelsOnAOneFrameStill) {
  retarget_.target = WriteClip("still.json", MakeSequence(Figure::kWalker, 1));
  output_.path = (dir_ / "versus.mp4").string();
  ASSERT_EQ(client::RunVideo(Video(), {"versus-rule", source_}), 0);
  const VideoFacts v = Inspect(output_.path);
  EXPECT_EQ(v.frames, 40);  // the dance's length
  EXPECT_EQ(v.width, 4 * 120);
  EXPECT_EQ(v.height, 160);
  cv::VideoCapture cap(output_.path);
  cv::Mat frame;
  ASSERT_TRUE(cap.read(frame));
  for (int panel = 0; panel < 4; ++panel) {
    const cv::Vec3b corner = frame.at<cv::Vec3b>(150, panel * 120 + 4);
    EXPECT_LT(corner[0] + corner[1] + corner[2], 60) << "panel " << panel << " is not black";
  }
  retarget_.target.clear();
  retarget_.actor = "anyone";
  EXPECT_EQ(client::RunVideo(Video(), {"versus-rule", source_}), 1) << "needs --target";
}

// POSE_KEYPOINT in (normalized, as ComfyUI's OpenPose node writes), POSE_KEYPOINT out:
// normalized to the target's canvas, one frame per source frame, the canvas the target's.
TEST_F(ClientCommandsTest, RetargetWritesPoseKeypointNormalizedLikeItsInput) {
  formats::KeypointClip dance = KeypointClipFromProto(MakeBody25Sequence(Figure::kDancer, 30));
  dance.normalized_input = true;
  const std::string dance_path = (dir_ / "dance.pose.json").string();
  ASSERT_TRUE(client::WritePoseKeypoint(dance, dance_path).ok());
  v1::KeypointSequence still = MakeSequence(Figure::kWalker, 1);
  still.set_width(900);
  still.set_height(700);
  retarget_.target = WriteClip("still.json", still);
  output_.path = (dir_ / "out.pose.json").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {dance_path}), 0);
  auto out = client::LoadClip(output_.path, {});
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_TRUE(out->normalized_input);
  EXPECT_EQ(out->frames, 30);
  EXPECT_EQ(out->width, 900);
  EXPECT_EQ(out->height, 700);
  EXPECT_EQ(out->layout, formats::KeypointLayout::kCoco18);
  auto raw = client::ReadJsonFile(output_.path);
  ASSERT_TRUE(raw.ok());
  for (float v : (*raw)[0]["people"][0]["pose_keypoints_2d"].get<std::vector<float>>()) {
    EXPECT_LE(std::abs(v), 1.0f) << "the file holds normalized coordinates";
  }
  // The same retarget in pixels when the input was in pixels (LoadClip reads both as pixels).
  dance.normalized_input = false;
  ASSERT_TRUE(client::WritePoseKeypoint(dance, dance_path).ok());
  ASSERT_EQ(client::RunRetarget(Retarget(), {dance_path}), 0);
  auto pixels = client::LoadClip(output_.path, {});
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
  views_ = 6;
  output_.path = (dir_ / "turn.avi").string();
  ASSERT_EQ(client::RunVideo(Video(), {"turntable", source_}), 0);
  const VideoFacts v = Inspect(output_.path);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 4 * 120);  // 4 columns, 2 rows
  EXPECT_EQ(v.height, 2 * 160);
}

TEST_F(ClientCommandsTest, InterpolateGridCutsToTheShorterClip) {
  steps_ = 3;
  output_.path = (dir_ / "grid.mp4").string();
  ASSERT_EQ(client::RunVideo(Video(), {"interpolate", source_, target_}), 0);
  const VideoFacts v = Inspect(output_.path);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 3 * 120);
  EXPECT_EQ(v.height, 3 * 160);
}

TEST_F(ClientCommandsTest, VideoRefusesANonVideoOutAndLeavesNothing) {
  retarget_.target = target_;
  output_.path = (dir_ / "side.gif").string();
  EXPECT_EQ(client::RunVideo(Video(), {"side-by-side", source_}), 1);
  EXPECT_FALSE(fs::exists(output_.path));
  output_.path = (dir_ / "side.mp4").string();
  EXPECT_EQ(client::RunVideo(Video(), {"side-by-side"}), 2);  // usage
  retarget_.target = (dir_ / "missing.json").string();
  EXPECT_EQ(client::RunVideo(Video(), {"side-by-side", source_}), 1);
  EXPECT_FALSE(fs::exists(output_.path));
}

TEST_F(ClientCommandsTest, RetargetOutputsReadBackAlike) {
  retarget_.target = target_;
  output_.path = (dir_ / "result.json").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0);
  output_.path = (dir_ / "result.npy").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0);
  output_.path = (dir_ / "result_openpose").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0);

  client::LoadOptions load;
  load.width = 640, load.height = 480, load.fps = 30;
  auto json = client::LoadClip((dir_ / "result.json").string(), load);
  auto npy = client::LoadClip((dir_ / "result.npy").string(), load);
  auto openpose = client::LoadClip((dir_ / "result_openpose").string(), load);
  ASSERT_TRUE(json.ok()) << json.status();
  ASSERT_TRUE(npy.ok()) << npy.status();
  ASSERT_TRUE(openpose.ok()) << openpose.status();
  const formats::KeypointClip a = formats::ToOurJoints(*json), b = formats::ToOurJoints(*npy),
                              c = formats::ToOurJoints(*openpose);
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
  retarget_.target = source_;
  retarget_.method = "lifted";
  retarget_.cleaning.smoothing = "off";  // the points as detected: the source comes back as it is
  output_.path = (dir_ / "lifted.json").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0);
  auto json = client::ReadJsonFile(output_.path);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(json->at("method"), "lifted");
  client::LoadOptions load;
  auto result = client::LoadClip(output_.path, load);
  auto source = client::LoadClip(source_, load);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_TRUE(source.ok()) << source.status();
  ASSERT_EQ(result->frames, 40);
  ASSERT_EQ(result->data.size(), source->data.size());
  auto max_diff = [&](const formats::KeypointClip& a) {
    float m = 0;
    for (size_t i = 0; i < a.data.size(); i += 3) {
      const int joint = static_cast<int>(i / 3 % 15);
      if (joint == 1 || joint == 8) continue;  // neck, mid-hip: recomputed by the cleaning
      for (int d = 0; d < 2; ++d) m = std::max(m, std::abs(a.data[i + d] - source->data[i + d]));
    }
    return m;
  };
  EXPECT_LT(max_diff(*result), 2e-3f);

  retarget_.method = "decoder";
  output_.path = (dir_ / "decoder.json").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0);
  json = client::ReadJsonFile(output_.path);
  ASSERT_TRUE(json.ok()) << json.status();
  EXPECT_EQ(json->at("method"), "decoder");
  auto decoded = client::LoadClip(output_.path, load);
  ASSERT_TRUE(decoded.ok());
  EXPECT_GT(max_diff(*decoded), 1.f);
}

TEST_F(ClientCommandsTest, MethodLiftedRendersAndMakesASideBySide) {
  retarget_.target = target_;
  retarget_.method = "lifted";
  output_.path = (dir_ / "frames").string();
  render_.width = 64, render_.height = 48;
  ASSERT_EQ(client::RunRender(Render(), {source_}), 0);
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "000039.png"));
  EXPECT_FALSE(fs::exists(dir_ / "frames" / "000040.png"));
  output_.path = (dir_ / "side.mp4").string();
  ASSERT_EQ(client::RunVideo(Video(), {"side-by-side", source_}), 0);
  const VideoFacts v = Inspect(output_.path);
  EXPECT_EQ(v.frames, 40);
  EXPECT_EQ(v.width, 3 * 120);
}

TEST_F(ClientCommandsTest, MethodLiftedIsRefusedWhereItCannotApply) {
  retarget_.target = target_;
  output_.path = (dir_ / "r.json").string();
  retarget_.method = "sideways";  // not a method
  EXPECT_EQ(client::RunRetarget(Retarget(), {source_}), 1);
  retarget_.method = "lifted";
  retarget_.view = "target";  // the server: it keeps the source's view
  EXPECT_EQ(client::RunRetarget(Retarget(), {source_}), 1);
  retarget_.view = "source";  // the one view it has
  EXPECT_EQ(client::RunRetarget(Retarget(), {source_}), 0);
  retarget_.view.clear();
  output_.path = (dir_ / "turn.mp4").string();  // a turntable turns: not with lifted limbs
  EXPECT_EQ(client::RunVideo(Video(), {"turntable", source_}), 1);
  EXPECT_FALSE(fs::exists(output_.path));
  retarget_.target.clear();  // a plain render is no retarget
  output_.path = (dir_ / "frames").string();
  EXPECT_EQ(client::RunRender(Render(), {source_}), 2);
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
  connection_.server = "127.0.0.1:1";  // nothing listens there
  output_.path = (dir_ / "walker.npy").string();
  ASSERT_EQ(client::RunConvert(Convert(), {target_}), 0);
  output_.path = (dir_ / "walker.avi").string();
  ASSERT_EQ(client::RunVideo(Video(), {"skeleton", target_}), 0);
  EXPECT_EQ(Inspect(output_.path).frames, 50);
  client::LoadOptions load;
  load.width = 640, load.height = 480;
  auto back = client::LoadClip((dir_ / "walker.npy").string(), load);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->frames, 50);
}

// `people` (local): a POSE_KEYPOINT file of two dancers, the second entering at frame 10 and
// larger, lists both tracks with their frames; --person follows the first frame's people.
TEST_F(ClientCommandsTest, PeopleListsEveryTrackWithItsFrames) {
  connection_.server = "127.0.0.1:1";  // nothing listens there
  nlohmann::json frames = nlohmann::json::array();
  for (int t = 0; t < 30; ++t) {
    nlohmann::json people = {{{"pose_keypoints_2d", formats::testing::Triples(18, 100 + t, 50)}}};
    if (t >= 10) {
      std::vector<float> big = formats::testing::Figure(18, 400 - t, 60, 1.3f);
      people.push_back({{"pose_keypoints_2d", big}});
    }
    frames.push_back({{"people", people}, {"canvas_width", 720}, {"canvas_height", 960}});
  }
  const std::string path = (dir_ / "duet.pose.json").string();
  std::ofstream(path) << frames.dump();
  client::PeopleCommand o{retarget_.input};
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(client::RunPeople(o, {path}), 0);
  const nlohmann::json j = nlohmann::json::parse(::testing::internal::GetCapturedStdout());
  EXPECT_EQ(j["frames"], 30);
  EXPECT_EQ(j["multi_person_frames"], 20);
  EXPECT_EQ(j["followed_person"], 0);
  ASSERT_EQ(j["people"].size(), 2u) << j.dump();
  EXPECT_EQ(j["people"][0]["first_frame"], 0);
  EXPECT_EQ(j["people"][0]["seen_frames"], 30);
  EXPECT_EQ(j["people"][1]["track"], 1);
  EXPECT_EQ(j["people"][1]["first_frame"], 10);
  EXPECT_EQ(j["people"][1]["last_frame"], 29);
  EXPECT_EQ(j["people"][1]["seen_frames"], 20);
  EXPECT_EQ(client::RunPeople(o, {}), 2);  // a usage error
}

// retarget --scene on an OpenPose folder of a duet: every person in every output, each where
// they stood; --targets by track order or by name; the flags that do not fit a scene refused.
TEST_F(ClientCommandsTest, RetargetSceneWritesEveryPersonWhereTheyStood) {
  const fs::path duet = dir_ / "duet";
  fs::create_directories(duet);
  const v1::KeypointSequence dancer = MakeBody25Sequence(Figure::kDancer, 24);
  for (int f = 0; f < 24; ++f) {
    std::vector<float> a(dancer.data().begin() + f * 75, dancer.data().begin() + (f + 1) * 75);
    std::vector<float> b = a;
    for (size_t i = 0; i < b.size(); i += 3) b[i] += 500;  // the same dance, 500 px to the right
    const nlohmann::json frame = {
        {"people", {{{"pose_keypoints_2d", a}}, {{"pose_keypoints_2d", b}}}}};
    std::ofstream((duet / ("duet_" + std::to_string(f) + "_keypoints.json")).string())
        << frame.dump();
  }
  retarget_.input.width = 1280, retarget_.input.height = 720;
  retarget_.scene = true;
  retarget_.target = target_;
  output_.path = (dir_ / "scene_out").string() + "/";
  ASSERT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 0);
  formats::ReadOptions every;
  every.every_person = true;
  auto back = formats::ReadOpenPoseFolder(output_.path, every);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->frames, 24);
  ASSERT_EQ(back->everyone.size(), 2u);
  const float hip0 = back->everyone[0].data[8 * 3], hip1 = back->everyone[1].data[8 * 3];
  EXPECT_NEAR(hip1 - hip0, 500, 3);  // where they stood

  // Named tracks, into our JSON: only track 1, track 0 left out.
  retarget_.target.clear();
  retarget_.targets = "1=" + target_;
  output_.path = (dir_ / "scene.json").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 0);
  auto j = client::ReadJsonFile(output_.path);
  ASSERT_TRUE(j.ok()) << j.status();
  EXPECT_EQ((*j)["format"], "transmomo.scene/1");
  ASSERT_EQ((*j)["people"].size(), 1u);
  EXPECT_EQ((*j)["people"][0]["track"], 1);
  EXPECT_EQ((*j)["left_out"][0]["track"], 0);

  // Rendered with everyone: one OpenPose frame per source frame.
  retarget_.targets.clear();
  retarget_.target = target_;
  output_.path = (dir_ / "scene_frames").string();
  render_.format = "openpose";
  ASSERT_EQ(client::RunRender(Render(), {duet.string()}), 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(output_.path), fs::directory_iterator()), 24);
  retarget_.target.clear();
  retarget_.targets = target_;

  // What does not fit a scene.
  retarget_.targets = "x=" + target_;
  EXPECT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 1);
  retarget_.targets = target_ + "," + target_ + "," + target_;  // 3 targets for 2 people
  EXPECT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 1);
  retarget_.targets = target_;
  retarget_.view = "source";
  EXPECT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 1);
  retarget_.view.clear();
  output_.path = (dir_ / "scene.npy").string();
  EXPECT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 2);  // .npy holds one person
  EXPECT_FALSE(fs::exists(output_.path));
  // Videos: the retarget alone, and the source beside it, everyone in one panel each.
  output_.path = (dir_ / "scene.mp4").string();
  ASSERT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 0);
  EXPECT_EQ(Inspect(output_.path).frames, 24);
  output_.path = (dir_ / "scene-side-by-side.mp4").string();
  ASSERT_EQ(client::RunVideo(Video(), {"side-by-side", duet.string()}), 0);
  const VideoFacts both = Inspect(output_.path);
  EXPECT_EQ(both.frames, 24);
  EXPECT_EQ(both.width, 2 * output_.panel_width);
  EXPECT_EQ(client::RunVideo(Video(), {"turntable", duet.string()}), 2);
  retarget_.scene = false;
  output_.path = (dir_ / "one.json").string();
  EXPECT_EQ(client::RunRetarget(Retarget(), {duet.string()}), 2);  // --targets without --scene
}

TEST_F(ClientCommandsTest, BenchSummarizesFailuresOneLinePerMethodAndCode) {
  // A server that refuses every RenderView (no render slots): each one fails the same way.
  server::ServerOptions refusing = TestServerOptions(*model_);
  refusing.limits.max_concurrent_renders = 0;
  TestServer other(refusing);
  connection_.server = other.address();
  bench_.quiet = false;
  bench_.callers = 2;
  bench_.calls = 20;
  bench_.mix = "retarget=1,render=1";
  retarget_.target = target_;
  bench_.json = true;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int rc = client::RunBench(Bench(), {source_});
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
  bench_.callers = 2;
  bench_.calls = 24;
  retarget_.target = target_;
  bench_.json = true;
  const auto [rc, j] = RunBenchForJson();
  ASSERT_EQ(rc, 0) << j;
  EXPECT_EQ(j["calls"], 24);
  EXPECT_EQ(j["ok"], 24);
  EXPECT_TRUE(j["errors"].empty());
  EXPECT_GT(j["latency_ms"]["p99"].get<double>(), 0);
  EXPECT_GE(j["latency_ms"]["p99"].get<double>(), j["latency_ms"]["p50"].get<double>());
  int64_t by_method = 0;
  for (const auto& [name, m] : j["by_method"].items()) by_method += m["calls"].get<int64_t>();
  EXPECT_EQ(by_method, 24);
  EXPECT_TRUE(StoredActors().empty()) << "the bench actor is gone afterwards";
}

// --actor: every caller retargets onto the stored actor, which the bench leaves in place.
TEST_F(ClientCommandsTest, BenchOntoAStoredActorKeepsIt) {
  client::ActorCommand create;
  create.connection = connection_;
  create.input.quiet = create.output.quiet = true;
  create.output.path = (dir_ / "actor.json").string();
  ASSERT_EQ(client::RunActor(create, {"create", "bench-target", target_}), 0);
  retarget_.actor = "bench-target";
  bench_.callers = 2;
  bench_.calls = 8;
  bench_.mix = "retarget=1,actor=1";
  bench_.json = true;
  const auto [rc, j] = RunBenchForJson();
  ASSERT_EQ(rc, 0) << j;
  EXPECT_EQ(j["calls"], 8);
  EXPECT_EQ(j["ok"], 8);
  EXPECT_EQ(StoredActors(), std::vector<std::string>{"bench-target"});
  retarget_.target = target_;  // both: a usage error
  EXPECT_EQ(client::RunBench(Bench(), {source_}), 2);
  retarget_.target.clear();
  retarget_.actor = "nobody";  // an actor that does not exist: every retarget fails
  EXPECT_EQ(client::RunBench(Bench(), {source_}), 1);
  EXPECT_EQ(client::RunActor(create, {"delete", "bench-target"}), 0);  // as the other tests expect
}

TEST_F(ClientCommandsTest, BenchRefusesBadOptions) {
  bench_.calls = 5;
  bench_.mix = "retarget=1,teleport=2";
  EXPECT_EQ(client::RunBench(Bench(), {source_}), 1);
  bench_.mix = "retarget=1";
  bench_.seconds = 1;  // both --seconds and --calls
  EXPECT_EQ(client::RunBench(Bench(), {source_}), 2);
}

// A replica list with a dead address: round robin and retries still answer every call.
TEST_F(ClientCommandsTest, DeadReplicaIsAbsorbedByRetries) {
  const std::string dead = "127.0.0.1:1";  // nothing listens on port 1
  connection_.server = dead + "," + server_->address();
  retarget_.target = target_;
  output_.path = (dir_ / "r.json").string();
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(client::RunRetarget(Retarget(), {source_}), 0) << "call " << i;
  }
}

}  // namespace
}  // namespace transmomo::testing
