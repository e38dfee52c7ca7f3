// Redis actor profile store (hiredis, synchronous, a small pool of connections); see
// profile_store.h for the data model and guarantees (the spec: redis_spec.cc).
//
// Connections: a call takes an idle connection (one the server has closed, e.g. because it
// restarted, is noticed without a round trip and dropped) or opens a new one, and gives it back
// afterwards. A connection with an I/O error or a timeout is freed, never reused, and the idle
// ones are dropped with it (they talk to the same, apparently broken, server); so the first call
// after Redis is back connects anew.
#include <hiredis/hiredis.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <cerrno>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "server/store/legacy_json_profile.h"
#include "server/store/profile_codec.h"
#include "server/store/profile_store.h"
#include "server/store/stored_version.h"

namespace transmomo::server {
namespace {

// A profile key holds a hash: "profile" (the StoredProfile bytes, profile_codec.h) beside the
// "model_version" and "created_unix_ms" that kReplaceScript checks. Keys written by older
// releases hold a string instead, the JSON of legacy_json_profile.h: the scripts read both, and
// every write leaves a hash.

// KEYS[1] profile key. {kind, bytes}: kind "p" with the StoredProfile bytes of a hash, "j" with
// the JSON of a string, "x" with the key's type for anything else; {} when there is no key.
constexpr char kGetScript[] = R"lua(
local t = redis.call('TYPE', KEYS[1]).ok
if t == 'none' then return {} end
if t == 'hash' then return {'p', redis.call('HGET', KEYS[1], 'profile') or ''} end
if t == 'string' then return {'j', redis.call('GET', KEYS[1])} end
return {'x', t}
)lua";

// KEYS[1] profile key, KEYS[2] id index; ARGV[1] StoredProfile bytes, ARGV[2] "1" to overwrite,
// ARGV[3] id, ARGV[4] model version, ARGV[5] creation time (ms). -1: refused (exists, no
// overwrite); 0: created; 1: replaced. The index is written first: ZADD is the only call that
// can fail (the index key holding another type), and then nothing at all has been written.
constexpr char kPutScript[] = R"lua(
local existed = redis.call('EXISTS', KEYS[1])
if existed == 1 and ARGV[2] ~= '1' then return -1 end
redis.call('ZADD', KEYS[2], 0, ARGV[3])
redis.call('DEL', KEYS[1])
redis.call('HSET', KEYS[1], 'profile', ARGV[1], 'model_version', ARGV[4],
           'created_unix_ms', ARGV[5])
return existed
)lua";

// KEYS[1] profile key; ARGV[1] StoredProfile bytes, ARGV[2] the model version and ARGV[3] the
// creation time (ms) the stored profile must still have, ARGV[4] and ARGV[5] those of the new
// one. 1: replaced; 0: refused (gone, re-created, or not a profile), nothing written. The index
// needs no change: the id is already in it.
constexpr char kReplaceScript[] = R"lua(
local t = redis.call('TYPE', KEYS[1]).ok
local version, created
if t == 'hash' then
  version = redis.call('HGET', KEYS[1], 'model_version')
  created = tonumber(redis.call('HGET', KEYS[1], 'created_unix_ms'))
elseif t == 'string' then
  local ok, p = pcall(cjson.decode, redis.call('GET', KEYS[1]))
  if not ok or type(p) ~= 'table' then return 0 end
  version = p['model_version']
  created = p['created_unix_ms']
else
  return 0
end
if version ~= ARGV[2] or created ~= tonumber(ARGV[3]) then return 0 end
redis.call('DEL', KEYS[1])
redis.call('HSET', KEYS[1], 'profile', ARGV[1], 'model_version', ARGV[4],
           'created_unix_ms', ARGV[5])
return 1
)lua";

// KEYS[1] profile key, KEYS[2] id index; ARGV[1] id. The number of values deleted (0 or 1). The
// index entry goes first for the same reason as in kPutScript (and is removed even when the
// value was already gone, which repairs an index damaged by hand).
constexpr char kDeleteScript[] = R"lua(
redis.call('ZREM', KEYS[2], ARGV[1])
return redis.call('DEL', KEYS[1])
)lua";

// KEYS[1] id index; ARGV[1] ZRANGEBYLEX min, ARGV[2] limit, ARGV[3] profile key prefix. Triples
// id, kind, bytes as in kGetScript (kind "" for an id without a key), read in one atomic step
// so that a concurrent Delete cannot fall between the index and the values.
constexpr char kListScript[] = R"lua(
local ids = redis.call('ZRANGEBYLEX', KEYS[1], ARGV[1], '+', 'LIMIT', 0, tonumber(ARGV[2]))
local out = {}
for i, id in ipairs(ids) do
  local key = ARGV[3] .. id
  local t = redis.call('TYPE', key).ok
  local kind, value = '', ''
  if t == 'hash' then
    kind, value = 'p', redis.call('HGET', key, 'profile') or ''
  elseif t == 'string' then
    kind, value = 'j', redis.call('GET', key)
  elseif t ~= 'none' then
    kind, value = 'x', t
  end
  out[3 * i - 2] = id
  out[3 * i - 1] = kind
  out[3 * i] = value
end
return out
)lua";

struct ContextDeleter {
  void operator()(redisContext* c) const { redisFree(c); }
};
using Context = std::unique_ptr<redisContext, ContextDeleter>;
struct ReplyDeleter {
  void operator()(redisReply* r) const { freeReplyObject(r); }
};
using Reply = std::unique_ptr<redisReply, ReplyDeleter>;

absl::string_view Text(const redisReply& r) { return absl::string_view(r.str, r.len); }

// Whether an idle connection is still open: its server may have closed it since (a restart).
// Idle connections have no unread replies, so any readable byte or end of file means broken.
bool StillOpen(const redisContext& c) {
  if (c.err != 0 || c.fd < 0) return false;
  char byte;
  const ssize_t n = recv(c.fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
}

// The profile of a kGetScript / kListScript answer: `kind` and `value` for `id`.
absl::StatusOr<ActorProfile> ProfileOf(absl::string_view id, absl::string_view kind,
                                       absl::string_view value) {
  if (kind == "p") return DecodeProfile(id, value);
  if (kind == "j") return DecodeLegacyJsonProfile(id, value);
  if (kind == "x") {
    return CorruptProfile(id, absl::StrCat("its Redis key holds a ", value, ", not a profile"));
  }
  return CorruptProfile(id, "it is listed but its Redis key is missing");
}

std::string Address(const RedisStoreOptions& o) {
  return o.host.find(':') != std::string::npos ? absl::StrCat("[", o.host, "]:", o.port)
                                               : absl::StrCat(o.host, ":", o.port);
}

class RedisProfileStore : public ProfileStore {
 public:
  explicit RedisProfileStore(RedisStoreOptions options)
      : options_(std::move(options)),
        address_(Address(options_)),
        ids_key_(absl::StrCat(options_.prefix, ":ids")),
        profile_key_prefix_(absl::StrCat(options_.prefix, ":profile:")) {}

  absl::Status Ping() {
    auto r = Run({"PING"}, "ping");
    if (!r.ok()) return r.status();
    if ((*r)->type == REDIS_REPLY_ERROR) return ReplyError(**r, "ping");
    return absl::OkStatus();
  }

  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    auto r = Run({"EVAL", kGetScript, "1", ProfileKey(id)}, "get");
    if (!r.ok()) return r.status();
    const redisReply& reply = **r;
    if (reply.type == REDIS_REPLY_ERROR) return ReplyError(reply, "get");
    if (reply.type != REDIS_REPLY_ARRAY || (reply.elements != 0 && reply.elements != 2) ||
        (reply.elements == 2 && (reply.element[0]->type != REDIS_REPLY_STRING ||
                                 reply.element[1]->type != REDIS_REPLY_STRING))) {
      return Unexpected(reply, "get");
    }
    if (reply.elements == 0) return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return ProfileOf(id, Text(*reply.element[0]), Text(*reply.element[1]));
  }

  absl::Status Put(const ActorProfile& p, bool overwrite, bool* replaced) override {
    auto value = EncodeProfile(p);  // INVALID_ARGUMENT for a profile no store should hold
    if (!value.ok()) return value.status();
    auto r = Run({"EVAL", kPutScript, "2", ProfileKey(p.id), ids_key_, *value,
                  overwrite ? "1" : "0", p.id, p.model_version, absl::StrCat(p.created_unix_ms)},
                 "put");
    if (!r.ok()) return r.status();
    const redisReply& reply = **r;
    if (reply.type == REDIS_REPLY_ERROR) return ReplyError(reply, "put");
    if (reply.type != REDIS_REPLY_INTEGER || reply.integer < -1 || reply.integer > 1) {
      return Unexpected(reply, "put");
    }
    if (reply.integer == -1) {
      return absl::AlreadyExistsError(
          absl::StrCat("actor \"", p.id, "\" already exists (set overwrite to replace it)"));
    }
    if (replaced != nullptr) *replaced = reply.integer == 1;
    return absl::OkStatus();
  }

  absl::Status Replace(const ActorProfile& p, const StoredVersion& expected) override {
    auto value = EncodeProfile(p);
    if (!value.ok()) return value.status();
    auto r = Run(
        {"EVAL", kReplaceScript, "1", ProfileKey(p.id), *value, expected.model_version,
         absl::StrCat(expected.created_unix_ms), p.model_version, absl::StrCat(p.created_unix_ms)},
        "replace");
    if (!r.ok()) return r.status();
    const redisReply& reply = **r;
    if (reply.type == REDIS_REPLY_ERROR) return ReplyError(reply, "replace");
    if (reply.type != REDIS_REPLY_INTEGER || reply.integer < 0 || reply.integer > 1) {
      return Unexpected(reply, "replace");
    }
    return reply.integer == 1 ? absl::OkStatus() : Changed(p.id);
  }

  absl::Status Delete(absl::string_view id) override {
    auto r = Run({"EVAL", kDeleteScript, "2", ProfileKey(id), ids_key_, std::string(id)}, "delete");
    if (!r.ok()) return r.status();
    const redisReply& reply = **r;
    if (reply.type == REDIS_REPLY_ERROR) return ReplyError(reply, "delete");
    if (reply.type != REDIS_REPLY_INTEGER) return Unexpected(reply, "delete");
    if (reply.integer == 0) return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return absl::OkStatus();
  }

  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    std::vector<ActorProfile> out;
    if (limit <= 0) return out;
    const std::string min = after_id.empty() ? "-" : absl::StrCat("(", after_id);
    auto r =
        Run({"EVAL", kListScript, "1", ids_key_, min, absl::StrCat(limit), profile_key_prefix_},
            "list");
    if (!r.ok()) return r.status();
    const redisReply& reply = **r;
    if (reply.type == REDIS_REPLY_ERROR) return ReplyError(reply, "list");
    if (reply.type != REDIS_REPLY_ARRAY || reply.elements % 3 != 0) {
      return Unexpected(reply, "list");
    }
    for (size_t i = 0; i < reply.elements; ++i) {
      if (reply.element[i]->type != REDIS_REPLY_STRING) return Unexpected(reply, "list");
    }
    for (size_t i = 0; i < reply.elements; i += 3) {
      auto p = ProfileOf(Text(*reply.element[i]), Text(*reply.element[i + 1]),
                         Text(*reply.element[i + 2]));
      if (!p.ok()) return p.status();
      out.push_back(*std::move(p));
    }
    return out;
  }

  std::string Describe() const override {
    return absl::StrCat("redis:", address_, "/", options_.prefix);
  }

 private:
  std::string ProfileKey(absl::string_view id) const {
    return absl::StrCat(profile_key_prefix_, id);
  }

  absl::Status Unavailable(absl::string_view what, absl::string_view detail) const {
    return absl::UnavailableError(
        absl::StrCat("redis at ", address_, " is unavailable (", what, "): ", detail));
  }

  // An error reply: UNAVAILABLE where Redis says it cannot serve now, else INTERNAL.
  absl::Status ReplyError(const redisReply& r, absl::string_view what) const {
    const absl::string_view msg = Text(r);
    for (absl::string_view transient :
         {"LOADING", "BUSY", "MASTERDOWN", "READONLY", "TRYAGAIN", "CLUSTERDOWN", "MISCONF"}) {
      if (absl::StartsWith(msg, transient)) return Unavailable(what, msg);
    }
    return absl::InternalError(absl::StrCat("redis at ", address_, ": ", what, ": ", msg));
  }
  absl::Status Unexpected(const redisReply& r, absl::string_view what) const {
    return absl::InternalError(
        absl::StrCat("redis at ", address_, ": ", what, ": unexpected reply of type ", r.type));
  }

  absl::StatusOr<Context> Connect() const {
    const timeval tv = absl::ToTimeval(options_.timeout);
    Context c(redisConnectWithTimeout(options_.host.c_str(), options_.port, tv));
    if (c == nullptr) return Unavailable("connect", "cannot allocate a connection");
    if (c->err != 0) return Unavailable("connect", c->errstr);
    if (redisSetTimeout(c.get(), tv) != REDIS_OK) return Unavailable("connect", c->errstr);
    return c;
  }

  absl::StatusOr<Context> Acquire() {
    {
      absl::MutexLock lock(&mu_);
      while (!idle_.empty()) {
        Context c = std::move(idle_.back());
        idle_.pop_back();
        if (StillOpen(*c)) return c;  // else freed here
      }
    }
    return Connect();
  }

  void Release(Context c) {
    if (c->err != 0) return;
    absl::MutexLock lock(&mu_);
    if (idle_.size() < options_.max_idle_connections) idle_.push_back(std::move(c));
  }

  // One command. An error reply is returned as a reply; no reply at all (I/O error, timeout,
  // closed connection) is UNAVAILABLE.
  absl::StatusOr<Reply> Run(const std::vector<std::string>& args, absl::string_view what) {
    auto c = Acquire();
    if (!c.ok()) return c.status();
    std::vector<const char*> argv;
    std::vector<size_t> argv_len;
    for (const auto& a : args) {
      argv.push_back(a.data());
      argv_len.push_back(a.size());
    }
    Reply reply(static_cast<redisReply*>(
        redisCommandArgv(c->get(), static_cast<int>(args.size()), argv.data(), argv_len.data())));
    if (reply == nullptr) {
      const redisContext& ctx = **c;
      std::string detail = ctx.errstr[0] != '\0' ? ctx.errstr : "no reply";
      if (ctx.err == REDIS_ERR_IO && absl::StrContains(detail, "temporarily unavailable")) {
        detail = absl::StrCat("no answer within ", absl::FormatDuration(options_.timeout));
      }
      std::vector<Context> dropped;  // freed outside the lock
      {
        absl::MutexLock lock(&mu_);
        dropped.swap(idle_);
      }
      return Unavailable(what, detail);  // *c is freed, never reused
    }
    Release(*std::move(c));
    return reply;
  }

  const RedisStoreOptions options_;
  const std::string address_;             // HOST:PORT, for messages
  const std::string ids_key_;             // PREFIX:ids
  const std::string profile_key_prefix_;  // PREFIX:profile:
  absl::Mutex mu_;
  std::vector<Context> idle_ ABSL_GUARDED_BY(mu_);
};

}  // namespace

absl::StatusOr<std::unique_ptr<ProfileStore>> OpenRedisProfileStore(
    const RedisStoreOptions& options) {
  if (options.host.empty() || options.port < 1 || options.port > 65535 || options.prefix.empty()) {
    return absl::InvalidArgumentError(
        "redis profile store: host, port (1..65535) and key prefix must be set");
  }
  auto store = std::make_unique<RedisProfileStore>(options);
  if (auto s = store->Ping(); !s.ok()) {
    return absl::Status(s.code(), absl::StrCat("cannot open the profile store ", store->Describe(),
                                               ": ", s.message()));
  }
  return std::unique_ptr<ProfileStore>(std::move(store));
}

}  // namespace transmomo::server
