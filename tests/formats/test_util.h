// Helpers shared by the formats tests: a fresh temp folder per test, writing fixture files,
// hand-made poses, a reader's result checked (ReadAs), and the real-data folder ($TRANSMOMO_DATA,
// default <source>/../shared/data).
#ifndef TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_
#define TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"
#include "tests/temp_files.h"

namespace transmomo::formats::testing {

using ::transmomo::testing::MakeTempDir;
using ::transmomo::testing::WriteFile;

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

// What a detector-JSON reader made of a test's input: the clip, when `recognised` (the reader's
// LooksLike check on the input) held and `clip` parsed with `layout`; nullopt, with the test
// failed, when it did not parse.
inline std::optional<KeypointClip> ReadAs(bool recognised, absl::StatusOr<KeypointClip> clip,
                                          KeypointLayout layout) {
  EXPECT_TRUE(recognised) << "the reader's LooksLike check does not recognise the input";
  if (!clip.ok()) {
    ADD_FAILURE() << clip.status();
    return std::nullopt;
  }
  EXPECT_EQ(clip->layout, layout);
  return *std::move(clip);
}

inline std::string DataDir() {
  const char* env = std::getenv("TRANSMOMO_DATA");
  return env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_DATA_DIR;
}

}  // namespace transmomo::formats::testing

#endif  // TRANSMOMO_TESTS_FORMATS_TEST_UTIL_H_
