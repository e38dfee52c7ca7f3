// A Retargeter on a seeded random-weights model, for tests of the model's plumbing (shapes,
// batching, windows, placement) rather than its accuracy: NewModel(3) with the statistics of the
// model tests (mean 0, std 0.2 body heights).
#ifndef TRANSMOMO_TESTS_MODEL_RANDOM_RETARGETER_H_
#define TRANSMOMO_TESTS_MODEL_RANDOM_RETARGETER_H_

#include <torch/torch.h>

#include <utility>

#include "model/model_file.h"
#include "model/retargeter.h"

namespace transmomo::testing {

inline Retargeter RandomRetargeter(RetargeterOptions options = {}) {
  ModelBundle m = NewModel(3);
  m.stats.mean = torch::zeros({15, 2});
  m.stats.std = torch::full({15, 2}, 0.2);
  return Retargeter(std::move(m), options);
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_MODEL_RANDOM_RETARGETER_H_
