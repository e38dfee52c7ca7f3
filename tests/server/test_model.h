// Test fixtures made at test time: a random-weights model file (NewModel + SaveModel), so the
// service tests never depend on training; the server's cleaning of a clip, to compare with.
// Header free of LibTorch.
#ifndef TRANSMOMO_TESTS_SERVER_TEST_MODEL_H_
#define TRANSMOMO_TESTS_SERVER_TEST_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

namespace transmomo::testing {

// Writes a model with random weights (seeded) and metadata model_version = `version` into a
// fresh temp folder; returns its path. Aborts the test binary on failure.
std::string MakeTestModelFile(const std::string& version = "test-model-1", uint64_t seed = 1);

// What the server's default cleaning (model/keypoint_preparation.h, ServingPrepareOptions: the
// robust front end) makes of our joints `data` [frames, 15, 3] (x, y, confidence), pixels:
// [frames, 15, 2]. Fails the current test (and returns nothing) where it refuses the clip.
std::vector<float> DefaultCleaned(const std::vector<float>& data, int64_t frames);

// A fresh empty temp folder.
std::string MakeTempDir(const std::string& tag);

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_TEST_MODEL_H_
