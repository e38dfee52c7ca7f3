// Real people's bodies from a folder of rest-pose skeletons (../shared/data/skeletons/
// cmu_subjects: one folder per CMU subject, NNN/NN_MM.skeleton.bvh, each the subject's own
// calibrated BVH hierarchy with a rest-pose motion), as our 15 joints' limb lengths, and a
// seeded split of them into training and validation bodies in which identical calibrations
// (offsets equal digit for digit: the same person measured once) stay on one side.
#ifndef TRANSMOMO_MOCAP_SUBJECT_BODIES_H_
#define TRANSMOMO_MOCAP_SUBJECT_BODIES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "mocap/body_transfer.h"

namespace transmomo::mocap {

struct SubjectBody {
  std::string subject;      // the folder name, e.g. "001"
  std::string path;         // the skeleton file read
  std::string calibration;  // the first subject (in name order) with identical offsets
  Body15 body;              // metres
};

// Every subject folder under `folder` (its first .bvh file in name order, rest pose: the first
// frame after the loader's rules), sorted by subject. Errors name the file: NotFound for a
// missing folder or one without subject folders; the loader's error for a skeleton that does
// not read or map to our 15 joints.
absl::StatusOr<std::vector<SubjectBody>> LoadSubjectBodies(const std::string& folder);

// The number of distinct calibrations among `bodies`.
int CountCalibrations(const std::vector<SubjectBody>& bodies);

enum class BodySplit { kTrain, kValidation, kAll };

// A seeded, reproducible share `validation_fraction` of the distinct calibrations (at least one,
// and at least one left for training when there are two or more) goes to validation, with every
// subject of each; kTrain gives the rest. Order within each side: by subject.
std::vector<SubjectBody> SplitBodies(const std::vector<SubjectBody>& bodies, BodySplit side,
                                     double validation_fraction, uint64_t seed);

// The default split: 20 % of the calibrations, seed 1 (what training and the benchmark share).
inline constexpr double kBodyValidationFraction = 0.2;
inline constexpr uint64_t kBodySplitSeed = 1;

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_SUBJECT_BODIES_H_
