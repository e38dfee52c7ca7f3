// Loads every motion-capture clip under a set of folders into training clips (Clip3d: our 15
// joints, metres, Y up, 30 fps), skipping files that fail with a logged reason, and dropping
// duplicates (the same take as BVH and as ASF/AMC).
#ifndef TRANSMOMO_TRAINING_MOCAP_CORPUS_H_
#define TRANSMOMO_TRAINING_MOCAP_CORPUS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "training/mocap_sampler.h"

namespace transmomo {

struct CorpusReport {
  int files = 0;
  int loaded = 0;
  std::vector<std::string> failures;  // "path: reason"
  std::vector<std::string> duplicates;
};

// `folders`: directories searched recursively for .bvh / .amc. `exclude`: path substrings
// whose files are skipped. Fails only when no folder exists or nothing loads.
absl::StatusOr<std::vector<Clip3d>> LoadMocapCorpus(const std::vector<std::string>& folders,
                                                    const std::vector<std::string>& exclude,
                                                    CorpusReport* report);

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_MOCAP_CORPUS_H_
