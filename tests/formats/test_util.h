// Helpers shared by the formats tests: a fresh temp folder per test, writing fixture files,
// hand-made poses, and the real-data folder ($TRANSMOMO_DATA, default <source>/../shared/data).
#ifndef TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_
#define TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace transmomo::formats::testing {

// A fresh, empty folder, unique per test and process.
inline std::filesystem::path MakeTempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("transmomo-formats-" + std::string(info->test_suite_name()) +
                                     "-" + info->name() + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return path.string();
}

// A standing figure of `joints` points (x0 + 10 j, y0 + 20 j), all with `confidence`.
inline std::vector<float> Figure(int joints, float x0, float y0, float scale = 1,
                                 float confidence = 0.9f) {
  std::vector<float> k(static_cast<size_t>(joints) * 3);
  for (int j = 0; j < joints; ++j) {
    k[3 * j] = x0 + scale * 10 * j;
    k[3 * j + 1] = y0 + scale * 20 * j;
    k[3 * j + 2] = confidence;
  }
  return k;
}

inline std::string DataDir() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_DATA_DIR;
}

}  // namespace transmomo::formats::testing

#endif  // TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_
