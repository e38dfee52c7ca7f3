// A 2D keypoint sequence as read from a detector file, the options every reader takes, and
// the step every multi-person reader shares (tracking, then frame size and rate).
#ifndef TRANSMOMO_FORMATS_KEYPOINT_CLIP_H_
#define TRANSMOMO_FORMATS_KEYPOINT_CLIP_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "formats/keypoint_layouts.h"
#include "formats/person_tracking.h"

namespace transmomo::formats {

// One person of a file's detections as formats/people_tracking.h tracks them.
struct PersonSpan {
  int track = 0;            // track k is the person ReadOptions::tracking.person = k follows when
                            // they are in the first frame with people
  int64_t first_frame = 0;  // the first and last frames they are seen in, inclusive
  int64_t last_frame = 0;
  int64_t seen_frames = 0;  // frames they are seen in
};

struct KeypointClip {
  KeypointLayout layout = KeypointLayout::kTransmomo15;
  int width = 0, height = 0;  // video frame, pixels
  double fps = 0;             // frames per second
  int64_t frames = 0;
  std::vector<float> data;  // [frames, JointCount(layout), 3] (x, y, confidence), pixels
  // Whole-body points beside the body (formats/body_parts.h orders), pixels, each
  // [frames, points, 3] or empty when the file has none; missing points (0, 0, 0).
  std::vector<float> hand_left;   // [frames, 21, 3]
  std::vector<float> hand_right;  // [frames, 21, 3]
  std::vector<float> face;        // [frames, face_points, 3]
  int face_points = 0;            // 0 (no face), 68 or 70
  // The file gave coordinates normalized to the frame ([0, 1], POSE_KEYPOINT of ComfyUI's
  // OpenPose node) and the reader multiplied them by the frame size: `data` and the parts are
  // pixels either way; writers of formats that can hold either kind (POSE_KEYPOINT) write
  // normalized coordinates back for such a clip.
  bool normalized_input = false;
  // Frames where the followed person was not found (files of one person: frames without any
  // point), and frames where the detector saw two or more people.
  int64_t untracked_frames = 0;
  int64_t multi_person_frames = 0;
  // Every person the detections show, by track (TrackPeople); empty for files of one person
  // (our JSON, NumPy) and files without people.
  std::vector<PersonSpan> people;
  // With ReadOptions::every_person, each of `people` as a clip of its own (in the same order):
  // the frames [first_frame, last_frame] of that track, (0, 0, 0) where it is not seen, its
  // hands and face where the file has them, the frame and rate of this clip; else empty.
  // A scene to write (a RetargetScene result) is a clip with `everyone` and their `people`
  // spans: the multi-person writers (OpenPose folders, POSE_KEYPOINT) write all of them.
  std::vector<KeypointClip> everyone;
};

// `clip` as a scene: as it is when it has `everyone`; else (a clip of one person: our JSON,
// NumPy, a sequence) a scene of one: `everyone` the clip itself, `people` track 0 over every
// frame, seen where it was tracked.
KeypointClip AsScene(KeypointClip clip);

// One person a writer writes and the clip frame of its frame 0.
struct PersonToWrite {
  const KeypointClip* clip = nullptr;
  int64_t first_frame = 0;
};

// The people of `clip` a multi-person writer writes, in track order: its `everyone` with their
// spans' first frames (a scene), or the clip itself from frame 0. InvalidArgument when a
// person's clip fails ValidateClip, when `everyone` and `people` differ in size, or when a
// person reaches past the clip's frames.
absl::StatusOr<std::vector<PersonToWrite>> PeopleToWrite(const KeypointClip& clip);

struct ReadOptions {
  // Frame size in pixels for files that do not record one (0 = InferFrameSize()), and the
  // size that normalized coordinates (MediaPipe) refer to when the file lacks it.
  int width = 0, height = 0;
  double fps = 30;                       // frames per second for files that do not record one
  std::optional<KeypointLayout> layout;  // nullopt = the reader decides (auto-detect)
  TrackingOptions tracking;              // which person of multi-person files
  bool every_person = false;             // also KeypointClip::everyone (multi-person files)
};

// InvalidArgument unless data holds frames * JointCount(layout) * 3 numbers, each hand is empty
// or frames * 21 * 3 numbers, the face is empty or frames * face_points * 3 with face_points 68
// or 70, and the frame size and rate are positive.
absl::Status ValidateClip(const KeypointClip& clip);

// Sets the clip's rate (options.fps when > 0, else 30) and frame size (options' when both are
// > 0, else InferFrameSize() of its data), for the readers of files that do not record them.
void SetRateAndFrameSize(const ReadOptions& options, KeypointClip* clip);

// Tracks options.tracking's person through `frames` (each candidate [JointCount(layout), 3])
// and fills the frame size and rate (SetRateAndFrameSize) and `people` (TrackPeople). A person
// among the first frame's people follows TrackPerson's rule; a higher number is that track of
// TrackPeople (someone who appears later); InvalidArgument beyond the last track. `chosen`, when
// given, receives the person's candidate index in each frame (-1 = not found;
// TrackedPerson::chosen), for readers that take more of that person than its body (hands, face:
// formats/person_parts.h). With options.every_person also `everyone` (bodies only), and
// `chosen_by_track`, when given, each track's candidate index in each frame of its span.
absl::StatusOr<KeypointClip> ClipFromCandidates(
    KeypointLayout layout, const std::vector<Candidates>& frames, const ReadOptions& options,
    std::vector<int>* chosen = nullptr, std::vector<std::vector<int>>* chosen_by_track = nullptr);

// The same clip with layout kTransmomo15 (ToTransmomo15 of the data); a clip whose data does not
// hold frames x JointCount(layout) x 3 numbers gives 0 frames (its frame and rate kept).
KeypointClip ToOurJoints(const KeypointClip& clip);

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_KEYPOINT_CLIP_H_
