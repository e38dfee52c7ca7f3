// Clip checks and assembly from tracked candidates; see keypoint_clip.h.
#include "formats/keypoint_clip.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "formats/body_parts.h"
#include "formats/frame_size.h"
#include "formats/people_tracking.h"

namespace transmomo::formats {

absl::Status ValidateClip(const KeypointClip& clip) {
  const int joints = JointCount(clip.layout);
  if (clip.frames < 0 || clip.data.size() != static_cast<size_t>(clip.frames) * joints * 3) {
    return absl::InvalidArgumentError(absl::StrCat("clip data holds ", clip.data.size(),
                                                   " numbers; ", clip.frames, " frames of ", joints,
                                                   " joints need ", clip.frames * joints * 3));
  }
  const size_t hand = static_cast<size_t>(clip.frames) * kHandPoints * 3;
  for (const auto* h : {&clip.hand_left, &clip.hand_right}) {
    if (!h->empty() && h->size() != hand) {
      return absl::InvalidArgumentError(absl::StrCat("a hand holds ", h->size(), " numbers; ",
                                                     clip.frames, " frames of 21 points need ",
                                                     hand));
    }
  }
  if (!clip.face.empty() || clip.face_points != 0) {
    if (clip.face_points != kFacePoints && clip.face_points != kFacePointsWithPupils) {
      return absl::InvalidArgumentError(
          absl::StrCat("a face has ", clip.face_points, " points; 68 or 70 are read"));
    }
    const size_t face = static_cast<size_t>(clip.frames) * clip.face_points * 3;
    if (clip.face.size() != face) {
      return absl::InvalidArgumentError(absl::StrCat("the face holds ", clip.face.size(),
                                                     " numbers; ", clip.frames, " frames of ",
                                                     clip.face_points, " points need ", face));
    }
  }
  if (clip.width <= 0 || clip.height <= 0 || !(clip.fps > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("clip frame size ", clip.width, "x", clip.height,
                                                   " and rate ", clip.fps, " must be positive"));
  }
  return absl::OkStatus();
}

void SetRateAndFrameSize(const ReadOptions& options, KeypointClip* clip) {
  clip->fps = options.fps > 0 ? options.fps : 30;
  if (options.width > 0 && options.height > 0) {
    clip->width = options.width, clip->height = options.height;
  } else {
    const FrameSize size =
        InferFrameSize(clip->data.data(), clip->frames, JointCount(clip->layout));
    clip->width = size.width, clip->height = size.height;
  }
}

absl::StatusOr<KeypointClip> ClipFromCandidates(KeypointLayout layout,
                                                const std::vector<Candidates>& frames,
                                                const ReadOptions& options,
                                                std::vector<int>* chosen,
                                                std::vector<std::vector<int>>* chosen_by_track) {
  const int joints = JointCount(layout);
  absl::StatusOr<TrackedPeople> people = TrackPeople(frames, joints);
  if (!people.ok()) return people.status();
  absl::StatusOr<TrackedPerson> tracked = TrackPerson(frames, joints, options.tracking);
  const int person = options.tracking.person;
  if (!tracked.ok() && person > 0) {
    // Not among the first frame's people: a person who appears later is their track.
    const int count = static_cast<int>(people->tracks.size());
    if (person >= count) {
      return absl::InvalidArgumentError(absl::StrCat(
          "person ", person, " was asked for (0 = the main one), but the detections show ", count,
          count == 1 ? " person" : " people", " (`transmomo people` lists them)"));
    }
    tracked = TrackedPerson{};
    const PersonTrack& track = people->tracks[person];
    const size_t pose_size = static_cast<size_t>(joints) * 3;
    tracked->data.assign(frames.size() * pose_size, 0.f);
    tracked->chosen.assign(frames.size(), -1);
    std::copy(track.data.begin(), track.data.end(),
              tracked->data.begin() + track.first_frame * pose_size);
    std::copy(track.chosen.begin(), track.chosen.end(),
              tracked->chosen.begin() + track.first_frame);
    tracked->untracked_frames = std::count(tracked->chosen.begin(), tracked->chosen.end(), -1);
    tracked->multi_person_frames = people->multi_person_frames;
  }
  if (!tracked.ok()) return tracked.status();
  KeypointClip clip;
  clip.layout = layout;
  clip.frames = static_cast<int64_t>(frames.size());
  clip.data = std::move(tracked->data);
  clip.untracked_frames = tracked->untracked_frames;
  clip.multi_person_frames = tracked->multi_person_frames;
  for (const PersonTrack& t : people->tracks) {
    clip.people.push_back({t.id, t.first_frame, t.last_frame, t.seen_frames});
  }
  if (chosen != nullptr) *chosen = std::move(tracked->chosen);
  SetRateAndFrameSize(options, &clip);
  if (options.every_person) {
    for (PersonTrack& t : people->tracks) {
      KeypointClip one;
      one.layout = layout;
      one.width = clip.width, one.height = clip.height, one.fps = clip.fps;
      one.frames = t.last_frame - t.first_frame + 1;
      one.data = std::move(t.data);
      one.untracked_frames = one.frames - t.seen_frames;
      clip.everyone.push_back(std::move(one));
      if (chosen_by_track != nullptr) chosen_by_track->push_back(std::move(t.chosen));
    }
  }
  return clip;
}

KeypointClip AsScene(KeypointClip clip) {
  if (!clip.everyone.empty()) return clip;
  clip.people = {{0, 0, clip.frames - 1, clip.frames - clip.untracked_frames}};
  KeypointClip one = clip;
  one.people.clear();
  clip.everyone.push_back(std::move(one));
  return clip;
}

absl::StatusOr<std::vector<PersonToWrite>> PeopleToWrite(const KeypointClip& clip) {
  if (clip.everyone.empty()) return std::vector<PersonToWrite>{{&clip, 0}};
  if (clip.everyone.size() != clip.people.size()) {
    return absl::InvalidArgumentError(absl::StrCat("a scene of ", clip.everyone.size(),
                                                   " people has ", clip.people.size(), " spans"));
  }
  std::vector<PersonToWrite> out;
  for (size_t k = 0; k < clip.everyone.size(); ++k) {
    const KeypointClip& one = clip.everyone[k];
    const int64_t first = clip.people[k].first_frame;
    if (absl::Status s = ValidateClip(one); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("person ", k, ": ", s.message()));
    }
    if (first < 0 || first + one.frames > clip.frames) {
      return absl::InvalidArgumentError(absl::StrCat("person ", k, " spans frames ", first, "-",
                                                     first + one.frames - 1, " of a clip of ",
                                                     clip.frames));
    }
    out.push_back({&one, first});
  }
  return out;
}

KeypointClip ToOurJoints(const KeypointClip& clip) {
  KeypointClip out = clip;
  out.layout = KeypointLayout::kTransmomo15;
  if (clip.frames < 0 ||
      clip.data.size() != static_cast<size_t>(clip.frames) * JointCount(clip.layout) * 3) {
    out.frames = 0;  // data that does not fit its layout: nothing to convert
    out.data.clear(), out.hand_left.clear(), out.hand_right.clear(), out.face.clear();
    out.face_points = 0;
    return out;
  }
  out.data = ToTransmomo15(clip.layout, clip.frames, clip.data.data());
  return out;
}

}  // namespace transmomo::formats
