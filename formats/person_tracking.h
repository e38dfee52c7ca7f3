// Following one person through a multi-person detection sequence (any keypoint layout).
//
// Input: per frame, the candidate people of a detector, each [joints, 3] (x, y, confidence;
// pixels). A point is confident when !IsMissing() (keypoint_layouts.h); a candidate without
// any confident point is ignored.
// Rule:
//  * In the first frame with people, candidates are ranked by MainPersonScore() (bounding-box
//    area of the confident points, px^2, times the mean confidence over all joints, missing
//    ones counting 0); TrackingOptions::person = k picks the k-th (0 = the main person), an
//    error when that frame has k or fewer people.
//  * In every later frame the candidate with the smallest PoseDistance() to the last pose
//    found is taken, unless even that one is farther than TrackingOptions::gate: then (and in
//    frames without people) the person is not found there: the frame is all missing, no other
//    person is taken instead, and the next frame is compared with the same last pose.
//    Only candidates in which at least TrackingOptions::min_shared of the last pose's
//    confident joints are confident too are compared: a small fragment (a few joints of a
//    spurious detection lying on the person) could otherwise be nearer than the person
//    whose limbs the detector swapped, and tracking would then follow the fragment.
//  * A clip in which no frame has two or more people is a single person: every detection is
//    taken, without the gate (there is nobody to confuse it with).
#ifndef TRANSMOMO_FORMATS_PERSON_TRACKING_H_
#define TRANSMOMO_FORMATS_PERSON_TRACKING_H_

#include <cstdint>
#include <limits>
#include <vector>

#include "absl/status/statusor.h"

namespace transmomo::formats {

// The people of one frame: each [joints, 3], frame-major like a clip's data.
using Candidates = std::vector<std::vector<float>>;

struct TrackingOptions {
  int person = 0;           // rank in the first frame with people; 0 = main person
  double gate = 0.5;        // largest PoseDistance() still accepted as the same person
  double min_shared = 0.5;  // fraction of the last pose's confident joints a candidate needs
};

struct TrackedPerson {
  std::vector<float> data;          // [frames, joints, 3]; all zeros where not found
  std::vector<int> chosen;          // [frames]: index into that frame's candidates, -1 = not found
  int64_t untracked_frames = 0;     // frames where chosen == -1 (frames without people included)
  int64_t multi_person_frames = 0;  // frames with two or more candidates
};

// Bounding-box area (px^2) of the confident points times their mean confidence over all
// `joints` points; 0 without confident points.
double MainPersonScore(const float* pose, int joints);

// Mean distance (px) between the joints confident in both poses, divided by the bounding-box
// diagonal of `previous`'s confident points (at least 1 px); +infinity when no joint is
// confident in both.
double PoseDistance(const float* previous, const float* candidate, int joints);

// The box of the confident points of `pose` [joints, 3], pixels; points = 0 (and an empty box)
// when it has none.
struct PoseBox {
  float x0 = std::numeric_limits<float>::max(), y0 = std::numeric_limits<float>::max();
  float x1 = std::numeric_limits<float>::lowest(), y1 = std::numeric_limits<float>::lowest();
  int points = 0;
};
PoseBox ConfidentBox(const float* pose, int joints);

// The joints of `pose` [joints, 3] that are confident (!IsMissing), and those confident in both
// `a` and `b`.
int ConfidentJoints(const float* pose, int joints);
int SharedJoints(const float* a, const float* b, int joints);

// Every candidate must hold joints * 3 numbers (InvalidArgument otherwise); `joints` > 0.
absl::StatusOr<TrackedPerson> TrackPerson(const std::vector<Candidates>& frames, int joints,
                                          const TrackingOptions& options);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_PERSON_TRACKING_H_
