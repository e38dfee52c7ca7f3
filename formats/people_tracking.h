// Following every person of a multi-person detection sequence (any keypoint layout): one track
// per person, identities kept through crossings and short occlusions, people entering and
// leaving.
//
// Input: per frame, the candidate people of a detector, each [joints, 3] (x, y, confidence;
// pixels), as TrackPerson (person_tracking.h) takes them; a candidate without any confident
// point is ignored.
// Rule, frame by frame:
//  * Each live track predicts its pose in this frame: its last pose moved by its velocity (the
//    mean motion per frame of the joints confident in two sightings running, smoothed) times
//    the frames since it was last seen.
//  * A candidate may continue a track when it shares at least
//    PeopleTrackingOptions::min_shared of the track's last confident joints and its
//    PoseDistance() to the prediction, or to the last pose when that is nearer, is at most
//    `gate`. Pairs are taken cheapest first (at
//    equal distance, the track seen more recently first), each track and candidate at most
//    once (greedy assignment).
//  * A candidate left over that could have continued a track taken in this frame is a piece of
//    that person (a detector that split the body in two, or saw it twice): its joints fill
//    those the track's detection lacks in this frame (PersonTrack::data; `chosen` keeps the
//    main piece), and it starts no track. So a person who appears overlapping another gets a
//    track once they stand apart.
//  * Any other candidate left over starts a new track.
//  * A track not seen for more than `max_gap_frames` frames ends: a person who leaves and comes
//    back within that many frames (and is found again where the track predicts) is the same
//    track, one who comes back later is a new track.
//  * A clip in which no frame has two or more people is one person: a single track takes every
//    detection, without gate or gap (what TrackPerson does too).
// Numbering: the tracks present in the first frame with people come first, ranked by
// MainPersonScore() in that frame (so track k is the person TrackingOptions::person = k
// follows from there), then the others in the order they appear (ties by that score).
#ifndef TRANSMOMO_FORMATS_PEOPLE_TRACKING_H_
#define TRANSMOMO_FORMATS_PEOPLE_TRACKING_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "formats/person_tracking.h"

namespace transmomo::formats {

struct PeopleTrackingOptions {
  double gate = 0.5;        // largest PoseDistance() to a track's prediction still accepted
  double min_shared = 0.5;  // fraction of a track's last confident joints a candidate needs
  int max_gap_frames = 30;  // frames a track may go unseen and still continue (1 s at 30 fps)
};

struct PersonTrack {
  int id = 0;               // 0, 1, ... (numbering above)
  int64_t first_frame = 0;  // the first and last frames it is seen in, inclusive
  int64_t last_frame = 0;
  int64_t seen_frames = 0;  // frames it is seen in (gaps excluded)
  std::vector<int> chosen;  // [frames]: index into that frame's candidates, -1 = not seen
  std::vector<float> data;  // [frames, joints, 3]; all zeros where not seen
};

struct TrackedPeople {
  std::vector<PersonTrack> tracks;  // by id
  int64_t multi_person_frames = 0;  // frames with two or more candidates
};

// Every candidate must hold joints * 3 numbers (InvalidArgument otherwise); `joints` > 0.
absl::StatusOr<TrackedPeople> TrackPeople(const std::vector<Candidates>& frames, int joints,
                                          const PeopleTrackingOptions& options = {});

}  // namespace transmomo::formats

#endif  // TRANSMOMO_FORMATS_PEOPLE_TRACKING_H_
