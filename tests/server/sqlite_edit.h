// SQLite files edited and read behind a profile store's back, for the tests of damaged and
// older stores: ExecSql runs statements, QueryColumn reads the first column of a query's rows as
// text. Plain libsqlite3.
#ifndef TRANSMOMO_TESTS_SERVER_SQLITE_EDIT_H_
#define TRANSMOMO_TESTS_SERVER_SQLITE_EDIT_H_

#include <sqlite3.h>

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace transmomo::testing {

inline absl::Status ExecSql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("cannot open ", path));
  }
  char* err = nullptr;
  const bool ok = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) == SQLITE_OK;
  const std::string message = err != nullptr ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  return ok ? absl::OkStatus() : absl::InternalError(absl::StrCat(sql, ": ", message));
}

inline absl::StatusOr<std::vector<std::string>> QueryColumn(const std::string& path,
                                                            const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_stmt* st = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK ||
      sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    return absl::InternalError(absl::StrCat(path, ": ", sql, ": ", message));
  }
  std::vector<std::string> out;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* text = sqlite3_column_text(st, 0);
    out.push_back(text != nullptr ? reinterpret_cast<const char*>(text) : "");
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_SQLITE_EDIT_H_
