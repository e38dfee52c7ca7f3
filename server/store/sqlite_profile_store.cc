// SQLite profile store (libsqlite3, one connection under a mutex, WAL journal); see
// profile_store.h. Each write is one transaction; codes are float32 BLOBs (host byte order,
// little-endian on every supported machine). The columns limb_lengths, lift, keypoints and
// hand_size came later: NULL for a profile without them, and a database made before them gets them
// (ALTER TABLE) when opened. lift holds LiftGeometry as 17 floats: lengths [8], depth_lengths [8],
// facing; keypoints the packed cleaned keypoints (keypoint_pack.h); hand_size the detection's
// hand size in pixels (NULL: none).
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/common/clip.h"
#include "server/store/profile_store.h"
#include "server/store/stored_version.h"

namespace transmomo::server {
namespace {

constexpr char kSchema[] =
    "CREATE TABLE IF NOT EXISTS actor_profiles ("
    " id TEXT PRIMARY KEY NOT NULL,"
    " body BLOB NOT NULL, view BLOB NOT NULL,"
    " scale REAL NOT NULL, start_x REAL NOT NULL, start_y REAL NOT NULL,"
    " width INTEGER NOT NULL, height INTEGER NOT NULL, fps REAL NOT NULL,"
    " frames INTEGER NOT NULL, created_unix_ms INTEGER NOT NULL,"
    " model_version TEXT NOT NULL, limb_lengths BLOB, lift BLOB, keypoints BLOB,"
    " hand_size REAL)";
// Columns that databases made before them lack (kSchema creates nothing for those).
constexpr const char* kLaterColumns[] = {"limb_lengths", "lift", "keypoints", "hand_size"};
constexpr char kColumns[] =
    "id, body, view, scale, start_x, start_y, width, height, fps, frames, created_unix_ms, "
    "model_version, limb_lengths, lift, keypoints, hand_size";
constexpr size_t kLiftFloats = 2 * kLimbGroups + 1;

// A prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) {
    rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK; }
  sqlite3_stmt* get() { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_;
};

// A column as text; NULL (or a value SQLite cannot convert) gives nullptr.
const char* ReadText(sqlite3_stmt* s, int col) {
  return reinterpret_cast<const char*>(sqlite3_column_text(s, col));
}

absl::Status Corrupt(absl::string_view id, absl::string_view what) {
  return absl::DataLossError(
      absl::StrCat("the stored profile of actor \"", id, "\" is corrupt: ", what));
}

// A float32 BLOB of exactly `expected` values.
absl::StatusOr<std::vector<float>> ReadFloats(sqlite3_stmt* s, int col, size_t expected,
                                              absl::string_view id, absl::string_view name) {
  if (sqlite3_column_type(s, col) != SQLITE_BLOB) {
    return Corrupt(id, absl::StrCat(name, " is not a BLOB"));
  }
  const int bytes = sqlite3_column_bytes(s, col);
  if (bytes < 0 || static_cast<size_t>(bytes) != expected * sizeof(float)) {
    return Corrupt(id, absl::StrCat(name, " has ", bytes, " bytes, expected ",
                                    expected * sizeof(float), " (", expected, " floats)"));
  }
  std::vector<float> v(expected);
  const void* blob = sqlite3_column_blob(s, col);
  if (blob == nullptr) return Corrupt(id, absl::StrCat(name, " cannot be read"));
  std::memcpy(v.data(), blob, bytes);
  return v;
}

absl::StatusOr<ActorProfile> ReadRow(sqlite3_stmt* s) {
  ActorProfile p;
  const char* id = ReadText(s, 0);
  if (id == nullptr) return Corrupt("?", "its id is NULL");
  p.id = id;
  auto body = ReadFloats(s, 1, kBodyChannels, p.id, "body");
  if (!body.ok()) return body.status();
  p.body = *std::move(body);
  auto view = ReadFloats(s, 2, kViewChannels, p.id, "view");
  if (!view.ok()) return view.status();
  p.view = *std::move(view);
  p.placement.scale = static_cast<float>(sqlite3_column_double(s, 3));
  p.placement.start_x = static_cast<float>(sqlite3_column_double(s, 4));
  p.placement.start_y = static_cast<float>(sqlite3_column_double(s, 5));
  p.width = sqlite3_column_int(s, 6);
  p.height = sqlite3_column_int(s, 7);
  p.fps = sqlite3_column_double(s, 8);
  p.frames = sqlite3_column_int64(s, 9);
  p.created_unix_ms = sqlite3_column_int64(s, 10);
  const char* version = ReadText(s, 11);
  if (version == nullptr) return Corrupt(p.id, "model_version is NULL");
  p.model_version = version;
  if (sqlite3_column_type(s, 12) != SQLITE_NULL) {  // NULL: a profile without limb lengths
    auto limb_lengths = ReadFloats(s, 12, kLimbGroups, p.id, "limb_lengths");
    if (!limb_lengths.ok()) return limb_lengths.status();
    p.limb_lengths = *std::move(limb_lengths);
  }
  if (sqlite3_column_type(s, 13) != SQLITE_NULL) {  // NULL: a profile without lift geometry
    auto lift = ReadFloats(s, 13, kLiftFloats, p.id, "lift");
    if (!lift.ok()) return lift.status();
    p.lift.lengths.assign(lift->begin(), lift->begin() + kLimbGroups);
    p.lift.depth_lengths.assign(lift->begin() + kLimbGroups, lift->begin() + 2 * kLimbGroups);
    p.lift.facing = (*lift)[2 * kLimbGroups];
  }
  if (sqlite3_column_type(s, 14) != SQLITE_NULL) {  // NULL: a profile without keypoints
    if (sqlite3_column_type(s, 14) != SQLITE_BLOB) return Corrupt(p.id, "keypoints is not a BLOB");
    const void* blob = sqlite3_column_blob(s, 14);
    const int bytes = sqlite3_column_bytes(s, 14);
    if (blob == nullptr || bytes <= 0) return Corrupt(p.id, "keypoints cannot be read");
    p.keypoints.assign(static_cast<const char*>(blob), static_cast<size_t>(bytes));
  }
  if (sqlite3_column_type(s, 15) != SQLITE_NULL) {  // NULL: no hands (or an older profile)
    const double hand = sqlite3_column_double(s, 15);
    if (sqlite3_column_type(s, 15) != SQLITE_FLOAT || !std::isfinite(hand) || hand < 0) {
      return Corrupt(p.id, "hand_size is not a non-negative number");
    }
    p.hand_size = static_cast<float>(hand);
  }
  return p;
}

class SqliteProfileStore : public ProfileStore {
 public:
  SqliteProfileStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  ~SqliteProfileStore() override { sqlite3_close(db_); }

  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    Statement st(db_,
                 absl::StrCat("SELECT ", kColumns, " FROM actor_profiles WHERE id = ?").c_str());
    if (!st.ok()) return Error("prepare get");
    sqlite3_bind_text(st.get(), 1, id.data(), static_cast<int>(id.size()), SQLITE_TRANSIENT);
    const int rc = sqlite3_step(st.get());
    if (rc == SQLITE_ROW) return ReadRow(st.get());  // DATA_LOSS for a corrupt row
    if (rc == SQLITE_DONE) return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return Error("get");
  }

  absl::Status Put(const ActorProfile& p, bool overwrite, bool* replaced) override {
    return Write(p, overwrite, replaced, nullptr);
  }

  absl::Status Replace(const ActorProfile& p, const StoredVersion& expected) override {
    return Write(p, /*overwrite=*/true, nullptr, &expected);
  }

  absl::Status Delete(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    Statement st(db_, "DELETE FROM actor_profiles WHERE id = ?");
    if (!st.ok()) return Error("prepare delete");
    sqlite3_bind_text(st.get(), 1, id.data(), static_cast<int>(id.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(st.get()) != SQLITE_DONE) return Error("delete");
    if (sqlite3_changes(db_) == 0)
      return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return absl::OkStatus();
  }

  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    absl::MutexLock lock(&mu_);
    Statement st(db_, absl::StrCat("SELECT ", kColumns,
                                   " FROM actor_profiles WHERE id > ? ORDER BY id LIMIT ?")
                          .c_str());
    if (!st.ok()) return Error("prepare list");
    sqlite3_bind_text(st.get(), 1, after_id.data(), static_cast<int>(after_id.size()),
                      SQLITE_TRANSIENT);
    sqlite3_bind_int(st.get(), 2, limit);
    std::vector<ActorProfile> out;
    int rc;
    while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
      auto p = ReadRow(st.get());
      if (!p.ok()) return p.status();
      out.push_back(*std::move(p));
    }
    if (rc != SQLITE_DONE) return Error("list");
    return out;
  }

  std::string Describe() const override { return "sqlite:" + path_; }

 private:
  // Put, or with `expected` Replace: the checks and the existence test run in the write's own
  // transaction.
  absl::Status Write(const ActorProfile& p, bool overwrite, bool* replaced,
                     const StoredVersion* expected) {
    if (p.body.size() != kBodyChannels || p.view.size() != kViewChannels) {
      return absl::InvalidArgumentError(absl::StrCat(
          "profile of actor \"", p.id, "\": body and view must have ", kBodyChannels, " and ",
          kViewChannels, " floats, got ", p.body.size(), " and ", p.view.size()));
    }
    if (!p.limb_lengths.empty() && p.limb_lengths.size() != kLimbGroups) {
      return absl::InvalidArgumentError(
          absl::StrCat("profile of actor \"", p.id, "\": limb_lengths must have ", kLimbGroups,
                       " floats or none, got ", p.limb_lengths.size()));
    }
    if (!p.lift.empty() &&
        (p.lift.lengths.size() != kLimbGroups || p.lift.depth_lengths.size() != kLimbGroups)) {
      return absl::InvalidArgumentError(absl::StrCat("profile of actor \"", p.id,
                                                     "\": the lift lengths must have ", kLimbGroups,
                                                     " floats each or none"));
    }
    std::vector<float> lift;
    if (!p.lift.empty()) {
      lift = p.lift.lengths;
      lift.insert(lift.end(), p.lift.depth_lengths.begin(), p.lift.depth_lengths.end());
      lift.push_back(p.lift.facing);
    }
    absl::MutexLock lock(&mu_);
    if (!Exec("BEGIN IMMEDIATE")) return Error("begin");
    bool exists = false;
    {
      Statement st(db_, "SELECT model_version, created_unix_ms FROM actor_profiles WHERE id = ?");
      if (!st.ok()) return Rollback("prepare exists");
      sqlite3_bind_text(st.get(), 1, p.id.data(), static_cast<int>(p.id.size()), SQLITE_TRANSIENT);
      const int rc = sqlite3_step(st.get());
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Rollback("exists");
      exists = rc == SQLITE_ROW;
      if (expected != nullptr) {
        ActorProfile stored;
        if (exists) {
          const unsigned char* version = sqlite3_column_text(st.get(), 0);
          stored.model_version = version != nullptr ? reinterpret_cast<const char*>(version) : "";
          stored.created_unix_ms = sqlite3_column_int64(st.get(), 1);
        }
        if (!exists || !IsVersion(stored, *expected)) {
          Exec("ROLLBACK");
          return Changed(p.id);
        }
      }
    }
    if (exists && !overwrite) {
      Exec("ROLLBACK");
      return absl::AlreadyExistsError(
          absl::StrCat("actor \"", p.id, "\" already exists (set overwrite to replace it)"));
    }
    {
      Statement st(db_, absl::StrCat("INSERT OR REPLACE INTO actor_profiles (", kColumns,
                                     ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")
                            .c_str());
      if (!st.ok()) return Rollback("prepare insert");
      sqlite3_stmt* s = st.get();
      sqlite3_bind_text(s, 1, p.id.data(), static_cast<int>(p.id.size()), SQLITE_TRANSIENT);
      sqlite3_bind_blob(s, 2, p.body.data(), static_cast<int>(p.body.size() * sizeof(float)),
                        SQLITE_TRANSIENT);
      sqlite3_bind_blob(s, 3, p.view.data(), static_cast<int>(p.view.size() * sizeof(float)),
                        SQLITE_TRANSIENT);
      sqlite3_bind_double(s, 4, p.placement.scale);
      sqlite3_bind_double(s, 5, p.placement.start_x);
      sqlite3_bind_double(s, 6, p.placement.start_y);
      sqlite3_bind_int(s, 7, p.width);
      sqlite3_bind_int(s, 8, p.height);
      sqlite3_bind_double(s, 9, p.fps);
      sqlite3_bind_int64(s, 10, p.frames);
      sqlite3_bind_int64(s, 11, p.created_unix_ms);
      sqlite3_bind_text(s, 12, p.model_version.data(), static_cast<int>(p.model_version.size()),
                        SQLITE_TRANSIENT);
      if (p.limb_lengths.empty()) {
        sqlite3_bind_null(s, 13);
      } else {
        sqlite3_bind_blob(s, 13, p.limb_lengths.data(),
                          static_cast<int>(p.limb_lengths.size() * sizeof(float)),
                          SQLITE_TRANSIENT);
      }
      if (lift.empty()) {
        sqlite3_bind_null(s, 14);
      } else {
        sqlite3_bind_blob(s, 14, lift.data(), static_cast<int>(lift.size() * sizeof(float)),
                          SQLITE_TRANSIENT);
      }
      if (p.keypoints.empty()) {
        sqlite3_bind_null(s, 15);
      } else {
        sqlite3_bind_blob(s, 15, p.keypoints.data(), static_cast<int>(p.keypoints.size()),
                          SQLITE_TRANSIENT);
      }
      if (p.hand_size > 0) {
        sqlite3_bind_double(s, 16, p.hand_size);
      } else {
        sqlite3_bind_null(s, 16);
      }
      if (sqlite3_step(s) != SQLITE_DONE) return Rollback("insert");
    }
    if (!Exec("COMMIT")) return Rollback("commit");
    if (replaced != nullptr) *replaced = exists;
    return absl::OkStatus();
  }

  bool Exec(const char* sql) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) == SQLITE_OK;
  }
  absl::Status Error(const char* what) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    return absl::InternalError(
        absl::StrCat("profile store ", path_, ": ", what, ": ", sqlite3_errmsg(db_)));
  }
  absl::Status Rollback(const char* what) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    absl::Status s = Error(what);
    Exec("ROLLBACK");
    return s;
  }

  absl::Mutex mu_;
  sqlite3* db_ ABSL_GUARDED_BY(mu_);
  const std::string path_;
};

}  // namespace

absl::StatusOr<std::unique_ptr<ProfileStore>> OpenSqliteProfileStore(const std::string& path) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string msg = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("cannot open profile store ", path, ": ", msg));
  }
  sqlite3_busy_timeout(db, 5000);
  for (const char* sql : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", kSchema}) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err != nullptr ? err : "unknown error";
      sqlite3_free(err);
      sqlite3_close(db);
      return absl::UnavailableError(absl::StrCat("profile store ", path, ": ", msg));
    }
  }
  for (const char* column : kLaterColumns) {
    auto has_column = [db, column] {
      return Statement(db, absl::StrCat("SELECT ", column, " FROM actor_profiles LIMIT 0").c_str())
          .ok();
    };
    if (has_column()) continue;
    // A database from before the column. Another process may add it at the same moment (then
    // this ALTER fails as a duplicate column, and the column is there).
    char* err = nullptr;
    const std::string alter =
        absl::StrCat("ALTER TABLE actor_profiles ADD COLUMN ", column, " BLOB");
    const bool altered = sqlite3_exec(db, alter.c_str(), nullptr, nullptr, &err) == SQLITE_OK;
    std::string msg = err != nullptr ? err : "unknown error";
    sqlite3_free(err);
    if (!altered && !has_column()) {
      sqlite3_close(db);
      return absl::UnavailableError(
          absl::StrCat("profile store ", path, ": adding the ", column, " column: ", msg));
    }
  }
  return std::unique_ptr<ProfileStore>(new SqliteProfileStore(db, path));
}

}  // namespace transmomo::server
