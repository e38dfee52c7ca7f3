// Multi-person tracking by predicted nearest pose with greedy assignment; see people_tracking.h.
#include "formats/people_tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

// Whether PoseDistance(reference, candidate) must exceed `gate`: every joint of either lies in
// its box, so when the boxes stand apart by more than gate x the reference's diagonal (at least
// 1 px, as PoseDistance divides by), so does every shared joint. Exact, and cheap.
bool SurelyBeyond(const PoseBox& reference, const PoseBox& candidate, double gate) {
  // Without a confident point in either there is no shared joint: PoseDistance is +infinity.
  if (reference.points == 0 || candidate.points == 0) return true;
  const double diagonal = std::max(
      1.0, std::hypot(double(reference.x1) - reference.x0, double(reference.y1) - reference.y0));
  const double apart_x = std::max(candidate.x0 - reference.x1, reference.x0 - candidate.x1);
  const double apart_y = std::max(candidate.y0 - reference.y1, reference.y0 - candidate.y1);
  return std::max(apart_x, apart_y) > gate * diagonal;
}

// What a track knows between frames.
struct TrackState {
  std::vector<float> last;       // its last pose [joints, 3]
  PoseBox last_box;              // that pose's confident points (last_box.points of them)
  int64_t last_seen = -1;        // its frame
  double vx = 0, vy = 0;         // its velocity, pixels per frame
  std::vector<float> predicted;  // its pose predicted for the frame being matched
  PoseBox predicted_box;
  bool seen_twice = false;
};

// The track's last pose moved by its velocity to frame f.
std::vector<float> Predicted(const TrackState& t, int64_t f, int joints) {
  std::vector<float> p = t.last;
  const double steps = static_cast<double>(f - t.last_seen);
  for (int j = 0; j < joints; ++j) {
    if (IsMissing(p[3 * j], p[3 * j + 1], p[3 * j + 2])) continue;
    p[3 * j] += static_cast<float>(t.vx * steps);
    p[3 * j + 1] += static_cast<float>(t.vy * steps);
  }
  return p;
}

// The mean motion (pixels) of the joints confident in both poses; false when none is.
bool SharedMotion(const std::vector<float>& from, const std::vector<float>& to, int joints,
                  double* dx, double* dy) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int j = 0; j < joints; ++j) {
    const float* a = from.data() + 3 * j;
    const float* b = to.data() + 3 * j;
    if (IsMissing(a[0], a[1], a[2]) || IsMissing(b[0], b[1], b[2])) continue;
    sx += b[0] - a[0], sy += b[1] - a[1], ++n;
  }
  *dx = n > 0 ? sx / n : 0, *dy = n > 0 ? sy / n : 0;
  return n > 0;
}

void See(PersonTrack* track, TrackState* state, const std::vector<float>& pose, int64_t f, int pick,
         int joints) {
  double dx = 0, dy = 0;
  if (track->seen_frames == 0) {
    track->first_frame = f;
  } else if (SharedMotion(state->last, pose, joints, &dx, &dy)) {
    const double steps = static_cast<double>(f - state->last_seen);
    // Smoothed, so that one jittery detection does not send the prediction astray.
    const double w = state->seen_twice ? 0.5 : 1.0;
    state->vx += w * (dx / steps - state->vx);
    state->vy += w * (dy / steps - state->vy);
    state->seen_twice = true;
  }
  state->last = pose;
  state->last_box = ConfidentBox(pose.data(), joints);
  state->last_seen = f;
  track->last_frame = f;
  ++track->seen_frames;
  // The track's frames grow to f, those it was not seen in (-1, zeros).
  const size_t span = static_cast<size_t>(f - track->first_frame) + 1;
  track->chosen.resize(span, -1);
  track->data.resize(span * pose.size(), 0.f);
  track->chosen[span - 1] = pick;
  std::copy(pose.begin(), pose.end(), track->data.end() - pose.size());
}

// The joints of `piece` [joints, 3] that `pose` lacks, copied into it.
void FillMissing(const std::vector<float>& piece, int joints, float* pose) {
  for (int j = 0; j < joints; ++j) {
    const float* q = piece.data() + 3 * j;
    float* p = pose + 3 * j;
    if (IsMissing(p[0], p[1], p[2]) && !IsMissing(q[0], q[1], q[2])) std::copy(q, q + 3, p);
  }
}

// Ids as people_tracking.h numbers them: the tracks of the first frame with people by their
// MainPersonScore there, then the others by their first frame (ties by score).
void Number(int64_t first_people_frame, int joints, std::vector<PersonTrack>* tracks) {
  std::vector<double> score(tracks->size());
  for (size_t i = 0; i < tracks->size(); ++i) {
    const PersonTrack& t = (*tracks)[i];
    score[i] = MainPersonScore(t.data.data(), joints);  // its first frame
  }
  std::vector<size_t> order(tracks->size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const PersonTrack &ta = (*tracks)[a], &tb = (*tracks)[b];
    const bool a_first = ta.first_frame == first_people_frame;
    const bool b_first = tb.first_frame == first_people_frame;
    if (a_first != b_first) return a_first;
    if (ta.first_frame != tb.first_frame) return ta.first_frame < tb.first_frame;
    return score[a] > score[b];
  });
  std::vector<PersonTrack> numbered;
  numbered.reserve(tracks->size());
  for (size_t i : order) {
    numbered.push_back(std::move((*tracks)[i]));
    numbered.back().id = static_cast<int>(numbered.size()) - 1;
  }
  *tracks = std::move(numbered);
}

}  // namespace

absl::StatusOr<TrackedPeople> TrackPeople(const std::vector<Candidates>& frames, int joints,
                                          const PeopleTrackingOptions& options) {
  if (joints <= 0) return absl::InvalidArgumentError("tracking: joints must be positive");
  const size_t pose_size = static_cast<size_t>(joints) * 3;
  // Per frame, the candidates with at least one confident point.
  std::vector<std::vector<int>> people(frames.size());
  bool single_person = true;
  TrackedPeople out;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (size_t i = 0; i < frames[f].size(); ++i) {
      if (frames[f][i].size() != pose_size) {
        return absl::InvalidArgumentError(absl::StrCat("tracking: frame ", f, " candidate ", i,
                                                       " has ", frames[f][i].size(),
                                                       " numbers, expected ", pose_size));
      }
      if (ConfidentJoints(frames[f][i].data(), joints) > 0) {
        people[f].push_back(static_cast<int>(i));
      }
    }
    if (people[f].size() >= 2) single_person = false, ++out.multi_person_frames;
  }
  std::vector<PersonTrack>& tracks = out.tracks;
  std::vector<TrackState> states;
  auto start_track = [&] {
    tracks.emplace_back();
    states.emplace_back();
    return tracks.size() - 1;
  };
  std::vector<size_t> live;  // tracks that may still continue
  int64_t first_people_frame = -1;
  for (size_t f = 0; f < frames.size(); ++f) {
    const int64_t frame = static_cast<int64_t>(f);
    if (people[f].empty()) continue;
    if (first_people_frame < 0) first_people_frame = frame;
    if (single_person) {  // one person: every detection, no gate, no gap
      const size_t t = tracks.empty() ? start_track() : 0;
      See(&tracks[t], &states[t], frames[f][people[f][0]], frame, people[f][0], joints);
      continue;
    }
    // The live tracks (ended ones stay ended), each with its prediction for this frame.
    live.erase(std::remove_if(live.begin(), live.end(),
                              [&](size_t t) {
                                return frame - states[t].last_seen - 1 > options.max_gap_frames;
                              }),
               live.end());
    for (size_t t : live) {
      TrackState& s = states[t];
      s.predicted = Predicted(s, frame, joints);
      s.predicted_box = ConfidentBox(s.predicted.data(), joints);
    }
    std::vector<PoseBox> boxes(frames[f].size());
    for (int i : people[f]) boxes[i] = ConfidentBox(frames[f][i].data(), joints);
    // How near candidate i is to track t: its prediction, or where it was last seen when that
    // is nearer (the prediction is off); +infinity when both are surely beyond the gate.
    auto distance = [&](size_t t, int i) {
      const TrackState& s = states[t];
      const float* candidate = frames[f][i].data();
      double d = std::numeric_limits<double>::infinity();
      if (!SurelyBeyond(s.predicted_box, boxes[i], options.gate)) {
        d = PoseDistance(s.predicted.data(), candidate, joints);
      }
      if (!SurelyBeyond(s.last_box, boxes[i], options.gate)) {
        d = std::min(d, PoseDistance(s.last.data(), candidate, joints));
      }
      return d;
    };
    // Every acceptable (distance, frames unseen, track, candidate), cheapest first; at equal
    // distance (one person in front of the other) the track seen last goes first.
    std::vector<std::tuple<double, int64_t, size_t, int>> pairs;
    for (size_t t : live) {
      const TrackState& s = states[t];
      for (int i : people[f]) {
        const double d = distance(t, i);
        if (!(d <= options.gate)) continue;
        if (SharedJoints(s.last.data(), frames[f][i].data(), joints) <
            options.min_shared * s.last_box.points) {
          continue;
        }
        pairs.emplace_back(d, frame - s.last_seen, t, i);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> candidate_taken(frames[f].size(), false);
    auto taken = [&](size_t t) { return states[t].last_seen == frame; };
    for (const auto& [d, unseen, t, i] : pairs) {
      if (taken(t) || candidate_taken[i]) continue;
      candidate_taken[i] = true;
      See(&tracks[t], &states[t], frames[f][i], frame, i, joints);
    }
    // A candidate left over that lies on a track taken in this frame (within the gate, however
    // few joints they share) is a piece of that person (a detector that split one body in two,
    // or saw it twice): its joints fill those the track's detection lacks, and it starts no
    // track of its own.
    for (int i : people[f]) {
      if (candidate_taken[i]) continue;
      size_t nearest = tracks.size();
      double best = options.gate;
      for (size_t t : live) {
        if (!taken(t)) continue;
        const double d = distance(t, i);
        if (d <= best) best = d, nearest = t;
      }
      if (nearest == tracks.size()) continue;
      candidate_taken[i] = true;
      float* pose = tracks[nearest].data.data() + tracks[nearest].data.size() - pose_size;
      FillMissing(frames[f][i], joints, pose);
      std::copy(pose, pose + pose_size, states[nearest].last.begin());
      states[nearest].last_box = ConfidentBox(pose, joints);
    }
    for (int i : people[f]) {
      if (candidate_taken[i]) continue;
      const size_t t = start_track();
      live.push_back(t);
      See(&tracks[t], &states[t], frames[f][i], frame, i, joints);
    }
  }
  Number(first_people_frame, joints, &tracks);
  return out;
}

}  // namespace transmomo::formats
