// clip_loader.h: one call from a mocap file (.bvh, or .amc + .asf) to what
// training needs: our 15 joints' 3D positions per frame, in METRES, Y UP,
// resampled to a target frame rate, plus clip metadata. Also the full
// MotionClip (skeleton + local rotations) for callers that redo FK with other
// bone lengths (bone_chains.h) and then call MotionClipToClip15.
//
// Pipeline: parse -> MotionClip (file units) -> dataset rules (source_rules.h:
// true fps, dropped T-pose frame, unit) -> FK -> pick 15 joints
// (joint_mapping.h) -> metres, up axis -> +Y -> resample positions linearly in
// time (resample.h). World axes: right-handed; Y up; the file's horizontal
// axes are kept (no facing normalization, no centering, no re-grounding).
//
// Speed: files are read whole and numbers parsed with std::from_chars; all 253
// clips of shared/data/mocap (75k BVH frames) load to Clip15 in about 1 s
// (Release build, one core); see RealDataTest.LoadsEverythingQuickly...
#ifndef TRANSMOMO_MOCAP_CLIP_LOADER_H_
#define TRANSMOMO_MOCAP_CLIP_LOADER_H_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "mocap/bvh_reader.h"
#include "mocap/joint_mapping.h"
#include "mocap/math3d.h"
#include "mocap/motion_clip.h"

namespace transmomo::mocap {

// The slowest source rate MotionClipToClip15 accepts, in frames per second: a slower one is a
// wrong frame time (motion capture runs at 24-480 fps), and resampling it to 30 fps would
// invent almost every frame. Such clips are refused (INVALID_ARGUMENT), not upsampled.
inline constexpr double kMinSourceFps = 1.0;

struct LoadOptions {
  // Output rate of Clip15::positions; <= 0 keeps the source rate.
  double target_fps = 30.0;
  // True rate of the source frames; overrides the file's Frame Time and the
  // frame-rate rules (snapping, CMU 60 fps; source_rules.h).
  std::optional<double> source_fps;
  bool apply_cmu_frame_rate_rule = true;
  // Frames to drop at the start; overrides the T-pose rule (source_rules.h)
  // and disables the glitch rule below.
  std::optional<int> leading_frames_to_drop;
  // After the T-pose rule: if, within the first second, the mean 15-joint
  // displacement between two consecutive frames exceeds 0.5 m (a teleport; a
  // human moves < 0.2 m per 1/30 s), drop every frame before the jump.
  bool drop_leading_glitches = true;
  // File-unit -> metre factor; overrides the per-family unit rule.
  std::optional<double> meters_per_unit;
  // For .amc: the skeleton file. Empty: "<subject>.asf" next to the .amc
  // (CMU "01_01.amc" -> "01.asf"), else the only .asf in that folder.
  std::string asf_path;
  // Frame time for AMC files (they carry none): CMU captures at 120 fps.
  double amc_fps = 120.0;
  PositionChannelMode position_mode = PositionChannelMode::kAuto;
  CenterJointMode center_mode = CenterJointMode::kMidpoints;
  // Rotate so the detected up direction (mean head-minus-ankles over the clip)
  // becomes +Y. All families in shared/data/mocap are already Y up.
  bool auto_up_axis = true;
};

struct Clip15 {
  std::string source_path;
  std::string name;         // file stem
  std::string family;       // FamilyName(), e.g. "cmu_daz"
  std::string performer;    // e.g. "cmu/07", "bandai/happy", "xia"
  std::string skeleton_id;  // equal for clips with equal bone lengths (1 mm)
  double fps = 0.0;         // rate of `positions`
  double source_fps = 0.0;  // rate of the source frames after the rules (snapped)
  double file_fps = 0.0;    // 1 / the Frame Time written in the file
  int num_frames = 0;       // frames in `positions`
  int dropped_leading_frames = 0;
  double meters_per_unit = 1.0;  // scale applied to the file's lengths
  // Rest-skeleton size: tree-path length ankle -> knee -> hip -> spine -> head
  // joint, averaged over both sides, metres (about 0.8 x standing height).
  double ankle_to_head_m = 0.0;
  // Name of the source joint used for each of our joints ("" where the
  // joint is a midpoint: Neck / MidHip in kMidpoints mode).
  std::array<std::string, kNumJoints15> source_joints;
  // positions[(frame * 15 + joint) * 3 + axis], metres, Y up.
  std::vector<float> positions;

  Vec3 At(int frame, int joint) const {
    const float* p = &positions[(static_cast<size_t>(frame) * kNumJoints15 + joint) * 3];
    return {p[0], p[1], p[2]};
  }
};

// Reads a .bvh, or a .amc with its .asf, applies the dataset rules (fps, T-pose
// drop, unit, up axis detection; results in clip.info) but keeps file units
// and file axes. Use ToWorldMeters() to convert FK results.
absl::StatusOr<MotionClip> LoadMotionClip(const std::string& path, const LoadOptions& options = {});

// FK, 15-joint mapping, metres/Y-up conversion and resampling of a (possibly
// bone-scaled) clip. Uses options.target_fps, center_mode; everything else
// comes from clip.info.
absl::StatusOr<Clip15> MotionClipToClip15(const MotionClip& clip, const LoadOptions& options = {});

// LoadMotionClip + MotionClipToClip15.
absl::StatusOr<Clip15> LoadClip15(const std::string& path, const LoadOptions& options = {});

// File-unit position (FK output) -> metres, Y up, using clip.info.
Vec3 ToWorldMeters(const ClipInfo& info, const Vec3& file_position);

// skeleton_id of a skeleton: hash of the 1-mm-rounded tree-path lengths of
// the 15-joint limb and torso segments (so only bones that matter count:
// Bandai's per-clip joint_Root->Hips offset and End Sites do not).
std::string ComputeSkeletonId(const Skeleton& skeleton, const JointMap15& map,
                              double meters_per_unit);

// All .bvh and .amc files (extension case-insensitive) under `root`,
// recursively, sorted by path. NotFound if `root` is not a directory.
absl::StatusOr<std::vector<std::string>> ListClipFiles(const std::string& root);

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_CLIP_LOADER_H_
