// LRU cache of profiles in front of a durable store, each entry served for a bounded time; see
// profile_store.h. Reads hit the cache first; writes go to the backing store first and update
// the cache only once it succeeded.
//
// Consistency within this process: `rw_` orders cache fills against writes. Put and Delete hold
// it exclusively across the backing write and the cache update; a Get that misses holds it
// shared across the backing read and the cache insert, so no write can land between the two (a
// Delete or an overwriting Put is never undone by a stale fill). Cache hits only take `mu_`.
//
// Writes by others (other replicas on the same Redis): an entry expires `ttl` after the clock
// reading taken just *before* the backing read or write that produced it. Any change made by
// someone else after that reading is at least as late, so the entry is gone by `ttl` after the
// change; a change before it was already visible to that read (or was overwritten by that write).
//
// cache_stats(): hits and misses of Get, and evictions for the capacity (relaxed atomics).
#include <atomic>
#include <list>
#include <optional>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/store/profile_store.h"

namespace transmomo::server {
namespace {

class CachedProfileStore : public ProfileStore {
 public:
  CachedProfileStore(std::unique_ptr<ProfileStore> backing, size_t capacity, absl::Duration ttl,
                     std::function<absl::Time()> clock)
      : backing_(std::move(backing)), capacity_(capacity), ttl_(ttl), clock_(std::move(clock)) {}

  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    if (auto hit = Lookup(id); hit.has_value()) {
      hits_.fetch_add(1, std::memory_order_relaxed);
      return *std::move(hit);
    }
    misses_.fetch_add(1, std::memory_order_relaxed);
    absl::ReaderMutexLock fill_lock(&rw_);  // excludes writers until the fill is done
    const absl::Time read_at = clock_();
    auto p = backing_->Get(id);
    if (p.ok()) Remember(*p, read_at);
    return p;
  }
  absl::Status Put(const ActorProfile& profile, bool overwrite, bool* replaced) override {
    absl::WriterMutexLock write_lock(&rw_);
    const absl::Time written_at = clock_();
    auto s = backing_->Put(profile, overwrite, replaced);
    if (s.ok()) {
      Remember(profile, written_at);
    } else {
      // Unknown state (a failed write), or ALREADY_EXISTS: the id may have been re-created
      // elsewhere. Forgetting is always safe.
      Forget(profile.id);
    }
    return s;
  }
  absl::Status Replace(const ActorProfile& profile, const StoredVersion& expected) override {
    absl::WriterMutexLock write_lock(&rw_);
    const absl::Time written_at = clock_();
    auto s = backing_->Replace(profile, expected);
    if (s.ok()) {
      Remember(profile, written_at);
    } else {
      Forget(profile.id);  // ABORTED: the cached copy may be the one that changed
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
  std::string Describe() const override {
    std::string out = absl::StrCat(backing_->Describe(), " (LRU cache of ", capacity_, " profiles");
    if (ttl_ != absl::InfiniteDuration()) {
      absl::StrAppend(&out, ", each served for at most ", absl::FormatDuration(ttl_));
    }
    return out + ")";
  }
  std::optional<ProfileCacheStats> cache_stats() const override {
    ProfileCacheStats stats;
    stats.hits = hits_.load(std::memory_order_relaxed);
    stats.misses = misses_.load(std::memory_order_relaxed);
    stats.evictions = evictions_.load(std::memory_order_relaxed);
    return stats;
  }

 private:
  struct Entry {
    ActorProfile profile;
    absl::Time expires;  // served while clock_() < expires
  };

  std::optional<ActorProfile> Lookup(absl::string_view id) {
    const absl::Time now = clock_();
    absl::MutexLock lock(&mu_);
    auto it = index_.find(std::string(id));
    if (it == index_.end()) return std::nullopt;
    if (now >= it->second->expires) {
      lru_.erase(it->second);
      index_.erase(it);
      return std::nullopt;
    }
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->profile;
  }
  // `read_at`: the clock just before the backing call that produced `p`.
  void Remember(const ActorProfile& p, absl::Time read_at) {
    if (capacity_ == 0) return;
    const absl::Time expires = read_at + ttl_;
    absl::MutexLock lock(&mu_);
    auto it = index_.find(p.id);
    if (it != index_.end()) {
      *it->second = Entry{p, expires};
      lru_.splice(lru_.begin(), lru_, it->second);
      return;
    }
    lru_.push_front(Entry{p, expires});
    index_[p.id] = lru_.begin();
    if (lru_.size() > capacity_) {
      index_.erase(lru_.back().profile.id);
      lru_.pop_back();
      evictions_.fetch_add(1, std::memory_order_relaxed);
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
  const absl::Duration ttl_;
  const std::function<absl::Time()> clock_;
  absl::Mutex rw_;  // writers exclusive; cache fills shared (see the file comment)
  absl::Mutex mu_;  // the cache itself
  std::list<Entry> lru_ ABSL_GUARDED_BY(mu_);  // most recent first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_ ABSL_GUARDED_BY(mu_);
  std::atomic<int64_t> hits_{0}, misses_{0}, evictions_{0};
};

}  // namespace

std::unique_ptr<ProfileStore> NewCachedProfileStore(std::unique_ptr<ProfileStore> backing,
                                                    size_t capacity, absl::Duration ttl,
                                                    std::function<absl::Time()> clock) {
  return std::make_unique<CachedProfileStore>(std::move(backing), capacity, ttl, std::move(clock));
}

}  // namespace transmomo::server
