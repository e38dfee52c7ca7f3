// Test fixtures made at test time: a random-weights model file (NewModel + SaveModel), so the
// service tests never depend on training. Header free of LibTorch.
#ifndef TRANSMOMO_TESTS_SERVICE_TEST_MODEL_H_
#define TRANSMOMO_TESTS_SERVICE_TEST_MODEL_H_

#include <string>

namespace transmomo::testing {

// Writes a model with random weights (seeded) and metadata model_version = `version` into a
// fresh temp folder; returns its path. Aborts the test binary on failure.
std::string MakeTestModelFile(const std::string& version = "test-model-1", uint64_t seed = 1);

// A fresh empty temp folder.
std::string MakeTempDir(const std::string& tag);

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVICE_TEST_MODEL_H_
