// formats/file_io.h and frame_size.h: natural name order, listings, atomic writes, JSON read
// errors, and the frame-size guess.
#include "formats/file_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/frame_size.h"
#include "tests/formats/test_util.h"

namespace transmomo::formats {
namespace {

namespace fs = std::filesystem;

TEST(FileIoTest, NaturalOrder) {
  std::vector<std::string> names = {"cam01.0010.json", "cam01.0002.json", "f10.json", "f9.json",
                                    "f100.json",       "a.json",          "f09.json", "b1x2"};
  std::sort(names.begin(), names.end(), NaturalLess);
  EXPECT_EQ(names, (std::vector<std::string>{"a.json", "b1x2", "cam01.0002.json", "cam01.0010.json",
                                             "f09.json", "f9.json", "f10.json", "f100.json"}));
  EXPECT_TRUE(NaturalLess("x_000000000009_keypoints.json", "x_000000000010_keypoints.json"));
  EXPECT_FALSE(NaturalLess("abc", "abc"));
  EXPECT_TRUE(NaturalLess("abc", "abcd"));
  EXPECT_FALSE(NaturalLess("abcd", "abc"));
}

TEST(FileIoTest, ListFilesFiltersAndSorts) {
  const fs::path dir = testing::MakeTempDir();
  for (const char* name : {"s_10_keypoints.json", "s_2_keypoints.json", "s_1.json", "x.txt"}) {
    testing::WriteFile(dir / name, "{}");
  }
  fs::create_directories(dir / "sub_keypoints.json");  // a folder: not listed
  absl::StatusOr<std::vector<std::string>> files = ListFiles(dir.string(), "_keypoints.json");
  ASSERT_TRUE(files.ok()) << files.status();
  ASSERT_EQ(files->size(), 2u);
  EXPECT_EQ(fs::path((*files)[0]).filename(), "s_2_keypoints.json");
  EXPECT_EQ(fs::path((*files)[1]).filename(), "s_10_keypoints.json");
  EXPECT_EQ(ListFiles(dir.string(), ".json")->size(), 3u);
  EXPECT_EQ(ListFiles((dir / "none").string(), ".json").status().code(),
            absl::StatusCode::kNotFound);
}

TEST(FileIoTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  const fs::path dir = testing::MakeTempDir();
  const std::string path = (dir / "out.bin").string();
  ASSERT_TRUE(WriteFileAtomically(path, std::string("first\0x", 7)).ok());
  ASSERT_TRUE(WriteFileAtomically(path, "second").ok());
  EXPECT_EQ(*ReadFileBytes(path), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_EQ(WriteFileAtomically((dir / "no" / "such" / "dir.bin").string(), "x").code(),
            absl::StatusCode::kUnavailable);
}

TEST(FileIoTest, ReadJsonFileErrors) {
  const fs::path dir = testing::MakeTempDir();
  EXPECT_EQ(ReadJsonFile((dir / "missing.json").string()).status().code(),
            absl::StatusCode::kNotFound);
  const std::string bad = testing::WriteFile(dir / "bad.json", "{\"a\": ");
  absl::StatusOr<nlohmann::json> j = ReadJsonFile(bad);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(j.status().message().find("bad.json: not valid JSON"), std::string::npos);
  j = ReadJsonFile(testing::WriteFile(dir / "good.json", "{\"a\": [1, 2]}"));
  ASSERT_TRUE(j.ok());
  EXPECT_EQ((*j)["a"][1], 2);
}

TEST(FrameSizeTest, SmallestCommonSizeHoldingThePoints) {
  auto size = [](std::vector<float> points) {
    const FrameSize s = InferFrameSize(points.data(), 1, static_cast<int>(points.size() / 3));
    return std::to_string(s.width) + "x" + std::to_string(s.height);
  };
  EXPECT_EQ(size({100, 100, 1}), "640x480");
  EXPECT_EQ(size({639, 479, 1}), "640x480");
  EXPECT_EQ(size({640, 10, 1}), "1280x720");
  EXPECT_EQ(size({700, 1000, 1}), "720x1280");
  EXPECT_EQ(size({1000, 1000, 1}), "1920x1080");
  EXPECT_EQ(size({1000, 1500, 1}), "1080x1920");
  EXPECT_EQ(size({3000, 100, 1}), "3840x2160");
  EXPECT_EQ(size({2000, 3000, 1}), "2160x3840");
  EXPECT_EQ(size({5000.5f, 100, 1}), "5002x101");
  EXPECT_EQ(size({5000, 5000, 0.01f, 100, 100, 1}), "640x480");  // missing points do not count
  EXPECT_EQ(size({}), "640x480");
}

}  // namespace
}  // namespace transmomo::formats
