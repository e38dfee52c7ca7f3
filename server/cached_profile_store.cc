// LRU cache of profiles in front of a durable store; see profile_store.h. Reads hit the cache
// first; writes go to the backing store first and update the cache only once it succeeded.
//
// Consistency: `rw_` orders cache fills against writes. Put and Delete hold it exclusively
// across the backing write and the cache update; a Get that misses holds it shared across the
// backing read and the cache insert, so no write can land between the two (a Delete or an
// overwriting Put is never undone by a stale fill). Cache hits only take `mu_`.
#include <list>
#include <optional>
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
    if (auto hit = Lookup(id); hit.has_value()) return *std::move(hit);
    absl::ReaderMutexLock fill_lock(&rw_);  // excludes writers until the fill is done
    auto p = backing_->Get(id);
    if (p.ok()) Remember(*p);
    return p;
  }
  absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) override {
    absl::WriterMutexLock write_lock(&rw_);
    auto s = backing_->Put(profile, overwrite, replaced);
    if (s.ok()) {
      Remember(profile);
    } else if (!absl::IsAlreadyExists(s)) {
      Forget(profile.id);  // the store's state is unknown: never serve a cached copy
    }
    return s;
  }
  absl::Status Delete(absl::string_view id) override {
    absl::WriterMutexLock write_lock(&rw_);
    auto s = backing_->Delete(id);
    Forget(id);  // after the write (also when it failed: forgetting is always safe)
    return s;
  }
  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    return backing_->List(after_id, limit);
  }
  std::string Describe() const override { return backing_->Describe() + " (LRU cache)"; }

 private:
  std::optional<ActorProfile> Lookup(absl::string_view id) {
    absl::MutexLock lock(&mu_);
    auto it = index_.find(std::string(id));
    if (it == index_.end()) return std::nullopt;
    lru_.splice(lru_.begin(), lru_, it->second);
    return *it->second;
  }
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
  absl::Mutex rw_;  // writers exclusive; cache fills shared (see the file comment)
  absl::Mutex mu_;  // the cache itself
  std::list<ActorProfile> lru_ ABSL_GUARDED_BY(mu_);  // most recent first
  std::unordered_map<std::string, std::list<ActorProfile>::iterator> index_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

std::unique_ptr<ProfileStore> NewCachedProfileStore(std::unique_ptr<ProfileStore> backing,
                                                    size_t capacity) {
  return std::make_unique<CachedProfileStore>(std::move(backing), capacity);
}

}  // namespace transmomo::server
