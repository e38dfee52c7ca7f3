// Benchmark characters: the same joint rotations played on skeletons with other bone lengths
// per limb group (the way Mixamo's characters differ), so that "motion of A on the body of B"
// has a ground truth: forward kinematics of A's rotations on B's bones; or real people's bodies
// (the "cmu-subjects" set: CMU subjects' own calibrated skeletons, mocap/subject_bodies.h), on
// which a motion keeps its limb directions and takes the subject's limb lengths
// (mocap/body_transfer.h).
#ifndef TRANSMOMO_EVALUATION_CHARACTERS_H_
#define TRANSMOMO_EVALUATION_CHARACTERS_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "mocap/body_transfer.h"
#include "mocap/clip_loader.h"
#include "mocap/motion_clip.h"
#include "mocap/subject_bodies.h"

namespace transmomo {

// Bone-length factors per limb group, in skeleton.h's group order: neck(+head), shoulders
// (half width), arms, forearms, spine, pelvis (half width), thighs, shins.
struct CharacterShape {
  std::string name;
  std::array<double, 8> factors = {1, 1, 1, 1, 1, 1, 1, 1};
  // A real body: every motion played on it has these limb lengths (metres), whoever performed
  // it; `factors` are then unused.
  std::optional<mocap::Body15> body;
};

// The source's own skeleton first, then 8 presets from mild to extreme (long legs, short arms,
// child-like, tall and thin, short and broad, long torso, long arms, extreme), each jittered by
// up to +-5 % per group with `seed`.
std::vector<CharacterShape> BenchmarkCharacters(uint64_t seed);

// A second set, each variant a change of one to three limb groups of the performer's own
// skeleton (LN's own model of a body change): the source's own skeleton first, then long legs,
// short arms, long torso, big neck and head, broad shoulders with narrow hips, short legs with
// long arms, wide hips with a short torso, and a child-like body (all groups). Factors in
// [0.6, 1.5], not jittered.
std::vector<CharacterShape> LimbGroupCharacters();

// One character per distinct calibration among `bodies` (the first subject of each), named
// "cmu/NNN".
std::vector<CharacterShape> SubjectCharacters(const std::vector<mocap::SubjectBody>& bodies);

// Where the "cmu-subjects" set comes from.
struct SubjectSetOptions {
  std::string folder;  // the skeleton folder (LoadSubjectBodies)
  mocap::BodySplit split = mocap::BodySplit::kValidation;  // the bodies training never sees
};

// The character set named `name`: "default" (BenchmarkCharacters(seed)), "limb-groups", or
// "cmu-subjects" (SubjectCharacters of the chosen side of the default body split, read from
// `subjects.folder`).
absl::StatusOr<std::vector<CharacterShape>> CharacterSet(const std::string& name, uint64_t seed,
                                                         const SubjectSetOptions& subjects = {});

// Plays `clip` on the character: scales the bone chains of each group (shoulders and pelvis
// from the lowest common ancestor of the two sides) and runs FK, 15-joint mapping and
// resampling to `fps` (the model's 30 by default); or, for a real body, FK of the clip as it is
// moved onto the body (TransferClipToBody; skeleton_id "body:NAME", ankle_to_head_m the
// body's). Positions in metres, Y up.
absl::StatusOr<mocap::Clip15> PlayOnCharacter(const mocap::MotionClip& clip,
                                              const CharacterShape& shape, double fps = 30.0);

}  // namespace transmomo

#endif  // TRANSMOMO_EVALUATION_CHARACTERS_H_
