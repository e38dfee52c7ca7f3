// In-memory profile store (a std::map under a mutex); see profile_store.h.
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/store/profile_store.h"
#include "server/store/stored_version.h"

namespace transmomo::server {
namespace {

class MemoryProfileStore : public ProfileStore {
 public:
  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    auto it = profiles_.find(std::string(id));
    if (it == profiles_.end()) return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return it->second;
  }
  absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) override {
    absl::MutexLock lock(&mu_);
    auto it = profiles_.find(profile.id);
    const bool exists = it != profiles_.end();
    if (exists && !overwrite) {
      return absl::AlreadyExistsError(
          absl::StrCat("actor \"", profile.id, "\" already exists (set overwrite to replace it)"));
    }
    profiles_[profile.id] = profile;
    if (replaced != nullptr) *replaced = exists;
    return absl::OkStatus();
  }
  absl::Status Replace(const ActorProfile& profile, const StoredVersion& expected) override {
    absl::MutexLock lock(&mu_);
    auto it = profiles_.find(profile.id);
    if (it == profiles_.end() || !IsVersion(it->second, expected)) return Changed(profile.id);
    it->second = profile;
    return absl::OkStatus();
  }
  absl::Status Delete(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    if (profiles_.erase(std::string(id)) == 0) {
      return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    }
    return absl::OkStatus();
  }
  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    absl::MutexLock lock(&mu_);
    std::vector<ActorProfile> out;
    for (auto it = profiles_.upper_bound(std::string(after_id));
         it != profiles_.end() && static_cast<int>(out.size()) < limit; ++it) {
      out.push_back(it->second);
    }
    return out;
  }
  std::string Describe() const override { return "memory"; }

 private:
  absl::Mutex mu_;
  std::map<std::string, ActorProfile> profiles_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

std::unique_ptr<ProfileStore> NewMemoryProfileStore() {
  return std::make_unique<MemoryProfileStore>();
}

}  // namespace transmomo::server
