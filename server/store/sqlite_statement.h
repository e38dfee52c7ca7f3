// A prepared SQLite statement that finalizes itself, and the column and row readers the SQLite
// profile store shares with its reader of older tables. Plain C++ + libsqlite3.
#ifndef TRANSMOMO_SERVER_STORE_SQLITE_STATEMENT_H_
#define TRANSMOMO_SERVER_STORE_SQLITE_STATEMENT_H_

#include <sqlite3.h>

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    rc_ = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK; }
  sqlite3_stmt* get() { return stmt_; }
  // Binds `text` (copied) to the 1-based parameter `index`.
  void BindText(int index, absl::string_view text) {
    sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }
  void BindBlob(int index, absl::string_view bytes) {
    sqlite3_bind_blob(stmt_, index, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_;
};

// A column as text; NULL (or a value SQLite cannot convert) gives nullptr.
inline const char* ColumnText(sqlite3_stmt* s, int col) {
  return reinterpret_cast<const char*>(sqlite3_column_text(s, col));
}

// A BLOB column's bytes; empty for NULL or an empty BLOB.
inline absl::string_view ColumnBlob(sqlite3_stmt* s, int col) {
  const void* blob = sqlite3_column_blob(s, col);
  const int bytes = sqlite3_column_bytes(s, col);
  if (blob == nullptr || bytes <= 0) return {};
  return absl::string_view(static_cast<const char*>(blob), static_cast<size_t>(bytes));
}

// Steps `s` through its rows, appending read(s) of each to *out: the first error of `read`, or
// OK with *rc the last sqlite3_step result (SQLITE_DONE unless SQLite failed).
template <typename T, typename Read>
absl::Status ReadRows(sqlite3_stmt* s, const Read& read, std::vector<T>* out, int* rc) {
  while ((*rc = sqlite3_step(s)) == SQLITE_ROW) {
    auto row = read(s);
    if (!row.ok()) return row.status();
    out->push_back(*std::move(row));
  }
  return absl::OkStatus();
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_SQLITE_STATEMENT_H_
