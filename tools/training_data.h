// What transmomo-train's --data entries hold, told apart by content: motion-capture folders
// (.bvh / .amc files anywhere below, loaded by LoadMocapCorpus) and 2D keypoint sequences in
// every input format the client reads (client/cli/clip_io.h):
//   * a folder of per-frame OpenPose JSON files (its first frame file, in natural name order,
//     has a "people" array): one sequence, multi-person frames tracked (formats/);
//   * a folder of such folders, at any depth;
//   * our JSON clip files ("transmomo.keypoints/1"), COCO keypoint results, MediaPipe dumps;
//   * NumPy .npy joint arrays.
// A 2D sequence is converted to our 15 joints and prepared exactly as inference prepares it
// (PrepareTrainingClip: missing-joint filling, smoothing, midpoints), then resampled to 30 fps.
// Sequences that cannot be prepared (a joint never seen, fewer than half of the frames with a
// torso, unreadable) and sequences shorter than one training window after resampling are
// skipped and listed in the report, never silently.
//
// OpenPose, COCO and .npy files record no frame rate: it comes from fps_by_path (the first
// pattern contained in the source's path) or default_fps; files that record one (our JSON,
// MediaPipe with "fps") keep theirs.
#ifndef TRANSMOMO_TOOLS_TRAINING_DATA_H_
#define TRANSMOMO_TOOLS_TRAINING_DATA_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "training/sequence_sampler.h"

namespace transmomo {

struct Data2dOptions {
  double default_fps = 30;  // frames per second of 2D files that record none
  std::vector<std::pair<std::string, double>> fps_by_path;  // (path substring, fps), first wins
  Clip2dOptions prepare;                                    // smoothing, validity rule, target rate
  int64_t window = 64;  // shorter sequences (after resampling) are skipped
};

struct Data2dReport {
  int sequences = 0;      // 2D sequences found, --exclude applied
  int used = 0;           // prepared and at least one window long
  int excluded = 0;       // 2D sequences skipped by --exclude
  int ignored_files = 0;  // JSON files below a --data folder that hold no keypoint format
  std::vector<std::string> skipped_invalid;  // "path: reason"
  std::vector<std::string> skipped_short;    // "path: N frames at 30 fps, a window is 64"
  int64_t frames = 0;                        // frames of the used sequences, at the target rate
  int64_t filled_points = 0;                 // (frame, joint) points filled in the used sequences
  int64_t untracked_frames = 0;  // frames of the used sequences without the followed person
};

struct TrainingData {
  std::vector<std::string> mocap_folders;  // --data entries holding .bvh / .amc files
  std::vector<std::string> folders_2d;     // --data entries that gave a used 2D sequence
  std::vector<Clip2d> clips_2d;            // the used 2D sequences
  Data2dReport report_2d;
};

// `fps` of a 2D source at `path` that records none.
double FpsForPath(const std::string& path, const Data2dOptions& options);

// Scans every --data entry. Errors, each naming the path: NotFound for a path that does not
// exist; InvalidArgument for an entry that holds neither motion capture nor a 2D sequence (a
// folder with neither, a file of another kind, a .json / .npy file given directly that is not
// a keypoint file), for a single .bvh / .amc file (pass its folder), and when 2D sequences
// were found but none could be used (the report's lists say why).
absl::StatusOr<TrainingData> FindTrainingData(const std::vector<std::string>& paths,
                                              const std::vector<std::string>& exclude,
                                              const Data2dOptions& options);

// Parses "PATTERN=FPS,PATTERN=FPS" (FPS > 0).
absl::StatusOr<std::vector<std::pair<std::string, double>>> ParseFpsRules(
    const std::vector<std::string>& rules);

}  // namespace transmomo

#endif  // TRANSMOMO_TOOLS_TRAINING_DATA_H_
