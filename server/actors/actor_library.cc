// Actor profiles in the caller's namespace; see actor_library.h.
#include "server/actors/actor_library.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <utility>

#include "absl/strings/cord.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/time/clock.h"
#include "server/store/actor_id.h"
#include "server/store/keypoint_pack.h"

namespace transmomo::server {
namespace {

// A store's status about `store_id` in the caller's terms: the quoted store id becomes the
// quoted actor id, so that no message shows the namespace.
absl::Status InCallerTerms(const absl::Status& s, const std::string& store_id,
                           const std::string& actor_id) {
  if (s.ok() || store_id == actor_id) return s;
  absl::Status out(s.code(),
                   absl::StrReplaceAll(s.message(), {{absl::StrCat("\"", store_id, "\""),
                                                      absl::StrCat("\"", actor_id, "\"")}}));
  s.ForEachPayload(
      [&out](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

constexpr char kPageTokenPrefix[] = "after:";

std::string MakePageToken(const std::string& last_id) {
  return absl::WebSafeBase64Escape(absl::StrCat(kPageTokenPrefix, last_id));
}

absl::StatusOr<std::string> ParsePageToken(const std::string& token) {
  std::string raw;
  if (!absl::WebSafeBase64Unescape(token, &raw) || raw.rfind(kPageTokenPrefix, 0) != 0 ||
      !ValidateActorId(raw.substr(sizeof(kPageTokenPrefix) - 1)).ok()) {
    return absl::InvalidArgumentError(
        "page_token: not a token returned by ListActors; pass the previous response's "
        "next_page_token unchanged, or leave it empty for the first page");
  }
  return raw.substr(sizeof(kPageTokenPrefix) - 1);
}

}  // namespace

absl::Status WithField(const absl::Status& s, absl::string_view field) {
  if (s.ok()) return s;
  absl::Status out(s.code(), absl::StrCat(field, ": ", s.message()));
  s.ForEachPayload(
      [&out](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

absl::Status CheckStoredProfile(const ActorProfile& p, absl::string_view field) {
  auto corrupt = [&](const std::string& what) {
    return absl::DataLossError(
        absl::StrCat(field, ": the stored profile of actor \"", p.id, "\" is corrupt: ", what));
  };
  const Codes& c = p.codes;
  if (c.body.size() != kBodyChannels) {
    return corrupt(absl::StrCat("body has ", c.body.size(), " values, expected ", kBodyChannels));
  }
  if (c.view.size() != kViewChannels) {
    return corrupt(absl::StrCat("view has ", c.view.size(), " values, expected ", kViewChannels));
  }
  if (!c.limb_lengths.empty() && c.limb_lengths.size() != kLimbGroups) {
    return corrupt(absl::StrCat("limb_lengths has ", c.limb_lengths.size(), " values, expected ",
                                kLimbGroups, " or none"));
  }
  if (const std::string problem = LiftGeometryProblem(c.lift); !problem.empty()) {
    return corrupt(problem);
  }
  if (!AllFinite(c.body) || !AllFinite(c.view) || !AllFinite(c.limb_lengths)) {
    return corrupt("its codes are not finite");
  }
  if (!(c.placement.scale > 0) || !std::isfinite(c.placement.scale) ||
      !std::isfinite(c.placement.start_x) || !std::isfinite(c.placement.start_y)) {
    return corrupt("its placement is not finite or not positive");
  }
  if (c.width <= 0 || c.height <= 0 || !(c.fps > 0) || !std::isfinite(c.fps)) {
    return corrupt(absl::StrCat("its frame is ", c.width, " x ", c.height, " at ", c.fps, " fps"));
  }
  return absl::OkStatus();
}

ActorLibrary::ActorLibrary(ProfileStore* store, std::string model_version, int default_page_size,
                           int max_page_size)
    : store_(store),
      model_version_(std::move(model_version)),
      default_page_size_(default_page_size),
      max_page_size_(max_page_size) {}

absl::StatusOr<ActorProfile> ActorLibrary::Create(const std::string& tenant, const std::string& id,
                                                  const Codes& codes, int64_t frames,
                                                  bool overwrite, bool* replaced,
                                                  std::string keypoints) {
  if (auto s = ValidateActorId(id); !s.ok()) return s;
  ActorProfile p;
  p.id = StoreId(tenant, id);
  p.codes = codes;
  p.codes.motion = {};  // a profile keeps the body, not a motion
  p.frames = frames;
  p.created_unix_ms = absl::ToUnixMillis(absl::Now());
  p.model_version = model_version_;
  p.keypoints = std::move(keypoints);
  if (auto s = store_->Put(p, overwrite, replaced); !s.ok()) {
    return WithField(InCallerTerms(s, p.id, id), "actor_id");
  }
  p.id = id;
  return p;
}

absl::StatusOr<ActorProfile> ActorLibrary::Get(const std::string& tenant,
                                               const std::string& id) const {
  if (auto s = ValidateActorId(id); !s.ok()) return s;
  const std::string store_id = StoreId(tenant, id);
  auto p = store_->Get(store_id);
  if (!p.ok()) return WithField(InCallerTerms(p.status(), store_id, id), "actor_id");
  p->id = id;  // the caller's name for it
  return p;
}

absl::StatusOr<ActorProfile> ActorLibrary::LoadUsable(const std::string& tenant,
                                                      const std::string& id,
                                                      const std::string& field,
                                                      const Reencoder& reencode) const {
  if (auto s = ValidateActorId(id, field); !s.ok()) return s;
  const std::string store_id = StoreId(tenant, id);
  auto profile = store_->Get(store_id);
  if (!profile.ok()) return WithField(InCallerTerms(profile.status(), store_id, id), field);
  const bool stale = profile->model_version != model_version_;
  const bool incomplete = profile->codes.limb_lengths.empty() || profile->codes.lift.empty();
  if ((stale || incomplete) && reencode && !profile->keypoints.empty()) {
    return Reencode(*std::move(profile), store_id, id, field, reencode);
  }
  if (stale) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, ": actor \"", id, "\" was made by model version \"", profile->model_version,
        "\" but this server runs \"", model_version_,
        "\", and it keeps no keypoints to be made again from (it was stored by an older server); "
        "re-create it with CreateActor (overwrite = true)"));
  }
  profile->id = id;  // the caller's name for it, in every message below
  if (auto s = CheckStoredProfile(*profile, field); !s.ok()) return s;
  return profile;
}

absl::StatusOr<ActorProfile> ActorLibrary::Reencode(ActorProfile p, const std::string& store_id,
                                                    const std::string& id, const std::string& field,
                                                    const Reencoder& reencode) const {
  const StoredVersion read{p.model_version, p.created_unix_ms};
  const std::string& from = read.model_version;
  PreparedClip clip;  // the stored cleaned joints, as the pose and as what the cleaning made
  formats::KeypointClip& pose = clip.pose;
  auto xy = UnpackKeypoints(p.keypoints, &pose.frames);
  if (!xy.ok()) {
    return WithField(absl::DataLossError(absl::StrCat("the stored profile of actor \"", id,
                                                      "\" is corrupt: ", xy.status().message())),
                     field);
  }
  clip.xy = *std::move(xy);
  pose.layout = formats::KeypointLayout::kTransmomo15;
  pose.width = p.codes.width;
  pose.height = p.codes.height;
  pose.fps = p.codes.fps;
  pose.data.resize(static_cast<size_t>(pose.frames) * kJoints * 3, 1.f);
  for (int64_t i = 0; i < pose.frames * kJoints; ++i) {
    pose.data[3 * i] = clip.xy[2 * i];
    pose.data[3 * i + 1] = clip.xy[2 * i + 1];
  }
  auto codes = reencode(clip);
  if (!codes.ok()) {
    return WithField(
        absl::Status(codes.status().code(), absl::StrCat("actor \"", id,
                                                         "\" could not be made again from "
                                                         "its stored keypoints: ",
                                                         codes.status().message())),
        field);
  }
  codes->hand_size = p.codes.hand_size;  // of the detection: the stored keypoints have no hands
  p.codes = *std::move(codes);
  p.model_version = model_version_;
  p.id = store_id;
  // Only over the profile it was made from: one re-created or deleted meanwhile (by its owner,
  // on any replica) stays as it is; this call is still served from what it read.
  const absl::Status stored = store_->Replace(p, read);
  p.id = id;  // the caller's name for it from here
  reencoded_.fetch_add(1);
  if (stored.ok()) {
    spdlog::info("actor profile {} made again from its keypoints: model {} -> {}", store_id, from,
                 model_version_);
  } else if (absl::IsAborted(stored)) {
    spdlog::info("actor profile {} made again for model {} but not stored: {}", store_id,
                 model_version_, std::string(stored.message()));
  } else {
    spdlog::warn("actor profile {}: made again for model {} but not stored: {}", store_id,
                 model_version_, stored.ToString());
  }
  if (auto s = CheckStoredProfile(p, field); !s.ok()) return s;
  return p;
}

absl::Status ActorLibrary::Delete(const std::string& tenant, const std::string& id) {
  if (auto s = ValidateActorId(id); !s.ok()) return s;
  const std::string store_id = StoreId(tenant, id);
  return WithField(InCallerTerms(store_->Delete(store_id), store_id, id), "actor_id");
}

absl::StatusOr<ActorLibrary::Page> ActorLibrary::List(const std::string& tenant, int page_size,
                                                      const std::string& page_token) const {
  if (page_size < 0 || page_size > max_page_size_) {
    return absl::InvalidArgumentError(
        absl::StrCat("page_size: must be in [0, ", max_page_size_, "], got ", page_size));
  }
  const int size = page_size == 0 ? default_page_size_ : page_size;
  std::string after;
  if (!page_token.empty()) {
    auto parsed = ParsePageToken(page_token);
    if (!parsed.ok()) return parsed.status();
    after = *parsed;
  }
  bool more = false;
  auto rows = ListAfter(tenant, after, size, &more);
  if (!rows.ok()) return rows.status();
  Page page;
  page.actors = *std::move(rows);
  if (more) page.next_page_token = MakePageToken(page.actors.back().id);
  return page;
}

absl::StatusOr<std::vector<ActorProfile>> ActorLibrary::ListAfter(const std::string& tenant,
                                                                  const std::string& after,
                                                                  int size, bool* more) const {
  // One extra profile tells whether another page follows.
  std::vector<ActorProfile> page;
  if (!tenant.empty()) {
    // The tenant's store ids are contiguous in byte order: from PREFIX + after up to the first id
    // without the prefix.
    const std::string prefix = TenantPrefix(tenant);
    auto rows = store_->List(prefix + after, size + 1);
    if (!rows.ok()) {
      if (absl::IsDataLoss(rows.status())) {
        // The rows read past the tenant's last id belong to others: name none of them.
        spdlog::error("ListActors of tenant {}: {}", tenant, rows.status().ToString());
        return absl::DataLossError("a stored actor profile is corrupt (the server's log names it)");
      }
      return rows.status();
    }
    for (ActorProfile& p : *rows) {
      if (!absl::StartsWith(p.id, prefix)) break;
      p.id.erase(0, prefix.size());
      page.push_back(std::move(p));
    }
  } else {
    // No authentication: the ids without a namespace. A namespaced id "T/..." skips the whole
    // run of T's ids at once: "T/\x7f" sorts after all of them (id characters are below 0x7f).
    std::string cursor = after;
    while (static_cast<int>(page.size()) <= size) {
      auto rows = store_->List(cursor, size + 1);
      if (!rows.ok()) return rows.status();
      bool skipped = false;
      for (ActorProfile& p : *rows) {
        if (const size_t slash = p.id.find('/'); slash != std::string::npos) {
          cursor = p.id.substr(0, slash + 1) + "\x7f";
          skipped = true;
          break;
        }
        cursor = p.id;
        page.push_back(std::move(p));
        if (static_cast<int>(page.size()) > size) break;
      }
      if (!skipped && static_cast<int>(rows->size()) <= size) break;  // the store has no more
    }
  }
  *more = static_cast<int>(page.size()) > size;
  if (*more) page.resize(size);
  return page;
}

}  // namespace transmomo::server
