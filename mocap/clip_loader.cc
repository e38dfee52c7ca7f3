// clip_loader.cc: file -> MotionClip -> Clip15 (see clip_loader.h).
#include "mocap/clip_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "common/resample.h"
#include "mocap/asf_amc_reader.h"
#include "mocap/file_util.h"
#include "mocap/source_rules.h"

namespace transmomo::mocap {
namespace {

namespace fs = std::filesystem;

absl::Status WithPath(const absl::Status& s, const std::string& path) {
  if (s.ok() || absl::StrContains(s.message(), path)) return s;
  return absl::Status(s.code(), absl::StrCat(path, ": ", s.message()));
}

absl::StatusOr<std::string> FindAsfFor(const std::string& amc_path) {
  const fs::path amc(amc_path);
  const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
  const std::string stem = amc.stem().string();
  const std::string subject = std::string(*absl::StrSplit(stem, '_').begin());
  std::error_code ec;
  if (const fs::path guess = dir / (subject + ".asf"); fs::is_regular_file(guess, ec)) {
    return guess.string();
  }
  std::vector<std::string> asfs;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec) && LowerExtension(entry.path().string()) == "asf") {
      asfs.push_back(entry.path().string());
    }
  }
  if (asfs.size() == 1) return asfs[0];
  return absl::NotFoundError(absl::StrCat(amc_path, ": cannot find its .asf (looked for ", subject,
                                          ".asf, then for a single .asf in ", dir.string(),
                                          ", found ", asfs.size(), "); set LoadOptions::asf_path"));
}

double AnkleToHead(const Skeleton& s, const JointMap15& m) {
  return 0.5 * (s.TreePathLength(m.source[kLAnkle], m.source[kNose]) +
                s.TreePathLength(m.source[kRAnkle], m.source[kNose]));
}

// Mean over (up to ~200) frames of head minus mid-ankles, in file axes.
void DetectUpAxis(const MotionClip& clip, const JointMap15& map, ClipInfo* info) {
  Vec3 sum;
  std::vector<Vec3> global;
  const int step = std::max(1, clip.num_frames / 200);
  for (int f = 0; f < clip.num_frames; f += step) {
    ComputeGlobalPositions(clip, f, &global);
    sum = sum + (global[map.source[kNose]] -
                 0.5 * (global[map.source[kLAnkle]] + global[map.source[kRAnkle]]));
  }
  int axis = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(sum[a]) > std::abs(sum[axis])) axis = a;
  }
  info->up_axis = axis;
  info->up_sign = sum[axis] < 0 ? -1 : 1;
}

// Frames before the last >0.5 m jump within the first second (see LoadOptions).
int LeadingGlitchFrames(const MotionClip& clip, const JointMap15& map) {
  const int horizon = std::min(clip.num_frames - 1, static_cast<int>(std::ceil(clip.fps())));
  std::vector<Vec3> global;
  std::array<Vec3, kNumJoints15> prev;
  int drop = 0;
  for (int f = 0; f <= horizon; ++f) {
    ComputeGlobalPositions(clip, f, &global);
    const std::array<Vec3, kNumJoints15> cur = Extract15(map, global);
    if (f > 0) {
      double sum = 0.0;
      for (int k = 0; k < kNumJoints15; ++k) sum += Norm(cur[k] - prev[k]);
      if (sum / kNumJoints15 * clip.info.meters_per_unit > 0.5) drop = f;
    }
    prev = cur;
  }
  return drop;
}

}  // namespace

Vec3 ToWorldMeters(const ClipInfo& info, const Vec3& p_file) {
  const Vec3 p = info.meters_per_unit * p_file;
  switch (info.up_axis * 2 + (info.up_sign < 0 ? 1 : 0)) {
    case 0:  // +X up: rotate +90 deg about Z
      return {-p.y, p.x, p.z};
    case 1:  // -X up: rotate -90 deg about Z
      return {p.y, -p.x, p.z};
    case 3:  // -Y up: rotate 180 deg about X
      return {p.x, -p.y, -p.z};
    case 4:  // +Z up: rotate -90 deg about X
      return {p.x, p.z, -p.y};
    case 5:  // -Z up: rotate +90 deg about X
      return {p.x, -p.z, p.y};
    default:  // +Y up
      return p;
  }
}

std::string ComputeSkeletonId(const Skeleton& skeleton, const JointMap15& map,
                              double meters_per_unit) {
  static constexpr int kSegments[][2] = {
      {kRShoulder, kRElbow}, {kRElbow, kRWrist},  {kLShoulder, kLElbow}, {kLElbow, kLWrist},
      {kRHip, kRKnee},       {kRKnee, kRAnkle},   {kLHip, kLKnee},       {kLKnee, kLAnkle},
      {kRHip, kRShoulder},   {kLHip, kLShoulder}, {kRHip, kLHip},        {kRShoulder, kLShoulder},
      {kNose, kRShoulder},   {kNose, kLShoulder}};
  std::string key;
  for (const auto& seg : kSegments) {
    const double len_m =
        skeleton.TreePathLength(map.source[seg[0]], map.source[seg[1]]) * meters_per_unit;
    absl::StrAppend(&key, static_cast<int64_t>(std::llround(len_m * 1000.0)), ",");
  }
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char id[32];
  std::snprintf(id, sizeof(id), "skel-%012llx",
                static_cast<unsigned long long>(h & 0xffffffffffffull));  // NOLINT(runtime/int)
  return id;
}

absl::StatusOr<MotionClip> LoadMotionClip(const std::string& path, const LoadOptions& options) {
  const std::string ext = LowerExtension(path);
  MotionClip clip;
  bool from_asf = false;
  if (ext == "bvh") {
    absl::StatusOr<BvhData> bvh = ReadBvhFile(path);
    if (!bvh.ok()) return bvh.status();
    absl::StatusOr<MotionClip> c = BvhToMotionClip(*bvh, options.position_mode);
    if (!c.ok()) return WithPath(c.status(), path);
    clip = *std::move(c);
  } else if (ext == "amc") {
    std::string asf_path = options.asf_path;
    if (asf_path.empty()) {
      absl::StatusOr<std::string> found = FindAsfFor(path);
      if (!found.ok()) return found.status();
      asf_path = *found;
    }
    absl::StatusOr<AsfSkeleton> asf = ReadAsfFile(asf_path);
    if (!asf.ok()) return asf.status();
    absl::StatusOr<AmcMotion> amc = ReadAmcFile(path, *asf);
    if (!amc.ok()) return amc.status();
    if (!(options.amc_fps > 0)) return absl::InvalidArgumentError("amc_fps must be > 0");
    absl::StatusOr<MotionClip> c = AsfAmcToMotionClip(*asf, *amc, 1.0 / options.amc_fps);
    if (!c.ok()) return WithPath(c.status(), path);
    clip = *std::move(c);
    from_asf = true;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unsupported extension '", ext, "' (expected .bvh or .amc)"));
  }
  ClipInfo& info = clip.info;
  info.source_path = path;
  info.name = FileStem(path);
  const SkeletonFamily family = DetectFamily(clip.skeleton, from_asf);
  info.family = std::string(FamilyName(family));
  info.performer = PerformerFromPath(path);

  absl::StatusOr<JointMap15> map = MapJoints15(clip.skeleton);
  if (!map.ok()) return WithPath(map.status(), path);

  if (options.meters_per_unit.has_value()) {
    if (!(*options.meters_per_unit > 0)) {
      return absl::InvalidArgumentError("meters_per_unit must be > 0");
    }
    info.meters_per_unit = *options.meters_per_unit;
  } else {
    info.meters_per_unit =
        DefaultMetersPerUnit(family, AnkleToHead(clip.skeleton, *map), info.meters_per_unit);
  }

  const double file_fps = SnapFrameRate(1.0 / info.file_frame_time_s);
  double fps = file_fps;
  if (options.source_fps.has_value()) {
    if (!(*options.source_fps > 0)) return absl::InvalidArgumentError("source_fps must be > 0");
    fps = *options.source_fps;
  } else if (options.apply_cmu_frame_rate_rule) {
    fps = DefaultSourceFps(path, file_fps);
  }
  clip.frame_time_s = 1.0 / fps;

  const int drop = options.leading_frames_to_drop.has_value()
                       ? std::max(0, *options.leading_frames_to_drop)
                       : DefaultLeadingFramesToDrop(path, clip.skeleton, family);
  if (clip.num_frames <= drop) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": ", clip.num_frames, " frame(s), none left after dropping ", drop));
  }
  DropLeadingFrames(drop, &clip);
  if (!options.leading_frames_to_drop.has_value() && options.drop_leading_glitches) {
    DropLeadingFrames(LeadingGlitchFrames(clip, *map), &clip);
  }

  if (options.auto_up_axis) DetectUpAxis(clip, *map, &info);
  return clip;
}

absl::StatusOr<Clip15> MotionClipToClip15(const MotionClip& clip, const LoadOptions& options) {
  const ClipInfo& info = clip.info;
  absl::StatusOr<JointMap15> map = MapJoints15(clip.skeleton);
  if (!map.ok()) return WithPath(map.status(), info.source_path);
  if (clip.num_frames <= 0 || !(clip.frame_time_s > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(info.source_path, ": clip has no frames"));
  }
  if (!(clip.fps() >= kMinSourceFps)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s: a frame time of %g s (%g fps) is slower than the %g fps motion capture is recorded "
        "at (BVH 'Frame Time:' is seconds per frame)",
        info.source_path, clip.frame_time_s, clip.fps(), kMinSourceFps));
  }
  Clip15 out;
  out.source_path = info.source_path;
  out.name = info.name;
  out.family = info.family;
  out.performer = info.performer;
  out.skeleton_id = ComputeSkeletonId(clip.skeleton, *map, info.meters_per_unit);
  out.source_fps = clip.fps();
  out.file_fps = info.file_frame_time_s > 0 ? 1.0 / info.file_frame_time_s : 0.0;
  out.dropped_leading_frames = info.dropped_leading_frames;
  out.meters_per_unit = info.meters_per_unit;
  out.ankle_to_head_m = AnkleToHead(clip.skeleton, *map) * info.meters_per_unit;
  for (int k = 0; k < kNumJoints15; ++k) {
    const bool midpoint =
        (k == kNeck || k == kMidHip) &&
        (options.center_mode == CenterJointMode::kMidpoints || map->source[k] < 0);
    if (!midpoint) out.source_joints[k] = clip.skeleton.joints[map->source[k]].name;
  }
  std::vector<float> positions(static_cast<size_t>(clip.num_frames) * kNumJoints15 * 3);
  std::vector<Vec3> global;
  for (int f = 0; f < clip.num_frames; ++f) {
    ComputeGlobalPositions(clip, f, &global);
    const std::array<Vec3, kNumJoints15> p15 = Extract15(*map, global, options.center_mode);
    float* dst = &positions[static_cast<size_t>(f) * kNumJoints15 * 3];
    for (int k = 0; k < kNumJoints15; ++k) {
      const Vec3 w = ToWorldMeters(info, p15[k]);
      dst[3 * k] = static_cast<float>(w.x);
      dst[3 * k + 1] = static_cast<float>(w.y);
      dst[3 * k + 2] = static_cast<float>(w.z);
      if (!std::isfinite(dst[3 * k]) || !std::isfinite(dst[3 * k + 1]) ||
          !std::isfinite(dst[3 * k + 2])) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "%s: frame %d: joint %s is at (%g, %g, %g) m, beyond what a float holds (check the "
            "OFFSET and position channel values)",
            info.source_path, f, Joint15Name(k), w.x, w.y, w.z));
      }
    }
  }
  if (options.target_fps > 0) {
    out.fps = options.target_fps;
    absl::StatusOr<std::vector<float>> resampled =
        ResampleLinear(positions, kNumJoints15 * 3, out.source_fps, out.fps);
    if (!resampled.ok()) return WithPath(resampled.status(), info.source_path);
    out.positions = *std::move(resampled);
  } else {
    out.fps = out.source_fps;
    out.positions = std::move(positions);
  }
  out.num_frames = static_cast<int>(out.positions.size() / (kNumJoints15 * 3));
  return out;
}

absl::StatusOr<Clip15> LoadClip15(const std::string& path, const LoadOptions& options) {
  absl::StatusOr<MotionClip> clip = LoadMotionClip(path, options);
  if (!clip.ok()) return clip.status();
  return MotionClipToClip15(*clip, options);
}

absl::StatusOr<std::vector<std::string>> ListClipFiles(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    return absl::NotFoundError(absl::StrCat("not a directory: ", root));
  }
  std::vector<std::string> files;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", root, ": ", ec.message()));
  for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
    if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", root, ": ", ec.message()));
    if (!it->is_regular_file(ec)) continue;
    const std::string ext = LowerExtension(it->path().string());
    if (ext == "bvh" || ext == "amc") files.push_back(it->path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace transmomo::mocap
