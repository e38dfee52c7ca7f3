// Random-weights model files for tests; see test_model.h.
#include "tests/server/test_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "model/keypoint_preparation.h"
#include "model/model_file.h"

namespace transmomo::testing {

std::string MakeTempDir(const std::string& tag) {
  std::string pattern =
      (std::filesystem::temp_directory_path() / ("transmomo-" + tag + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) {
    std::perror("mkdtemp");
    std::abort();
  }
  return pattern;
}

std::string MakeTestModelFile(const std::string& version, uint64_t seed) {
  ModelBundle bundle = NewModel(seed);
  bundle.metadata["model_version"] = version;
  const std::string path = MakeTempDir("model") + "/model.safetensors";
  if (auto s = SaveModel(path, bundle); !s.ok()) {
    std::fprintf(stderr, "SaveModel: %s\n", s.ToString().c_str());
    std::abort();
  }
  return path;
}

std::vector<float> DefaultCleaned(const std::vector<float>& data, int64_t frames) {
  Keypoints2d in;
  in.frames = frames;
  for (int64_t i = 0; i < frames * 15; ++i) {
    in.xy.push_back(data[3 * i]);
    in.xy.push_back(data[3 * i + 1]);
    in.confidence.push_back(data[3 * i + 2]);
  }
  auto rows = PrepareKeypointRows(std::move(in), ServingPrepareOptions());
  EXPECT_TRUE(rows.ok()) << rows.status();
  return rows.ok() ? std::move(rows->xy) : std::vector<float>();
}

}  // namespace transmomo::testing
