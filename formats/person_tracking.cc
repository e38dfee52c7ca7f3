// Main-person selection and gated nearest-pose tracking; see person_tracking.h.
#include "formats/person_tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::formats {
namespace {

bool Confident(const float* p) { return !IsMissing(p[0], p[1], p[2]); }

bool HasConfidentPoint(const std::vector<float>& pose, int joints) {
  return ConfidentBox(pose.data(), joints).points > 0;
}

}  // namespace

PoseBox ConfidentBox(const float* pose, int joints) {
  PoseBox b;
  for (int j = 0; j < joints; ++j) {
    const float* p = pose + 3 * j;
    if (!Confident(p)) continue;
    b.x0 = std::min(b.x0, p[0]), b.x1 = std::max(b.x1, p[0]);
    b.y0 = std::min(b.y0, p[1]), b.y1 = std::max(b.y1, p[1]);
    ++b.points;
  }
  return b;
}

int ConfidentJoints(const float* pose, int joints) { return ConfidentBox(pose, joints).points; }

int SharedJoints(const float* a, const float* b, int joints) {
  int shared = 0;
  for (int j = 0; j < joints; ++j) shared += Confident(a + 3 * j) && Confident(b + 3 * j);
  return shared;
}

double MainPersonScore(const float* pose, int joints) {
  const PoseBox b = ConfidentBox(pose, joints);
  if (b.points == 0) return 0;
  double confidence = 0;
  for (int j = 0; j < joints; ++j) {
    if (Confident(pose + 3 * j)) confidence += pose[3 * j + 2];
  }
  const double area = double(b.x1 - b.x0) * double(b.y1 - b.y0);
  return area * confidence / joints;
}

double PoseDistance(const float* previous, const float* candidate, int joints) {
  const PoseBox b = ConfidentBox(previous, joints);
  double sum = 0;
  int shared = 0;
  for (int j = 0; j < joints; ++j) {
    const float* p = previous + 3 * j;
    const float* q = candidate + 3 * j;
    if (!Confident(p) || !Confident(q)) continue;
    sum += std::hypot(double(p[0]) - q[0], double(p[1]) - q[1]);
    ++shared;
  }
  if (shared == 0) return std::numeric_limits<double>::infinity();
  const double diagonal = b.points > 0 ? std::hypot(double(b.x1) - b.x0, double(b.y1) - b.y0) : 0.0;
  return sum / shared / std::max(diagonal, 1.0);
}

absl::StatusOr<TrackedPerson> TrackPerson(const std::vector<Candidates>& frames, int joints,
                                          const TrackingOptions& options) {
  if (joints <= 0) return absl::InvalidArgumentError("tracking: joints must be positive");
  if (options.person < 0) return absl::InvalidArgumentError("tracking: person must be >= 0");
  const size_t pose_size = static_cast<size_t>(joints) * 3;
  TrackedPerson out;
  out.data.assign(frames.size() * pose_size, 0.f);
  out.chosen.assign(frames.size(), -1);
  std::vector<float> last;  // the last pose found; empty before the first
  int last_confident = 0;   // its confident joints
  // A clip that never shows two people at once is one person: nothing to tell apart, so no
  // gate (a fast move or a detector glitch must not lose frames).
  bool single_person = true;
  for (const Candidates& c : frames) {
    if (std::count_if(c.begin(), c.end(), [&](const std::vector<float>& p) {
          return p.size() == pose_size && HasConfidentPoint(p, joints);
        }) >= 2) {
      single_person = false;
      break;
    }
  }
  for (size_t f = 0; f < frames.size(); ++f) {
    std::vector<int> people;  // candidates with at least one confident point
    for (size_t i = 0; i < frames[f].size(); ++i) {
      if (frames[f][i].size() != pose_size) {
        return absl::InvalidArgumentError(absl::StrCat("tracking: frame ", f, " candidate ", i,
                                                       " has ", frames[f][i].size(),
                                                       " numbers, expected ", pose_size));
      }
      if (HasConfidentPoint(frames[f][i], joints)) people.push_back(static_cast<int>(i));
    }
    if (people.size() >= 2) ++out.multi_person_frames;
    if (people.empty()) continue;
    int pick = -1;
    if (last.empty()) {
      std::vector<double> score(frames[f].size(), 0.0);
      for (int i : people) score[i] = MainPersonScore(frames[f][i].data(), joints);
      std::stable_sort(people.begin(), people.end(),
                       [&](int a, int b) { return score[a] > score[b]; });
      if (options.person >= static_cast<int>(people.size())) {
        return absl::InvalidArgumentError(
            absl::StrCat("person ", options.person,
                         " was asked for (0 = the main one), but the first frame with "
                         "people (frame ",
                         f, ") has only ", people.size(), " people"));
      }
      pick = people[options.person];
    } else if (single_person) {
      pick = people[0];
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (int i : people) {
        if (SharedJoints(last.data(), frames[f][i].data(), joints) <
            options.min_shared * last_confident) {
          continue;
        }
        const double d = PoseDistance(last.data(), frames[f][i].data(), joints);
        if (d < best) best = d, pick = i;
      }
      if (!(best <= options.gate)) pick = -1;
    }
    if (pick < 0) continue;
    out.chosen[f] = pick;
    last = frames[f][pick];
    last_confident = ConfidentBox(last.data(), joints).points;
    std::copy(last.begin(), last.end(), out.data.begin() + f * pose_size);
  }
  if (last.empty() && options.person > 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("person ", options.person, " was asked for, but no frame has people"));
  }
  out.untracked_frames = std::count(out.chosen.begin(), out.chosen.end(), -1);
  return out;
}

}  // namespace transmomo::formats
