// Keypoint files sent as bytes (KeypointFile: the *_file fields of Encode, Retarget, RenderView
// and CreateActor) over gRPC, against a random-weights model: for every format the CLI reads
// (OpenPose folders as tar and zip archives), the server's answer to the file is the answer to
// the sequence the CLI's reader makes of the same file (a test per format); the fields are checked
// by name (both or neither given, an empty or oversized file, bad options), a file the readers
// refuse is INVALID_ARGUMENT naming the field and the file, and a POSE_KEYPOINT source of
// normalized coordinates says so.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "client/cli/clip_io.h"
#include "formats/file_io.h"
#include "formats/npy_writer.h"
#include "proto/wire/keypoint_clip_wire.h"
#include "tests/formats/keypoint_documents.h"
#include "tests/server/shared_server_test.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

using formats::testing::CocoResultsDocument;
using formats::testing::MediaPipeDocument;
using formats::testing::OpenPoseFrameDocument;
using formats::testing::OurJsonDocument;
using formats::testing::PoseKeypointDocument;

struct FormatCase {
  const char* name;           // the file's name
  std::string content;        // its bytes
  int width = 0, height = 0;  // for formats without a frame
};

std::string NpyDocument() {
  formats::KeypointClip clip;
  clip.width = 640, clip.height = 480, clip.fps = 30, clip.frames = 12;
  const v1::KeypointSequence dancer = MakeSequence(Figure::kDancer, 12);
  clip.data.assign(dancer.data().begin(), dancer.data().end());
  const std::string path = (MakeTempDir() / "dancer.npy").string();
  EXPECT_TRUE(formats::WriteNpy(clip, path).ok());
  return *formats::ReadFileBytes(path);
}

class FileInputTest : public SharedServerTest {
 protected:
  // The sequence the CLI reads from the case's file (client::LoadClip).
  static v1::KeypointSequence AsTheCliReadsIt(const FormatCase& c) {
    const std::string path = (MakeTempDir() / c.name).string();
    WriteFile(path, c.content);
    client::LoadOptions load;
    load.width = c.width, load.height = c.height;
    auto clip = client::LoadClip(path, load);
    EXPECT_TRUE(clip.ok()) << clip.status();
    v1::KeypointSequence seq;
    if (clip.ok()) ClipToProto(*clip, &seq);
    return seq;
  }
  static v1::KeypointFile FileOf(const FormatCase& c) {
    v1::KeypointFile f;
    f.set_content(c.content);
    f.set_name(c.name);
    f.set_width(c.width);
    f.set_height(c.height);
    return f;
  }
  template <typename Req, typename Resp>
  static grpc::Status Send(grpc::Status (v1::Retargeter::Stub::*rpc)(grpc::ClientContext*,
                                                                     const Req&, Resp*),
                           const Req& req, Resp* resp) {
    auto stub = server_->stub();
    return Call(stub.get(), rpc, req, resp);
  }

  // Encode of the file and of the CLI's sequence: the same codes and cleaning.
  static void ExpectEncodeAlike(const FormatCase& c) {
    v1::EncodeRequest by_file, by_sequence;
    *by_file.mutable_sequence_file() = FileOf(c);
    *by_sequence.mutable_sequence() = AsTheCliReadsIt(c);
    v1::EncodeResponse a, b;
    const grpc::Status sa = Send(&v1::Retargeter::Stub::Encode, by_file, &a);
    const grpc::Status sb = Send(&v1::Retargeter::Stub::Encode, by_sequence, &b);
    ASSERT_TRUE(sa.ok()) << c.name << ": " << sa.error_message();
    ASSERT_TRUE(sb.ok()) << c.name << ": " << sb.error_message();
    EXPECT_EQ(a.codes().SerializeAsString(), b.codes().SerializeAsString()) << c.name;
    EXPECT_EQ(a.cleaning().SerializeAsString(), b.cleaning().SerializeAsString()) << c.name;
  }
};

TEST_F(FileInputTest, OurJsonFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"ours.json", OurJsonDocument(12)});
}
TEST_F(FileInputTest, PoseKeypointFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"dance.pose.json", PoseKeypointDocument(12)});
}
TEST_F(FileInputTest, CocoResultsFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"coco.json", CocoResultsDocument(12), 640, 480});
}
TEST_F(FileInputTest, CocoWholeBodyFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"wholebody.json", CocoResultsDocument(12, true), 1280, 720});
}
TEST_F(FileInputTest, MediaPipeFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"mediapipe.json", MediaPipeDocument(12)});
}
TEST_F(FileInputTest, OpenPoseFrameFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"still_000000000000_keypoints.json", OpenPoseFrameDocument(60), 640, 480});
}
TEST_F(FileInputTest, NumpyFileIsServedAsTheCliReadsIt) {
  ExpectEncodeAlike({"dancer.npy", NpyDocument(), 640, 480});
}

// Tar and zip archives of an OpenPose folder against the folder itself, as the CLI reads it.
TEST_F(FileInputTest, OpenPoseArchivesAreServedAsTheCliReadsTheFolder) {
  const std::string dir = (MakeTempDir() / "clip").string();
  std::vector<std::pair<std::string, std::string>> files;
  for (int t = 0; t < 12; ++t) {
    const std::string name = "clip_" + std::to_string(t) + "_keypoints.json";
    WriteFile(dir + "/" + name, OpenPoseFrameDocument(50 + 3 * t));
    files.emplace_back("clip/" + name, OpenPoseFrameDocument(50 + 3 * t));
  }
  client::LoadOptions load;
  load.width = 640, load.height = 480;
  auto folder = client::LoadClip(dir, load);
  ASSERT_TRUE(folder.ok()) << folder.status();
  v1::RetargetRequest by_sequence;
  ClipToProto(*folder, by_sequence.mutable_source());
  *by_sequence.mutable_target_sequence() = MakeSequence(Figure::kWalker, 20);
  v1::RetargetResponse want;
  const grpc::Status sw = Send(&v1::Retargeter::Stub::Retarget, by_sequence, &want);
  ASSERT_TRUE(sw.ok()) << sw.error_message();
  for (const FormatCase& c :
       {FormatCase{"clip.tar", formats::testing::TarArchive(files), 640, 480},
        FormatCase{"clip.zip", formats::testing::ZipArchive(files), 640, 480}}) {
    v1::RetargetRequest by_file = by_sequence;
    by_file.clear_source();
    *by_file.mutable_source_file() = FileOf(c);
    v1::RetargetResponse got;
    const grpc::Status s = Send(&v1::Retargeter::Stub::Retarget, by_file, &got);
    ASSERT_TRUE(s.ok()) << c.name << ": " << s.error_message();
    EXPECT_EQ(got.joints2d().SerializeAsString(), want.joints2d().SerializeAsString()) << c.name;
    EXPECT_EQ(got.whole_body().SerializeAsString(), want.whole_body().SerializeAsString())
        << c.name;
    EXPECT_FALSE(got.source_normalized());
  }
}

// Every *_file field, the target of a retarget and RenderView's input included.
TEST_F(FileInputTest, EveryFileFieldIsRead) {
  const v1::KeypointFile dance = FileOf({"dance.pose.json", PoseKeypointDocument(12)});
  const v1::KeypointFile still = FileOf({"still.json", OurJsonDocument(1)});
  v1::RetargetRequest retarget;
  *retarget.mutable_source_file() = dance;
  *retarget.mutable_target_file() = still;
  v1::RetargetResponse r;
  grpc::Status s = Send(&v1::Retargeter::Stub::Retarget, retarget, &r);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(r.joints2d().frames(), 12);
  EXPECT_EQ(r.joints2d().width(), 640);  // the target's frame
  v1::CreateActorRequest create;
  create.set_actor_id("from-a-file");
  *create.mutable_sequence_file() = still;
  v1::CreateActorResponse created;
  s = Send(&v1::Retargeter::Stub::CreateActor, create, &created);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(created.profile().frames(), 1);
  v1::RenderViewRequest render;
  *render.mutable_sequence_file() = dance;
  render.set_width(64), render.set_height(64);
  std::vector<v1::RenderViewResponse> frames;
  auto stub = server_->stub();
  s = RenderAll(stub.get(), render, &frames);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(frames.size(), 12u);
}

// ComfyUI's OpenPose node writes coordinates normalized to the canvas.
TEST_F(FileInputTest, ANormalizedPoseKeypointSourceSaysSo) {
  nlohmann::json frames = nlohmann::json::array();
  for (int t = 0; t < 12; ++t) {
    nlohmann::json pose = nlohmann::json::array();
    for (float v : formats::testing::Figure(18, 0.3f + 0.005f * t, 0.1f, 0.002f)) pose.push_back(v);
    frames.push_back({{"people", {{{"pose_keypoints_2d", pose}}}},
                      {"canvas_width", 512},
                      {"canvas_height", 768}});
  }
  v1::RetargetRequest req;
  *req.mutable_source_file() = FileOf({"openpose-node.json", frames.dump()});
  *req.mutable_target_sequence() = MakeSequence(Figure::kWalker, 1);
  v1::RetargetResponse resp;
  const grpc::Status s = Send(&v1::Retargeter::Stub::Retarget, req, &resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(resp.source_normalized());
}

TEST_F(FileInputTest, BadFilesAndFieldsAreRefusedByName) {
  auto encode = [](const v1::EncodeRequest& req) {
    v1::EncodeResponse resp;
    return Send(&v1::Retargeter::Stub::Encode, req, &resp);
  };
  auto expect_refused = [&](const v1::EncodeRequest& req, const std::string& start) {
    const grpc::Status s = encode(req);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
    EXPECT_TRUE(absl::StartsWith(s.error_message(), start)) << s.error_message();
  };
  v1::EncodeRequest req;
  expect_refused(req, "sequence: required");
  *req.mutable_sequence() = MakeSequence(Figure::kDancer, 12);
  *req.mutable_sequence_file() = FileOf({"ours.json", OurJsonDocument(12)});
  expect_refused(req, "set sequence or sequence_file, not both");
  req.clear_sequence();
  req.mutable_sequence_file()->set_content("");
  expect_refused(req, "sequence_file.content: empty");
  req.mutable_sequence_file()->set_content("\x89PNG\r\n\x1a\n");
  expect_refused(req, "sequence_file: ours.json: not valid JSON (");
  req.mutable_sequence_file()->set_content(OurJsonDocument(12));
  req.mutable_sequence_file()->set_person(-1);
  expect_refused(req, "sequence_file.person: -1 is outside [0, 100)");
  req.mutable_sequence_file()->set_person(0);
  req.mutable_sequence_file()->set_fps(1e9);
  expect_refused(req, "sequence_file.fps: ");
  req.mutable_sequence_file()->set_fps(0);
  req.mutable_sequence_file()->set_layout(static_cast<v1::JointLayout>(99));
  expect_refused(req, "sequence_file.layout: unknown value 99");
  req.mutable_sequence_file()->set_layout(v1::JOINT_LAYOUT_UNSPECIFIED);
  req.mutable_sequence_file()->set_format(static_cast<v1::KeypointFileFormat>(99));
  expect_refused(req, "sequence_file.format: unknown value 99");
  // A named format goes to its reader: our JSON named POSE_KEYPOINT gets that reader's error.
  req.mutable_sequence_file()->set_format(v1::KEYPOINT_FILE_FORMAT_POSE_KEYPOINT);
  expect_refused(req, "sequence_file: ours.json: ");
  req.mutable_sequence_file()->set_format(v1::KEYPOINT_FILE_FORMAT_TRANSMOMO_JSON);
  ASSERT_TRUE(encode(req).ok());
  req.mutable_sequence_file()->set_format(v1::KEYPOINT_FILE_FORMAT_UNSPECIFIED);
  req.mutable_sequence_file()->set_name("");
  req.mutable_sequence_file()->set_content(R"({"frames": 3})");
  expect_refused(req, "sequence_file: the file: ");
  ASSERT_TRUE(encode([] {
                v1::EncodeRequest ok;
                ok.mutable_sequence_file()->set_content(OurJsonDocument(12));
                return ok;
              }())
                  .ok());
}

// A file over the server's file limit is refused before it is read.
TEST(FileInputLimitTest, AFileOverTheLimitIsRefused) {
  server::ServerOptions options = TestServerOptions(MakeTestModelFile());
  options.limits.max_file_bytes = 1 << 20;
  TestServer server(options);
  v1::EncodeRequest req;
  req.mutable_sequence_file()->set_content(std::string((1 << 20) + 1, ' '));
  v1::EncodeResponse resp;
  auto stub = server.stub();
  const grpc::Status s = Call(stub.get(), &v1::Retargeter::Stub::Encode, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(s.error_message(),
            "sequence_file.content: 1048577 bytes, over the server's limit "
            "of 1048576 bytes per file");
}

// With the default limits: a file over --max_file_bytes (32 MiB) is INVALID_ARGUMENT, and a
// 64 MiB one, over the message limit (--max_message_bytes, 64 MiB), is refused by gRPC.
TEST_F(FileInputTest, LargeFilesAreRefusedWithTheLimitThatStoppedThem) {
  v1::EncodeRequest req;
  req.mutable_sequence_file()->set_content(std::string(40 << 20, ' '));
  v1::EncodeResponse resp;
  grpc::Status s = Send(&v1::Retargeter::Stub::Encode, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StrContains(s.error_message(), "over the server's limit of 33554432"))
      << s.error_message();
  req.mutable_sequence_file()->set_content(std::string(64 << 20, ' '));
  s = Send(&v1::Retargeter::Stub::Encode, req, &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_TRUE(absl::StrContains(s.error_message(), "larger than max")) << s.error_message();
}

}  // namespace
}  // namespace transmomo::testing
