// SQLite profile store (libsqlite3, one connection under a mutex, WAL journal); see
// profile_store.h. One table, stored_profiles: the id, the model version and creation time that
// a conditional replace checks, and the profile as StoredProfile bytes (profile_codec.h). Each
// write is one transaction. A database of an older release (the table of
// sqlite_legacy_table.h) has its profiles moved into stored_profiles when it is opened, in one
// transaction: all of them or, with an error naming the damaged row, none.
#include <sqlite3.h>

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/store/profile_codec.h"
#include "server/store/profile_store.h"
#include "server/store/sqlite_legacy_table.h"
#include "server/store/sqlite_statement.h"
#include "server/store/stored_version.h"

namespace transmomo::server {
namespace {

constexpr char kSchema[] =
    "CREATE TABLE IF NOT EXISTS stored_profiles ("
    " id TEXT PRIMARY KEY NOT NULL, model_version TEXT NOT NULL,"
    " created_unix_ms INTEGER NOT NULL, profile BLOB NOT NULL)";
constexpr char kInsert[] =
    "INSERT OR REPLACE INTO stored_profiles (id, model_version, created_unix_ms, profile) "
    "VALUES (?, ?, ?, ?)";

// Runs `sql`; false with SQLite's message in *error when it fails.
bool Exec(sqlite3* db, const std::string& sql, std::string* error) {
  char* err = nullptr;
  const bool ok = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) == SQLITE_OK;
  if (!ok) *error = err != nullptr ? err : sqlite3_errmsg(db);
  sqlite3_free(err);
  return ok;
}

// The profile of a row whose columns are id, profile.
absl::StatusOr<ActorProfile> ReadRow(sqlite3_stmt* s) {
  const char* id = ColumnText(s, 0);
  if (id == nullptr) return CorruptProfile("?", "its id is NULL");
  if (sqlite3_column_type(s, 1) != SQLITE_BLOB) return CorruptProfile(id, "it is not a BLOB");
  return DecodeProfile(id, ColumnBlob(s, 1));
}

// Inserts (or replaces) `p` with its stored bytes.
bool InsertRow(sqlite3* db, const ActorProfile& p, const std::string& bytes) {
  Statement st(db, kInsert);
  if (!st.ok()) return false;
  st.BindText(1, p.id);
  st.BindText(2, p.model_version);
  sqlite3_bind_int64(st.get(), 3, p.created_unix_ms);
  st.BindBlob(4, bytes);
  return sqlite3_step(st.get()) == SQLITE_DONE;
}

class SqliteProfileStore : public ProfileStore {
 public:
  SqliteProfileStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  ~SqliteProfileStore() override { sqlite3_close(db_); }

  absl::StatusOr<ActorProfile> Get(absl::string_view id) override {
    absl::MutexLock lock(&mu_);
    Statement st(db_, "SELECT id, profile FROM stored_profiles WHERE id = ?");
    if (!st.ok()) return Error("prepare get");
    st.BindText(1, id);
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
    Statement st(db_, "DELETE FROM stored_profiles WHERE id = ?");
    if (!st.ok()) return Error("prepare delete");
    st.BindText(1, id);
    if (sqlite3_step(st.get()) != SQLITE_DONE) return Error("delete");
    if (sqlite3_changes(db_) == 0)
      return absl::NotFoundError(absl::StrCat("no actor \"", id, "\""));
    return absl::OkStatus();
  }

  absl::StatusOr<std::vector<ActorProfile>> List(absl::string_view after_id, int limit) override {
    absl::MutexLock lock(&mu_);
    Statement st(db_, "SELECT id, profile FROM stored_profiles WHERE id > ? ORDER BY id LIMIT ?");
    if (!st.ok()) return Error("prepare list");
    st.BindText(1, after_id);
    sqlite3_bind_int(st.get(), 2, limit);
    std::vector<ActorProfile> out;
    int rc;
    if (absl::Status s = ReadRows(st.get(), ReadRow, &out, &rc); !s.ok()) return s;
    if (rc != SQLITE_DONE) return Error("list");
    return out;
  }

  std::string Describe() const override { return "sqlite:" + path_; }

 private:
  // Put, or with `expected` Replace: the existence test and the version check run in the
  // write's own transaction.
  absl::Status Write(const ActorProfile& p, bool overwrite, bool* replaced,
                     const StoredVersion* expected) {
    auto bytes = EncodeProfile(p);  // INVALID_ARGUMENT for a profile no store should hold
    if (!bytes.ok()) return bytes.status();
    absl::MutexLock lock(&mu_);
    if (!Exec("BEGIN IMMEDIATE")) return Error("begin");
    StoredVersion stored;
    bool exists = false;
    {
      Statement st(db_, "SELECT model_version, created_unix_ms FROM stored_profiles WHERE id = ?");
      if (!st.ok()) return Rollback("prepare exists");
      st.BindText(1, p.id);
      const int rc = sqlite3_step(st.get());
      if (rc != SQLITE_ROW && rc != SQLITE_DONE) return Rollback("exists");
      exists = rc == SQLITE_ROW;
      if (exists) {
        const char* version = ColumnText(st.get(), 0);
        stored.model_version = version != nullptr ? version : "";
        stored.created_unix_ms = sqlite3_column_int64(st.get(), 1);
      }
    }
    if (expected != nullptr && (!exists || !IsVersion(stored, *expected))) {
      Exec("ROLLBACK");
      return Changed(p.id);
    }
    if (exists && !overwrite) {
      Exec("ROLLBACK");
      return absl::AlreadyExistsError(
          absl::StrCat("actor \"", p.id, "\" already exists (set overwrite to replace it)"));
    }
    if (!InsertRow(db_, p, *bytes)) return Rollback("insert");
    if (!Exec("COMMIT")) return Rollback("commit");
    if (replaced != nullptr) *replaced = exists;
    return absl::OkStatus();
  }

  bool Exec(const char* sql) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    std::string ignored;  // Error() reads SQLite's message itself
    return transmomo::server::Exec(db_, sql, &ignored);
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

// Moves the profiles of an older release's table into stored_profiles and drops that table, in
// one transaction (another process opening the file at the same moment waits for it, then
// finds nothing to move).
absl::Status MoveLegacyProfiles(sqlite3* db, const std::string& path) {
  std::string error;
  if (!Exec(db, "BEGIN IMMEDIATE", &error)) {
    return absl::UnavailableError(absl::StrCat("profile store ", path, ": ", error));
  }
  auto failed = [&](absl::Status s) {
    Exec(db, "ROLLBACK", &error);
    return absl::Status(s.code(), absl::StrCat("profile store ", path, ": moving the profiles of ",
                                               "an older release into the current table: ",
                                               s.message(), "; the database is unchanged"));
  };
  auto legacy = ReadLegacyProfiles(db);
  if (!legacy.ok()) return failed(legacy.status());
  if (legacy->has_value()) {
    for (const ActorProfile& p : **legacy) {
      auto bytes = EncodeProfile(p);
      if (!bytes.ok()) return failed(CorruptProfile(p.id, bytes.status().message()));
      if (!InsertRow(db, p, *bytes)) return failed(absl::InternalError(sqlite3_errmsg(db)));
    }
    if (!Exec(db, absl::StrCat("DROP TABLE ", kLegacyProfileTable), &error)) {
      return failed(absl::InternalError(error));
    }
  }
  if (!Exec(db, "COMMIT", &error)) return failed(absl::InternalError(error));
  return absl::OkStatus();
}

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
    std::string error;
    if (!Exec(db, sql, &error)) {
      sqlite3_close(db);
      return absl::UnavailableError(absl::StrCat("profile store ", path, ": ", error));
    }
  }
  if (absl::Status moved = MoveLegacyProfiles(db, path); !moved.ok()) {
    sqlite3_close(db);
    return moved;
  }
  return std::unique_ptr<ProfileStore>(new SqliteProfileStore(db, path));
}

}  // namespace transmomo::server
