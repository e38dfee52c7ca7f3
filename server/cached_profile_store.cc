// LRU cache of profiles in front of a durable store; see profile_store.h. Reads hit the cache
// first; writes go to the backing store first and update the cache only once it succeeded.
#include <list>
#include <unordered_map>

#include "absl/synchronization/mutex.h"
#include "server/profile_store.h"

namespace transmomo::server {
namespace {

class CachedProfileStore : public ProfileStore {
 public:
  CachedProfileStore(std::unique_ptr<ProfileStore> backing, size_t capacity)
      : backing_(std::move(backing)), capacity_(capacity) {}

  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    {
      absl::MutexLock lock(&mu_);
      auto it = index_.find(std::string(id));
      if (it != index_.end()) {
        lru_.splice(lru_.begin(), lru_, it->second);
        return *it->second;
      }
    }
    auto p = backing_->Get(id);
    if (p.ok()) Remember(*p);
    return p;
  }
  absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) override {
    absl::MutexLock write_lock(&write_mu_);  // keeps the cache in the store's write order
    auto s = backing_->Put(profile, overwrite, replaced);
    if (s.ok()) Remember(profile);
    return s;
  }
  absl::Status Delete(absl::string_view id) override {
    absl::MutexLock write_lock(&write_mu_);
    Forget(id);
    return backing_->Delete(id);
  }
  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    return backing_->List(after_id, limit);
  }
  std::string Describe() const override { return backing_->Describe() + " (LRU cache)"; }

 private:
  void Remember(const ActorProfile& p) {
    if (capacity_ == 0) return;
    absl::MutexLock lock(&mu_);
    auto it = index_.find(p.id);
    if (it != index_.end()) {
      *it->second = p;
      lru_.splice(lru_.begin(), lru_, it->second);
      return;
    }
    lru_.push_front(p);
    index_[p.id] = lru_.begin();
    if (lru_.size() > capacity_) {
      index_.erase(lru_.back().id);
      lru_.pop_back();
    }
  }
  void Forget(absl::string_view id) {
    absl::MutexLock lock(&mu_);
    auto it = index_.find(std::string(id));
    if (it == index_.end()) return;
    lru_.erase(it->second);
    index_.erase(it);
  }

  std::unique_ptr<ProfileStore> backing_;
  const size_t capacity_;
  absl::Mutex write_mu_;
  absl::Mutex mu_;
  std::list<ActorProfile> lru_ ABSL_GUARDED_BY(mu_);  // most recent first
  std::unordered_map<std::string, std::list<ActorProfile>::iterator> index_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

std::unique_ptr<ProfileStore> NewCachedProfileStore(std::unique_ptr<ProfileStore> backing,
                                                    size_t capacity) {
  return std::make_unique<CachedProfileStore>(std::move(backing), capacity);
}

}  // namespace transmomo::server
