// formats/keypoint_file.h: every format read from its bytes gives the same clip as read from its
// file (the CLI's path), one test per format: our JSON, POSE_KEYPOINT, COCO and COCO-WholeBody
// results, MediaPipe, one OpenPose frame file, an OpenPose folder against a tar archive of its
// frame files (tar: ustar, pax and GNU long names; zip: deflated and stored), and NumPy; and
// bytes that are none of them, or a damaged archive, refused with what is wrong.
#include "formats/keypoint_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "formats/file_io.h"
#include "formats/npy_writer.h"
#include "formats/tar_archive.h"
#include "tests/formats/keypoint_documents.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats::testing {
namespace {

void ExpectSameClip(const KeypointClip& a, const KeypointClip& b) {
  auto scalars = [](const KeypointClip& c) {
    return std::make_tuple(static_cast<int>(c.layout), c.width, c.height, c.fps, c.frames,
                           c.face_points, c.normalized_input, c.untracked_frames,
                           c.multi_person_frames);
  };
  EXPECT_EQ(scalars(a), scalars(b));  // layout, frame, rate, frames, face, normalized, counters
  for (auto [x, y] : {std::pair{&a.data, &b.data}, std::pair{&a.hand_left, &b.hand_left},
                      std::pair{&a.hand_right, &b.hand_right}, std::pair{&a.face, &b.face}}) {
    EXPECT_EQ(*x, *y);
  }
}

// The clip of `name` (holding `bytes`) read from its file, checked against the same bytes
// parsed, and returned.
KeypointClip ReadBothWays(const std::string& name, const std::string& bytes,
                          const ReadOptions& options = {}) {
  const std::string dir = MakeTempDir().string();
  const std::string path = dir + "/" + name;
  WriteFile(path, bytes);
  absl::StatusOr<KeypointClip> from_file = ReadKeypointFile(path, options);
  absl::StatusOr<KeypointClip> from_bytes = ParseKeypointBytes(bytes, name, options);
  EXPECT_TRUE(from_file.ok()) << from_file.status();
  EXPECT_TRUE(from_bytes.ok()) << from_bytes.status();
  if (!from_file.ok() || !from_bytes.ok()) return {};
  ExpectSameClip(*from_bytes, *from_file);
  return *from_bytes;
}

TEST(KeypointFileTest, OurJsonFromBytesIsTheFilesClip) {
  const KeypointClip clip = ReadBothWays("ours.json", OurJsonDocument(2));
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco17);
  EXPECT_EQ(clip.frames, 2);
}

TEST(KeypointFileTest, PoseKeypointFromBytesIsTheFilesClip) {
  const KeypointClip clip = ReadBothWays("dance.pose.json", PoseKeypointDocument(3));
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco18);
  EXPECT_EQ(clip.frames, 3);
  EXPECT_EQ(clip.face_points, 70);
}

TEST(KeypointFileTest, CocoResultsFromBytesAreTheFilesClip) {
  const KeypointClip clip = ReadBothWays("coco.json", CocoResultsDocument(2));
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco17);
}

TEST(KeypointFileTest, CocoWholeBodyFromBytesIsTheFilesClip) {
  const KeypointClip clip = ReadBothWays("wholebody.json", CocoResultsDocument(2, true));
  EXPECT_EQ(clip.layout, KeypointLayout::kBody25);
  EXPECT_FALSE(clip.hand_left.empty());
}

TEST(KeypointFileTest, MediaPipeFromBytesIsTheFilesClip) {
  const KeypointClip clip = ReadBothWays("mediapipe.json", MediaPipeDocument(2));
  EXPECT_EQ(clip.layout, KeypointLayout::kMediaPipe33);
  EXPECT_EQ(clip.fps, 60);
}

TEST(KeypointFileTest, OneOpenPoseFrameFromBytesIsTheFilesClip) {
  ReadOptions options;
  options.width = 640, options.height = 480;
  const KeypointClip clip =
      ReadBothWays("still_000000000000_keypoints.json", OpenPoseFrameDocument(50), options);
  EXPECT_EQ(clip.frames, 1);
  EXPECT_EQ(clip.hand_left.size(), 21u * 3);
}

TEST(KeypointFileTest, AnOpenPoseFolderAndATarOfItsFramesGiveOneClip) {
  const std::string dir = MakeTempDir().string();
  std::vector<std::pair<std::string, std::string>> files;
  for (int t = 0; t < 12; ++t) {  // natural order: frame 2 before frame 10
    const std::string name = "clip_" + std::to_string(t) + "_keypoints.json";
    WriteFile(dir + "/" + name, OpenPoseFrameDocument(50 + 3 * t));
    files.emplace_back("clip/" + name, OpenPoseFrameDocument(50 + 3 * t));
  }
  std::swap(files[2], files[10]);  // archive order is not frame order
  files.emplace_back("clip/._clip_3_keypoints.json", "macOS resource fork, not JSON");
  ReadOptions options;
  options.fps = 24;
  absl::StatusOr<KeypointClip> folder = ReadKeypointFile(dir, options);
  ASSERT_TRUE(folder.ok()) << folder.status();
  EXPECT_EQ(folder->frames, 12);
  for (bool deflate : {true, false}) {
    absl::StatusOr<KeypointClip> zip =
        ParseKeypointBytes(ZipArchive(files, deflate), "clip.zip", options);
    ASSERT_TRUE(zip.ok()) << zip.status() << " deflate " << deflate;
    ExpectSameClip(*zip, *folder);
  }
  for (const auto& [pax, gnu] : {std::pair{false, false}, {true, false}, {false, true}}) {
    absl::StatusOr<KeypointClip> tar =
        ParseKeypointBytes(TarArchive(files, pax, gnu), "clip.tar", options);
    ASSERT_TRUE(tar.ok()) << tar.status() << " pax " << pax << " gnu " << gnu;
    ExpectSameClip(*tar, *folder);
  }
  // Our own tar writer's archive (what the CLI sends for a folder) reads the same.
  absl::StatusOr<std::string> ours = WriteTarArchive(files);
  ASSERT_TRUE(ours.ok()) << ours.status();
  absl::StatusOr<KeypointClip> tar = ParseKeypointBytes(*ours, "ours.tar", options);
  ASSERT_TRUE(tar.ok()) << tar.status();
  ExpectSameClip(*tar, *folder);
  EXPECT_FALSE(WriteTarArchive({{std::string(100, 'a'), "x"}}).ok());
}

// The CLI reads a tar archive of frame files given as a path too.
TEST(KeypointFileTest, ATarArchiveIsReadFromItsPath) {
  const std::string path = (MakeTempDir() / "frames.tar").string();
  WriteFile(path, TarArchive({{"x_0_keypoints.json", OpenPoseFrameDocument(1)},
                              {"x_1_keypoints.json", OpenPoseFrameDocument(2)}}));
  ReadOptions options;
  options.width = 640, options.height = 480;
  absl::StatusOr<KeypointClip> clip = ReadKeypointFile(path, options);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frames, 2);
  EXPECT_EQ(clip->layout, KeypointLayout::kBody25);
}

TEST(KeypointFileTest, NumpyFromBytesIsTheFilesClip) {
  KeypointClip clip;
  clip.width = 640, clip.height = 480, clip.fps = 30, clip.frames = 2;
  for (int t = 0; t < 2; ++t) {
    const std::vector<float> f = Figure(15, 100 + t, 50, 1, 1.0f);
    clip.data.insert(clip.data.end(), f.begin(), f.end());
  }
  const std::string path = (MakeTempDir() / "joints.npy").string();
  ASSERT_TRUE(WriteNpy(clip, path).ok());
  absl::StatusOr<std::string> bytes = ReadFileBytes(path);
  ASSERT_TRUE(bytes.ok());
  ReadOptions options;
  options.width = 640, options.height = 480;
  const KeypointClip read = ReadBothWays("joints.npy", *bytes, options);
  EXPECT_EQ(read.layout, KeypointLayout::kTransmomo15);
  EXPECT_EQ(read.frames, 2);
}

// A named format goes to its reader: the same clip as detected, or that reader's error.
TEST(KeypointFileTest, ANamedFormatIsReadByItsReader) {
  const std::string coco = CocoResultsDocument(2);
  absl::StatusOr<KeypointClip> detected = ParseKeypointBytes(coco, "coco.json", {});
  absl::StatusOr<KeypointClip> named =
      ParseKeypointBytes(coco, "coco.json", {}, KeypointFileFormat::kCocoResults);
  ASSERT_TRUE(detected.ok() && named.ok()) << named.status();
  ExpectSameClip(*named, *detected);
  absl::StatusOr<KeypointClip> wrong =
      ParseKeypointBytes(coco, "coco.json", {}, KeypointFileFormat::kMediaPipe);
  EXPECT_EQ(wrong.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(wrong.status().message(), "coco.json: ")) << wrong.status();
  EXPECT_FALSE(ParseKeypointBytes(coco, "coco.json", {}, KeypointFileFormat::kNpy).ok());
  const std::string tar = TarArchive({{"x_0_keypoints.json", OpenPoseFrameDocument(1)}});
  ReadOptions options;
  options.width = 640, options.height = 480;
  EXPECT_TRUE(ParseKeypointBytes(tar, "x.tar", options, KeypointFileFormat::kOpenPose).ok());
  EXPECT_FALSE(ParseKeypointBytes(tar, "x.tar", options, KeypointFileFormat::kPoseKeypoint).ok());
}

TEST(KeypointFileTest, BytesOfNoFormatAndDamagedArchivesAreRefusedWithWhatIsWrong) {
  absl::StatusOr<KeypointClip> s = ParseKeypointBytes("GIF89a...", "upload", {});
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.status().message(), "upload: not valid JSON (")) << s.status();
  EXPECT_TRUE(
      absl::StrContains(s.status().message(), "nor a NumPy .npy file or a tar or zip archive"))
      << s.status();
  EXPECT_TRUE(absl::StrContains(s.status().message(), "accepted: our JSON")) << s.status();
  s = ParseKeypointBytes(R"({"shape": "unknown"})", "upload", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "unrecognized keypoint file")) << s.status();

  const std::string tar = TarArchive({{"a/x_0_keypoints.json", OpenPoseFrameDocument(1)},
                                      {"b/x_0_keypoints.json", OpenPoseFrameDocument(2)}});
  s = ParseKeypointBytes(tar, "two.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "frame files in 2 folders (a, b)"))
      << s.status();
  const std::string one = TarArchive({{"x_0_keypoints.json", OpenPoseFrameDocument(1)}});
  s = ParseKeypointBytes(one.substr(0, 700), "cut.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "truncated archive")) << s.status();
  std::string damaged = one;
  damaged[10] ^= 0x55;  // the header's checksum no longer matches
  s = ParseKeypointBytes(damaged, "damaged.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "bad header checksum")) << s.status();
  std::string zip = ZipArchive({{"x_0_keypoints.json", OpenPoseFrameDocument(1)}});
  zip[30 + 18 + 5] ^= 0x55;  // the deflated data of the one entry (after its header and name)
  s = ParseKeypointBytes(zip, "damaged.zip", {});
  EXPECT_TRUE(absl::StartsWith(s.status().message(), "damaged.zip:x_0_keypoints.json: "))
      << s.status();
  s = ParseKeypointBytes(zip.substr(0, zip.size() - 30), "cut.zip", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "no end of the zip's central directory"))
      << s.status();
  s = ParseKeypointBytes(ZipArchive({{"a/x_0_keypoints.json", OpenPoseFrameDocument(1)},
                                     {"b/x_0_keypoints.json", OpenPoseFrameDocument(2)}}),
                         "two.zip", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "zip archive holds frame files in 2"))
      << s.status();
  s = ParseKeypointBytes(TarArchive({{"notes.txt", "hello"}}), "notes.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "no *.json files")) << s.status();
  s = ParseKeypointBytes(TarArchive({{"x_0_keypoints.json", "{not json"}}), "bad.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "bad.tar:x_0_keypoints.json: not valid JSON"))
      << s.status();
}

}  // namespace
}  // namespace transmomo::formats::testing
