// formats/keypoint_file.h: every format read from its bytes gives the same clip as read from its
// file (the CLI's path), one test per format: our JSON, POSE_KEYPOINT, COCO and COCO-WholeBody
// results, MediaPipe, one OpenPose frame file, an OpenPose folder against a tar archive of its
// frame files (ustar, pax and GNU long names), and NumPy; and bytes that are none of them, or
// a damaged archive, refused with what is wrong.
#include "formats/keypoint_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "formats/file_io.h"
#include "formats/npy_writer.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats::testing {
namespace {

void ExpectSameClip(const KeypointClip& a, const KeypointClip& b) {
  EXPECT_EQ(a.layout, b.layout);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.hand_left, b.hand_left);
  EXPECT_EQ(a.hand_right, b.hand_right);
  EXPECT_EQ(a.face, b.face);
  EXPECT_EQ(a.face_points, b.face_points);
  EXPECT_EQ(a.normalized_input, b.normalized_input);
  EXPECT_EQ(a.untracked_frames, b.untracked_frames);
  EXPECT_EQ(a.multi_person_frames, b.multi_person_frames);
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

nlohmann::json Triples(int points, float x0, float y0) {
  return nlohmann::json(Figure(points, x0, y0));
}

// A ustar archive of `files` (name, bytes) as tar(1) writes one; `pax_names` writes each name as
// a pax "path" record, `gnu_names` as a GNU long-name entry, before a short header name.
std::string Tar(const std::vector<std::pair<std::string, std::string>>& files,
                bool pax_names = false, bool gnu_names = false) {
  auto header = [](const std::string& name, size_t size, char type) {
    std::string h(512, '\0');
    name.copy(&h[0], std::min<size_t>(name.size(), 99));
    std::snprintf(&h[100], 8, "%07o", 0644);
    std::snprintf(&h[108], 8, "%07o", 0);
    std::snprintf(&h[116], 8, "%07o", 0);
    std::snprintf(&h[124], 12, "%011zo", size);
    std::snprintf(&h[136], 12, "%011o", 0);
    h[156] = type;
    std::string(
        "ustar\0"
        "00",
        8)
        .copy(&h[257], 8);
    std::fill(h.begin() + 148, h.begin() + 156, ' ');
    unsigned sum = 0;
    for (unsigned char c : h) sum += c;
    std::snprintf(&h[148], 8, "%06o", sum);
    return h;
  };
  auto padded = [](std::string data) {
    data.resize((data.size() + 511) / 512 * 512, '\0');
    return data;
  };
  std::string out;
  for (const auto& [name, data] : files) {
    if (pax_names) {  // "LEN path=NAME\n", LEN counting its own digits
      const std::string body = "path=" + name + "\n";
      size_t n = body.size() + 2;
      while (std::to_string(n).size() + 1 + body.size() != n) {
        n = std::to_string(n).size() + 1 + body.size();
      }
      const std::string record = std::to_string(n) + " " + body;
      out += header("PaxHeader", record.size(), 'x') + padded(record);
    } else if (gnu_names) {
      out += header("././@LongLink", name.size() + 1, 'L') + padded(name + '\0');
    }
    out += header(pax_names || gnu_names ? "short-name" : name, data.size(), '0') + padded(data);
  }
  return out + std::string(1024, '\0');
}

std::string OpenPoseFrame(float x0) {
  nlohmann::json person = {{"pose_keypoints_2d", Triples(25, x0, 40)},
                           {"hand_left_keypoints_2d", Triples(21, x0 + 5, 300)}};
  return nlohmann::json{{"version", 1.3}, {"people", {person}}}.dump();
}

TEST(KeypointFileTest, OurJsonFromBytesIsTheFilesClip) {
  nlohmann::json frames = nlohmann::json::array();
  for (int t = 0; t < 2; ++t) {
    const std::vector<float> f = Figure(17, 10 + 2 * t, 10);
    nlohmann::json points = nlohmann::json::array();
    for (size_t i = 0; i < f.size(); i += 3) points.push_back({f[i], f[i + 1], f[i + 2]});
    frames.push_back(points);
  }
  const nlohmann::json doc = {{"format", "transmomo.keypoints/1"},
                              {"layout", "coco17"},
                              {"width", 640},
                              {"height", 480},
                              {"fps", 25},
                              {"frames", frames}};
  const KeypointClip clip = ReadBothWays("ours.json", doc.dump());
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco17);
  EXPECT_EQ(clip.frames, 2);
}

TEST(KeypointFileTest, PoseKeypointFromBytesIsTheFilesClip) {
  nlohmann::json frames = nlohmann::json::array();
  for (int t = 0; t < 3; ++t) {
    nlohmann::json person = {{"pose_keypoints_2d", Triples(18, 100 + t, 50)},
                             {"hand_right_keypoints_2d", Triples(21, 90 + t, 300)},
                             {"hand_left_keypoints_2d", nullptr},
                             {"face_keypoints_2d", Triples(70, 120 + t, 20)}};
    frames.push_back({{"people", {person}}, {"canvas_width", 720}, {"canvas_height", 960}});
  }
  const KeypointClip clip = ReadBothWays("dance.pose.json", frames.dump());
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco18);
  EXPECT_EQ(clip.frames, 3);
  EXPECT_EQ(clip.face_points, 70);
}

TEST(KeypointFileTest, CocoResultsFromBytesAreTheFilesClip) {
  nlohmann::json results = nlohmann::json::array();
  for (int t = 0; t < 2; ++t) {
    results.push_back({{"image_id", t},
                       {"category_id", 1},
                       {"keypoints", Triples(17, 30 + t, 20)},
                       {"score", 0.9}});
  }
  const KeypointClip clip = ReadBothWays("coco.json", results.dump());
  EXPECT_EQ(clip.layout, KeypointLayout::kCoco17);
}

TEST(KeypointFileTest, CocoWholeBodyFromBytesIsTheFilesClip) {
  nlohmann::json results = nlohmann::json::array();
  for (int t = 0; t < 2; ++t) {
    results.push_back({{"image_id", t},
                       {"category_id", 1},
                       {"keypoints", Triples(133, 2 + t, 2)},
                       {"score", 0.8}});
  }
  const KeypointClip clip = ReadBothWays("wholebody.json", results.dump());
  EXPECT_EQ(clip.layout, KeypointLayout::kBody25);
  EXPECT_FALSE(clip.hand_left.empty());
}

TEST(KeypointFileTest, MediaPipeFromBytesIsTheFilesClip) {
  nlohmann::json frames = nlohmann::json::array();
  for (int t = 0; t < 2; ++t) {
    nlohmann::json pose = nlohmann::json::array();
    for (int k = 0; k < 33; ++k) {
      pose.push_back(
          {{"x", 0.01 * k + 0.2 + 0.01 * t}, {"y", 0.02 * k + 0.1}, {"visibility", 0.9}});
    }
    frames.push_back(pose);
  }
  const nlohmann::json j = {{"width", 1000}, {"height", 500}, {"fps", 60}, {"frames", frames}};
  const KeypointClip clip = ReadBothWays("mediapipe.json", j.dump());
  EXPECT_EQ(clip.layout, KeypointLayout::kMediaPipe33);
  EXPECT_EQ(clip.fps, 60);
}

TEST(KeypointFileTest, OneOpenPoseFrameFromBytesIsTheFilesClip) {
  ReadOptions options;
  options.width = 640, options.height = 480;
  const KeypointClip clip =
      ReadBothWays("still_000000000000_keypoints.json", OpenPoseFrame(50), options);
  EXPECT_EQ(clip.frames, 1);
  EXPECT_EQ(clip.hand_left.size(), 21u * 3);
}

TEST(KeypointFileTest, AnOpenPoseFolderAndATarOfItsFramesGiveOneClip) {
  const std::string dir = MakeTempDir().string();
  std::vector<std::pair<std::string, std::string>> files;
  for (int t = 0; t < 12; ++t) {  // natural order: frame 2 before frame 10
    const std::string name = "clip_" + std::to_string(t) + "_keypoints.json";
    WriteFile(dir + "/" + name, OpenPoseFrame(50 + 3 * t));
    files.emplace_back("clip/" + name, OpenPoseFrame(50 + 3 * t));
  }
  std::swap(files[2], files[10]);  // archive order is not frame order
  files.emplace_back("clip/._clip_3_keypoints.json", "macOS resource fork, not JSON");
  ReadOptions options;
  options.fps = 24;
  absl::StatusOr<KeypointClip> folder = ReadKeypointFile(dir, options);
  ASSERT_TRUE(folder.ok()) << folder.status();
  EXPECT_EQ(folder->frames, 12);
  for (const auto& [pax, gnu] : {std::pair{false, false}, {true, false}, {false, true}}) {
    absl::StatusOr<KeypointClip> tar =
        ParseKeypointBytes(Tar(files, pax, gnu), "clip.tar", options);
    ASSERT_TRUE(tar.ok()) << tar.status() << " pax " << pax << " gnu " << gnu;
    ExpectSameClip(*tar, *folder);
  }
}

// The CLI reads a tar archive of frame files given as a path too.
TEST(KeypointFileTest, ATarArchiveIsReadFromItsPath) {
  const std::string path = (MakeTempDir() / "frames.tar").string();
  WriteFile(path, Tar({{"x_0_keypoints.json", OpenPoseFrame(1)},
                       {"x_1_keypoints.json", OpenPoseFrame(2)}}));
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

TEST(KeypointFileTest, BytesOfNoFormatAndDamagedArchivesAreRefusedWithWhatIsWrong) {
  absl::StatusOr<KeypointClip> s = ParseKeypointBytes("GIF89a...", "upload", {});
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StartsWith(s.status().message(), "upload: not valid JSON (")) << s.status();
  EXPECT_TRUE(absl::StrContains(s.status().message(), "nor a NumPy .npy file or a tar archive"))
      << s.status();
  EXPECT_TRUE(absl::StrContains(s.status().message(), "accepted: our JSON")) << s.status();
  s = ParseKeypointBytes(R"({"shape": "unknown"})", "upload", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "unrecognized keypoint file")) << s.status();

  const std::string tar =
      Tar({{"a/x_0_keypoints.json", OpenPoseFrame(1)}, {"b/x_0_keypoints.json", OpenPoseFrame(2)}});
  s = ParseKeypointBytes(tar, "two.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "frame files in 2 folders (a, b)"))
      << s.status();
  const std::string one = Tar({{"x_0_keypoints.json", OpenPoseFrame(1)}});
  s = ParseKeypointBytes(one.substr(0, 700), "cut.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "truncated archive")) << s.status();
  std::string damaged = one;
  damaged[10] ^= 0x55;  // the header's checksum no longer matches
  s = ParseKeypointBytes(damaged, "damaged.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "bad header checksum")) << s.status();
  s = ParseKeypointBytes(Tar({{"notes.txt", "hello"}}), "notes.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "no *.json files")) << s.status();
  s = ParseKeypointBytes(Tar({{"x_0_keypoints.json", "{not json"}}), "bad.tar", {});
  EXPECT_TRUE(absl::StrContains(s.status().message(), "bad.tar:x_0_keypoints.json: not valid JSON"))
      << s.status();
}

}  // namespace
}  // namespace transmomo::formats::testing
