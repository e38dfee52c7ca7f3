// RetargetScene's casting; see scene_casting.h.
#include "server/handlers/scene_casting.h"

#include <algorithm>
#include <map>

#include "absl/strings/str_cat.h"

namespace transmomo::server {
namespace {

absl::Status Bad(const std::string& field, const std::string& message) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", message));
}

// "3 people (tracks 0-2)", "1 person (track 0)", "no people".
std::string PeopleShown(const std::vector<formats::PersonSpan>& people) {
  const size_t n = people.size();
  if (n == 0) return "no people";
  if (n == 1) return "1 person (track 0)";
  return absl::StrCat(n, " people (tracks 0-", n - 1, ")");
}

// Why `person` cannot be retargeted, "" when they can.
std::string TooShort(const formats::PersonSpan& person) {
  if (person.seen_frames >= kMinScenePersonFrames) return "";
  return absl::StrCat("track ", person.track, " is seen in ", person.seen_frames,
                      person.seen_frames == 1 ? " frame" : " frames", " (", person.first_frame, "-",
                      person.last_frame, "); a person needs at least ", kMinScenePersonFrames,
                      " to be retargeted (one motion step of the network)");
}

}  // namespace

absl::StatusOr<SceneCast> CastScene(const std::vector<std::vector<int>>& target_tracks,
                                    const std::vector<formats::PersonSpan>& people,
                                    int max_people) {
  const int n = static_cast<int>(people.size());
  const std::string shown =
      absl::StrCat("the source shows ", PeopleShown(people), "; `transmomo people` lists them");
  if (target_tracks.empty()) {
    return Bad("targets", absl::StrCat("required: one target for everyone, one per person in "
                                       "track order, or targets naming their tracks (",
                                       shown, ")"));
  }
  const bool named = !target_tracks[0].empty();
  for (size_t i = 1; i < target_tracks.size(); ++i) {
    if (target_tracks[i].empty() == named) {
      return Bad(absl::StrCat("targets[", i, "].tracks"),
                 absl::StrCat("name the tracks of every target or of none (targets[0] names ",
                              named ? "some" : "none", ")"));
    }
  }
  SceneCast cast;
  if (named) {
    std::map<int, size_t> given;  // track -> target
    for (size_t i = 0; i < target_tracks.size(); ++i) {
      for (size_t j = 0; j < target_tracks[i].size(); ++j) {
        const int track = target_tracks[i][j];
        const std::string field = absl::StrCat("targets[", i, "].tracks[", j, "]");
        if (track < 0 || track >= n) {
          return Bad(field, absl::StrCat("track ", track, " does not exist; ", shown));
        }
        if (auto it = given.find(track); it != given.end()) {
          return Bad(field, absl::StrCat("track ", track, " is already given to targets[",
                                         it->second, "]; each person goes onto one target"));
        }
        if (std::string why = TooShort(people[track]); !why.empty()) return Bad(field, why);
        given[track] = i;
      }
    }
    for (const auto& [track, target] : given) {
      cast.roles.push_back({track, static_cast<int>(target)});
    }
    for (const formats::PersonSpan& p : people) {
      if (!given.count(p.track)) {
        cast.left_out.push_back({p.track, "no target names this track"});
      }
    }
  } else if (target_tracks.size() == 1) {
    for (const formats::PersonSpan& p : people) {
      if (std::string why = TooShort(p); !why.empty()) {
        cast.left_out.push_back({p.track, why});
      } else {
        cast.roles.push_back({p.track, 0});
      }
    }
    if (cast.roles.empty()) {
      return Bad("targets", absl::StrCat("nobody to retarget: ",
                                         cast.left_out.empty() ? shown : cast.left_out[0].reason));
    }
  } else {
    if (static_cast<int>(target_tracks.size()) != n) {
      return Bad("targets",
                 absl::StrCat(target_tracks.size(), " targets for ", PeopleShown(people),
                              "; give one per person in track order, one for everyone, or name "
                              "each target's tracks (`transmomo people` lists them)"));
    }
    for (int k = 0; k < n; ++k) {
      if (std::string why = TooShort(people[k]); !why.empty()) {
        return Bad(absl::StrCat("targets[", k, "]"),
                   why + "; name the tracks of the others to leave them out");
      }
      cast.roles.push_back({people[k].track, k});
    }
  }
  if (static_cast<int>(cast.roles.size()) > max_people) {
    return Bad("targets", absl::StrCat(cast.roles.size(),
                                       " people to retarget, more than the "
                                       "server's limit of ",
                                       max_people, " per scene"));
  }
  return cast;
}

}  // namespace transmomo::server
