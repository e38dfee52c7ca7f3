// Fixture files for the unit tests: a fresh temp folder per test and process, and writing a
// file into it. Shared by tests/formats/test_util.h and tests/mocap/test_util.h.
#ifndef TRANSMOMO_TESTS_TEMP_FILES_H_
#define TRANSMOMO_TESTS_TEMP_FILES_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace transmomo::testing {

// A fresh, empty folder "transmomo-<suite>-<test>-<pid>" under the system temp folder, unique
// per test and process.
inline std::filesystem::path MakeTempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("transmomo-" + std::string(info->test_suite_name()) + "-" +
                                     info->name() + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `bytes` to `path` (creating its folder); returns the path.
inline std::string WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return path.string();
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_TEMP_FILES_H_
