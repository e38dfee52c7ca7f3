// source_rules.h: the per-dataset facts the file formats do not carry:
// skeleton family, length unit, true capture frame rate, prepended T-pose
// frames, and the performer of a clip. Each rule is documented here and can be
// overridden through LoadOptions (clip_loader.h). The facts come from
// shared/data/README.md.
//
// Length units (metres per file unit), by skeleton family:
//   acclaim_asf            0.0254 / ":units length" (CMU: 0.45 -> 0.056444)
//   cgspeed_motionbuilder  0.056444: cgspeed's MotionBuilder-friendly CMU BVH
//                          (Hips/LHipJoint/LowerBack...) keep CMU ASF units;
//                          Xia (deep-motion-editing) uses the same skeleton.
//   cmu_daz                0.01: cgspeed DAZ-friendly BVH (hip/abdomen/lShldr...),
//                          DAZ figure in cm (ankle-to-head 1.57 m). A DAZ skeleton
//                          under 10 units ankle-to-head is the beemsoft salsa
//                          "_scaled" variant, which is exactly the same figure
//                          divided by 128: 1.28, so both share one skeleton.
//   character_creator      0.01 (CC_Base_* rig, cm)
//   bandai_namco           0.01 (joint_Root/Hips/UpperArm_L..., cm)
//   unknown                the unit among {m, cm, mm, inch, CMU unit} that
//                          makes the ankle-to-head chain closest to 1.45 m.
//
// Frame rate: 1 / the file's Frame Time, snapped to the nearest integer when
// within 0.02% of it (files print 6-7 digits: 0.0083333 s = 120.0005 fps,
// 0.016667 s = 59.9988 fps; 29.97 stays 29.97), except for CMU clips (a path
// component containing "cmu", case-insensitive, and a file stem
// "<subject>_<trial>...")
// that claim 120 fps although CMU captured that subject/trial at 60 fps
// (subjects 33 34 42 60 61 62 74 75 77 79 80 87 88 89 and trial 136_19, per the
// CMU trial list "CMU data.csv"): those play at 60 fps. This fixes the salsa
// clips (subjects 60/61).
//
// Leading frames to drop (prepended T-pose):
//   cmu_daz: 5. cgspeed's DAZ-friendly files start with the rest T-pose at
//     frame 0 and the next 4 frames still converge from it (per-frame motion
//     decays 8 -> 1 cm at 120 fps); frame 5 on is clean.
//   cgspeed_motionbuilder: 1 for cgspeed's CMU conversions (recognized by their
//     "LFingers"/"RFingers" joints, or a "cmu" path; e.g. cmu_fairmotion
//     01_01.bvh), whose frame 0 is a T-pose. The Xia retargets share the
//     skeleton but say "LeftHandIndex1" and start directly with motion: 0.
//   character_creator under a "cmu" path (cmu_iclone_ccrig): 1, as the data
//     README says (in these files frame 0 actually equals frame 1 within 1 mm,
//     so dropping it is harmless).
//   others: 0.
// The loader then also drops leading glitch frames (LoadOptions::
// drop_leading_glitches): two CMU DAZ clips (07_12, 09_10) start with junk
// frames that end with a >2 m jump (the T-pose rule already covers them).
// Note: in those two clips the whole take also sits ~0.9 m too low (root
// height ~-10 cm instead of ~+85 cm); nothing re-grounds clips.
//
// Performer: "cmu/<subject, 2+ digits>" for CMU clips (07_01 -> cmu/07,
// 005_02 -> cmu/05, 60_01_scaled -> cmu/60); Bandai Namco
// "dataset-1_<content>_<style>_<take>" -> "bandai/<style>" (the actor of a clip
// is not published; a style is acted consistently, so it is the closest proxy);
// files under a path component containing "xia" -> "xia" (one performer);
// otherwise the name of the folder holding the file.
#ifndef TRANSMOMO_MOCAP_SOURCE_RULES_H_
#define TRANSMOMO_MOCAP_SOURCE_RULES_H_

#include <optional>
#include <string>

#include "absl/strings/string_view.h"
#include "mocap/skeleton.h"

namespace transmomo::mocap {

enum class SkeletonFamily {
  kUnknown,
  kAcclaimAsf,
  kCgspeedMotionBuilder,
  kCmuDaz,
  kCharacterCreator,
  kBandaiNamco,
};

absl::string_view FamilyName(SkeletonFamily family);
// From joint names; `from_asf` for clips read from ASF/AMC.
SkeletonFamily DetectFamily(const Skeleton& skeleton, bool from_asf);

// `ankle_to_head_units`: tree-path length ankle -> head in file units (used by
// the DAZ variant test and the unknown-family guess). `asf_meters_per_unit`
// is used for kAcclaimAsf only.
double DefaultMetersPerUnit(SkeletonFamily family, double ankle_to_head_units,
                            double asf_meters_per_unit);

struct CmuTrial {
  int subject = 0;
  int trial = 0;
};
// Set only for CMU paths as defined above.
std::optional<CmuTrial> CmuTrialFromPath(const std::string& path);
// Capture rate of a CMU trial: 60 or 120.
double CmuCaptureFps(const CmuTrial& trial);
// Nearest integer if within 0.02% of it, else `fps`.
double SnapFrameRate(double fps);
// Frame rate to use for a file declaring `file_fps` (already snapped).
double DefaultSourceFps(const std::string& path, double file_fps);

// Number of leading frames to drop (see above).
int DefaultLeadingFramesToDrop(const std::string& path, const Skeleton& skeleton,
                               SkeletonFamily family);

std::string PerformerFromPath(const std::string& path);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_SOURCE_RULES_H_
