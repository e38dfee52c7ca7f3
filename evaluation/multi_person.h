// The multi-person protocol: two or three benchmark performers (BenchmarkMotion, each played on
// its own character) composed into one camera, each retargeted onto its own target body, the
// scene's detections tracked (formats/people_tracking.h) and scored against the truth of each
// performer on the stage.
//
// The camera: a 1920 x 1080 frame, focal length 1100 px, 1.2 m above the floor, looking level
// (the horizon at y = 350 px). Each performer is seen weak-perspective at their depth d: their
// benchmark view (BenchmarkMotion::views, metres, the motion's own yaw) scaled by 1100 / d px per
// metre, their feet on the floor line of that depth, so people further back stand higher in the
// frame and smaller. Layouts (SceneLayout): side by side; crossing (one walks left to right in
// front while the other walks right to left behind); one behind the other; a trio at three depths.
// The detections: a joint of a person hidden behind a nearer person's limbs or torso is missing
// (confidence 0), a person with fewer than 5 joints seen is not detected, the people of a frame
// come in a random order (a detector knows no identities), and with `input_noise` every
// performer's points carry a detector's faults (training/detector_noise.h) first.
//
// Each performer k (character c1 doing motion i) gets a target: another character c2 doing
// motion j, as a clip framed in its own 1920 x 1080 picture (650 px tall). The truth of k: c2
// doing i (TruthFor in the source's view) placed on the stage: at the source's size (scaled to
// the source's robust body height, learning_space.h), on the source's mid-hip path, in the
// scene's pixels. Methods:
//   "scene": the performer's track (the track holding most of their detections), prepared as
//     the service prepares a clip, retargeted with the others in one Retargeter::RetargetScene;
//   "per_person" (the baseline): today's single-person retarget once per track (the lifted 3D
//     retarget in the source's view), each result in its own target's picture, laid over the
//     scene as a user running the service per dancer would.
// Measures:
//   per person: the hip-aligned errors of metrics.h over the track's frames, in units of the
//     truth's height ("scene"); beside them "single_person", the single-person protocol on the
//     same pairs (the performer's view alone, with the same detector faults, onto the same
//     target in its picture, the source view); "per_person" the baseline's (the same track
//     retargeted alone, against the truth scaled into its target's picture: the scene's input);
//     "scene_unoccluded" and "single_person_unoccluded" the same over the people none of whose
//     points a nearer person hid; "scene_seen", "scene_hidden", "scene_undetected" (and the
//     same for "single_person", on the same points) every person's points split by what the
//     camera showed: seen (a detector's own dropouts included), hidden behind a nearer person
//     in a frame the person was detected in, or in a frame the person was not detected in at
//     all (the track's gaps);
//   identity: the switches of the track a performer's detections are assigned to, per 1,000
//     person-frames;
//   placement, every frame two people are both retargeted: the error of the distance between
//     their mid-hips (in the pair's mean truth height), of the log of their size ratio (the RMS
//     distance of the joints from their centroid), and whether the one whose feet are lower in
//     the frame (nearer) still is (pairs whose feet differ by more than 2 % of the height).
#ifndef TRANSMOMO_EVALUATION_MULTI_PERSON_H_
#define TRANSMOMO_EVALUATION_MULTI_PERSON_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "evaluation/benchmark.h"
#include "evaluation/metrics.h"
#include "formats/people_tracking.h"
#include "model/keypoint_preparation.h"
#include "model/retargeter.h"

namespace transmomo {

enum class SceneLayout { kSideBySide, kCrossing, kOneBehind, kTrio };
std::string SceneLayoutName(SceneLayout layout);  // "side_by_side", ...

struct MultiPersonOptions {
  int scenes = 40;  // layouts in turn
  uint64_t seed = 123;
  int64_t max_frames = 300;  // each scene: the performers' common length, at most this
  double input_noise = 0;    // detector faults' strength (0: clean points, occlusion only)
  PrepareOptions prepare = ServingPrepareOptions();
  formats::PeopleTrackingOptions tracking;
};

struct PlacementSums {
  double distance = 0, size_ratio = 0;  // sums of the errors
  int64_t frames = 0;                   // pair-frames measured
  int64_t order_kept = 0, order_frames = 0;
  void Add(const PlacementSums& o);
  double distance_error() const { return frames > 0 ? distance / frames : 0; }
  double size_ratio_error() const { return frames > 0 ? size_ratio / frames : 0; }
  double order_kept_fraction() const {
    return order_frames > 0 ? static_cast<double>(order_kept) / order_frames : 0;
  }
};

struct LayoutResult {
  int64_t scenes = 0, people = 0, person_frames = 0, identity_switches = 0, tracks = 0;
  int64_t refused_people = 0;  // performers whose track the preparation refused
  // "scene", "per_person", "single_person", "scene_unoccluded", "single_person_unoccluded",
  // "scene_seen", "single_person_seen", "scene_hidden", ..., "single_person_undetected"
  std::map<std::string, ErrorSums> errors;
  std::map<std::string, PlacementSums> placement;  // "scene", "per_person"
  void Add(const LayoutResult& o);
  double switches_per_1000() const {
    return person_frames > 0 ? 1000.0 * identity_switches / person_frames : 0;
  }
};

struct MultiPersonResult {
  LayoutResult all;
  std::map<std::string, LayoutResult> by_layout;
  std::vector<std::string> refusals;  // the first few
};

MultiPersonResult RunMultiPersonBenchmark(const std::vector<BenchmarkMotion>& motions,
                                          const Retargeter& retargeter,
                                          const MultiPersonOptions& options);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_MULTI_PERSON_H_
