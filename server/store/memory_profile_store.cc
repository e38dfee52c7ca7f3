// In-memory profile store: each profile's StoredProfile bytes (profile_codec.h) in a std::map
// under a mutex, with the model version and creation time its Replace checks; see
// profile_store.h.
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/store/profile_codec.h"
#include "server/store/profile_store.h"
#include "server/store/stored_version.h"

namespace transmomo::server {
namespace {

class MemoryProfileStore : public ProfileStore {
 public:
  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    auto it = entries_.find(std::string(id));
    if (it == entries_.end()) return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return DecodeProfile(id, it->second.bytes);
  }
  absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) override {
    auto entry = MakeEntry(profile);
    if (!entry.ok()) return entry.status();
    absl::MutexLock lock(&mu_);
    auto it = entries_.find(profile.id);
    const bool exists = it != entries_.end();
    if (exists && !overwrite) {
      return absl::AlreadyExistsError(
          absl::StrCat("actor \"", profile.id, "\" already exists (set overwrite to replace it)"));
    }
    entries_[profile.id] = *std::move(entry);
    if (replaced != nullptr) *replaced = exists;
    return absl::OkStatus();
  }
  absl::Status Replace(const ActorProfile& profile, const StoredVersion& expected) override {
    auto entry = MakeEntry(profile);
    if (!entry.ok()) return entry.status();
    absl::MutexLock lock(&mu_);
    auto it = entries_.find(profile.id);
    if (it == entries_.end() || !IsVersion(it->second.version, expected)) {
      return Changed(profile.id);
    }
    it->second = *std::move(entry);
    return absl::OkStatus();
  }
  absl::Status Delete(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    if (entries_.erase(std::string(id)) == 0) {
      return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    }
    return absl::OkStatus();
  }
  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    absl::MutexLock lock(&mu_);
    std::vector<ActorProfile> out;
    for (auto it = entries_.upper_bound(std::string(after_id));
         it != entries_.end() && static_cast<int>(out.size()) < limit; ++it) {
      auto p = DecodeProfile(it->first, it->second.bytes);
      if (!p.ok()) return p.status();
      out.push_back(*std::move(p));
    }
    return out;
  }
  std::string Describe() const override { return "memory"; }

 private:
  struct Entry {
    std::string bytes;  // StoredProfile
    StoredVersion version;
  };

  static absl::StatusOr<Entry> MakeEntry(const ActorProfile& profile) {
    auto bytes = EncodeProfile(profile);
    if (!bytes.ok()) return bytes.status();
    return Entry{*std::move(bytes), {profile.model_version, profile.created_unix_ms}};
  }

  absl::Mutex mu_;
  std::map<std::string, Entry> entries_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

std::unique_ptr<ProfileStore> NewMemoryProfileStore() {
  return std::make_unique<MemoryProfileStore>();
}

}  // namespace transmomo::server
