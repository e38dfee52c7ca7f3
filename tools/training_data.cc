// Finding and loading the trainer's --data entries; see training_data.h.
#include "tools/training_data.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <system_error>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "formats/coco_results.h"
#include "formats/file_io.h"
#include "formats/keypoint_file.h"
#include "formats/mediapipe_json.h"
#include "formats/openpose_reader.h"
#include "mocap/clip_loader.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

namespace fs = std::filesystem;

constexpr char kWhat2d[] =
    "2D keypoints (a folder of OpenPose JSON frames, a folder of such folders, our "
    "transmomo.keypoints/1 JSON, COCO keypoint results, MediaPipe JSON, a .npy joint array)";

bool Excluded(const std::string& path, const std::vector<std::string>& exclude) {
  for (const auto& pattern : exclude) {
    if (!pattern.empty() && absl::StrContains(path, pattern)) return true;
  }
  return false;
}

std::string Extension(const std::string& path) {
  return absl::AsciiStrToLower(fs::path(path).extension().string());
}

// A JSON value in one of the keypoint formats formats::ParseKeypointJson reads.
bool LooksLikeKeypoints(const nlohmann::json& j) {
  return (j.is_object() && j.contains("format")) || formats::LooksLikeCocoResults(j) ||
         formats::LooksLikeOpenPoseFrame(j) || formats::LooksLikeMediaPipe(j);
}

// The per-frame files ReadOpenPoseFolder would read in `dir` (empty when none).
std::vector<std::string> OpenPoseFrameFiles(const std::string& dir) {
  auto files = formats::ListFiles(dir, "_keypoints.json");
  if (files.ok() && files->empty()) files = formats::ListFiles(dir, ".json");
  return files.ok() ? *files : std::vector<std::string>{};
}

class Loader {
 public:
  Loader(const std::vector<std::string>& exclude, const Data2dOptions& options, TrainingData* out)
      : exclude_(exclude), options_(options), out_(out) {}

  // One --data entry. Returns whether it gave any 2D sequence (used or skipped).
  absl::StatusOr<bool> Entry(const std::string& path, bool* has_mocap) {
    std::error_code ec;
    *has_mocap = false;
    if (!fs::exists(path, ec)) {
      return absl::NotFoundError(absl::StrCat(path, ": no such file or directory"));
    }
    const int before = out_->report_2d.sequences;
    if (fs::is_directory(path, ec)) {
      auto mocap = mocap::ListClipFiles(path);
      if (!mocap.ok()) return mocap.status();
      for (const auto& f : *mocap) *has_mocap |= !Excluded(f, exclude_);
      if (auto s = ScanFolder(path); !s.ok()) return s;
      if (!*has_mocap && out_->report_2d.sequences == before && excluded_in_entry_ == 0) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ": neither motion capture (.bvh, .amc files) nor ", kWhat2d,
                         " was found in this folder"));
      }
    } else {
      const std::string ext = Extension(path);
      if (ext == ".bvh" || ext == ".amc" || ext == ".asf") {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": a single motion-capture file; --data takes the folder that holds them"));
      }
      if (ext != ".json" && ext != ".npy") {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ": neither a motion-capture folder (.bvh, .amc files) nor ", kWhat2d));
      }
      if (auto s = File(path, /*direct=*/true); !s.ok()) return s;
    }
    return out_->report_2d.sequences > before;
  }

 private:
  formats::ReadOptions ReadOptionsFor(const std::string& path) const {
    formats::ReadOptions o;
    o.fps = FpsForPath(path, options_);
    return o;
  }

  // Whether `path` is a 2D source to load; counts it.
  bool Take(const std::string& path) {
    if (Excluded(path, exclude_)) {
      ++out_->report_2d.excluded;
      ++excluded_in_entry_;
      return false;
    }
    ++out_->report_2d.sequences;
    return true;
  }

  absl::Status ScanFolder(const std::string& root) {
    excluded_in_entry_ = 0;
    std::set<std::string> dirs = {root};
    std::error_code ec;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
    if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", root, ": ", ec.message()));
    for (const fs::recursive_directory_iterator end; it != end; it.increment(ec)) {
      if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", root, ": ", ec.message()));
      if (it->is_directory(ec)) dirs.insert(it->path().string());
    }
    for (const auto& dir : dirs) {  // sorted: a reproducible order of sequences
      const std::vector<std::string> frames = OpenPoseFrameFiles(dir);
      bool openpose = false;
      if (!frames.empty()) {
        auto first = formats::ReadJsonFile(frames.front());
        openpose = first.ok() && formats::LooksLikeOpenPoseFrame(*first);
      }
      if (openpose) {
        if (Take(dir)) Add(dir, formats::ReadKeypointFile(dir, ReadOptionsFor(dir)));
      } else {
        auto json = formats::ListFiles(dir, ".json");
        for (const auto& f : json.ok() ? *json : std::vector<std::string>{}) {
          if (auto s = File(f, /*direct=*/false); !s.ok()) return s;
        }
      }
      auto upper = formats::ListFiles(dir, ".NPY");
      auto npy = formats::ListFiles(dir, ".npy");
      for (const auto* list : {&npy, &upper}) {
        if (!list->ok()) continue;
        for (const auto& f : **list) {
          if (auto s = File(f, /*direct=*/false); !s.ok()) return s;
        }
      }
    }
    return absl::OkStatus();
  }

  // A .json or .npy file. Given directly, a file that is no keypoint file is an error; found in
  // a folder, a JSON file of another kind is ignored (counted) and a broken keypoint file is
  // skipped with its reason.
  absl::Status File(const std::string& path, bool direct) {
    if (Extension(path) == ".npy") {
      if (!Take(path)) return absl::OkStatus();
      auto clip = formats::ReadKeypointFile(path, ReadOptionsFor(path));
      if (!clip.ok() && direct) return clip.status();
      Add(path, std::move(clip));
      return absl::OkStatus();
    }
    auto j = formats::ReadJsonFile(path);
    if (!j.ok()) {
      if (direct) return j.status();
      ++out_->report_2d.ignored_files;
      return absl::OkStatus();
    }
    if (!LooksLikeKeypoints(*j)) {
      if (direct) {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ": neither a motion-capture folder nor ", kWhat2d));
      }
      ++out_->report_2d.ignored_files;
      return absl::OkStatus();
    }
    if (!Take(path)) return absl::OkStatus();
    auto clip = formats::ParseKeypointJson(*j, path, ReadOptionsFor(path));
    if (!clip.ok() && direct) return clip.status();
    Add(path, std::move(clip));
    return absl::OkStatus();
  }

  void Add(const std::string& path, absl::StatusOr<formats::KeypointClip> clip) {
    Data2dReport& r = out_->report_2d;
    if (!clip.ok()) {
      r.skipped_invalid.push_back(std::string(clip.status().message()));
      return;
    }
    const formats::KeypointClip ours = formats::ToOurJoints(*clip);
    Keypoints2d input;
    input.frames = ours.frames;
    input.xy.reserve(ours.frames * kNumJoints * 2);
    input.confidence.reserve(ours.frames * kNumJoints);
    for (int64_t i = 0; i < ours.frames * kNumJoints; ++i) {
      input.xy.push_back(ours.data[i * 3]);
      input.xy.push_back(ours.data[i * 3 + 1]);
      input.confidence.push_back(ours.data[i * 3 + 2]);
    }
    auto prepared = PrepareTrainingClip(input, ours.fps, options_.prepare);
    if (!prepared.ok()) {
      r.skipped_invalid.push_back(absl::StrCat(path, ": ", prepared.status().message()));
      return;
    }
    if (prepared->frames < options_.window) {
      r.skipped_short.push_back(absl::StrFormat(
          "%s: %d frames at %g fps (%d at %g fps), a window is %d", path, prepared->frames,
          options_.prepare.target_fps, ours.frames, ours.fps, options_.window));
      return;
    }
    prepared->name = path;
    ++r.used;
    r.frames += prepared->frames;
    r.filled_points += prepared->filled_points;
    r.untracked_frames += clip->untracked_frames;
    out_->clips_2d.push_back(*std::move(prepared));
  }

  const std::vector<std::string>& exclude_;
  const Data2dOptions& options_;
  TrainingData* out_;
  int excluded_in_entry_ = 0;
};

}  // namespace

double FpsForPath(const std::string& path, const Data2dOptions& options) {
  for (const auto& [pattern, fps] : options.fps_by_path) {
    if (!pattern.empty() && absl::StrContains(path, pattern)) return fps;
  }
  return options.default_fps;
}

absl::StatusOr<std::vector<std::pair<std::string, double>>> ParseFpsRules(
    const std::vector<std::string>& rules) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& rule : rules) {
    if (rule.empty()) continue;
    const size_t eq = rule.rfind('=');
    double fps = 0;
    if (eq == std::string::npos || eq == 0 || !absl::SimpleAtod(rule.substr(eq + 1), &fps) ||
        !(fps > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("frame-rate rule \"", rule, "\" must be PATTERN=FPS with FPS > 0"));
    }
    out.emplace_back(rule.substr(0, eq), fps);
  }
  return out;
}

absl::StatusOr<TrainingData> FindTrainingData(const std::vector<std::string>& paths,
                                              const std::vector<std::string>& exclude,
                                              const Data2dOptions& options) {
  TrainingData data;
  Loader loader(exclude, options, &data);
  for (const auto& path : paths) {
    bool has_mocap = false;
    const int used_before = data.report_2d.used;
    auto has_2d = loader.Entry(path, &has_mocap);
    if (!has_2d.ok()) return has_2d.status();
    if (has_mocap) data.mocap_folders.push_back(path);
    if (data.report_2d.used > used_before) data.folders_2d.push_back(path);
  }
  const Data2dReport& r = data.report_2d;
  if (r.sequences > 0 && r.used == 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "none of the %d 2D sequences can be trained on: %d cannot be prepared, %d are shorter "
        "than one %d-frame window at %g fps (first: %s)",
        r.sequences, r.skipped_invalid.size(), r.skipped_short.size(), options.window,
        options.prepare.target_fps,
        !r.skipped_invalid.empty() ? r.skipped_invalid.front() : r.skipped_short.front()));
  }
  return data;
}

}  // namespace transmomo
