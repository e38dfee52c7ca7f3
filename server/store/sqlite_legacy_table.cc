// Reads the legacy actor_profiles table of an SQLite profile store; see sqlite_legacy_table.h.
#include "server/store/sqlite_legacy_table.h"

#include <cmath>
#include <cstring>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "server/store/profile_codec.h"
#include "server/store/sqlite_statement.h"
#include "server/types/clip.h"

namespace transmomo::server {
namespace {

// The columns in the order ReadRow takes them; the last four came later and may be absent.
constexpr const char* kColumns[] = {
    "id",           "body",   "view",      "scale",    "start_x",         "start_y",
    "width",        "height", "fps",       "frames",   "created_unix_ms", "model_version",
    "limb_lengths", "lift",   "keypoints", "hand_size"};
constexpr int kFirstLaterColumn = 12;
constexpr size_t kLiftFloats = 2 * kLimbGroups + 1;

absl::Status SqliteError(sqlite3* db, absl::string_view what) {
  return absl::InternalError(absl::StrCat("reading the older table ", kLegacyProfileTable, ": ",
                                          what, ": ", sqlite3_errmsg(db)));
}

// A float32 BLOB of exactly `expected` values.
absl::StatusOr<std::vector<float>> ReadFloats(sqlite3_stmt* s, int col, size_t expected,
                                              absl::string_view id, absl::string_view name) {
  if (sqlite3_column_type(s, col) != SQLITE_BLOB) {
    return CorruptProfile(id, absl::StrCat(name, " is not a BLOB"));
  }
  const absl::string_view blob = ColumnBlob(s, col);
  if (blob.size() != expected * sizeof(float)) {
    return CorruptProfile(id, absl::StrCat(name, " has ", blob.size(), " bytes, expected ",
                                           expected * sizeof(float), " (", expected, " floats)"));
  }
  std::vector<float> v(expected);
  std::memcpy(v.data(), blob.data(), blob.size());
  return v;
}

// The optional columns of a row: limb_lengths, lift, keypoints, hand_size.
absl::Status ReadLaterColumns(sqlite3_stmt* s, ActorProfile* p) {
  const int limbs = kFirstLaterColumn, lift = limbs + 1, keypoints = lift + 1, hand = lift + 2;
  if (sqlite3_column_type(s, limbs) != SQLITE_NULL) {
    auto v = ReadFloats(s, limbs, kLimbGroups, p->id, "limb_lengths");
    if (!v.ok()) return v.status();
    p->codes.limb_lengths = *std::move(v);
  }
  if (sqlite3_column_type(s, lift) != SQLITE_NULL) {
    auto v = ReadFloats(s, lift, kLiftFloats, p->id, "lift");
    if (!v.ok()) return v.status();
    p->codes.lift.lengths.assign(v->begin(), v->begin() + kLimbGroups);
    p->codes.lift.depth_lengths.assign(v->begin() + kLimbGroups, v->begin() + 2 * kLimbGroups);
    p->codes.lift.facing = (*v)[2 * kLimbGroups];
  }
  if (sqlite3_column_type(s, keypoints) != SQLITE_NULL) {
    const absl::string_view blob = ColumnBlob(s, keypoints);
    if (sqlite3_column_type(s, keypoints) != SQLITE_BLOB || blob.empty()) {
      return CorruptProfile(p->id, "keypoints is not a BLOB");
    }
    p->keypoints = std::string(blob);
  }
  if (sqlite3_column_type(s, hand) != SQLITE_NULL) {
    const double v = sqlite3_column_double(s, hand);
    if (sqlite3_column_type(s, hand) != SQLITE_FLOAT || !std::isfinite(v) || v < 0) {
      return CorruptProfile(p->id, "hand_size is not a non-negative number");
    }
    p->codes.hand_size = static_cast<float>(v);
  }
  return absl::OkStatus();
}

absl::StatusOr<ActorProfile> ReadRow(sqlite3_stmt* s) {
  ActorProfile p;
  const char* id = ColumnText(s, 0);
  if (id == nullptr) return CorruptProfile("?", "its id is NULL");
  p.id = id;
  auto body = ReadFloats(s, 1, kBodyChannels, p.id, "body");
  if (!body.ok()) return body.status();
  p.codes.body = *std::move(body);
  auto view = ReadFloats(s, 2, kViewChannels, p.id, "view");
  if (!view.ok()) return view.status();
  p.codes.view = *std::move(view);
  p.codes.placement.scale = static_cast<float>(sqlite3_column_double(s, 3));
  p.codes.placement.start_x = static_cast<float>(sqlite3_column_double(s, 4));
  p.codes.placement.start_y = static_cast<float>(sqlite3_column_double(s, 5));
  p.codes.width = sqlite3_column_int(s, 6);
  p.codes.height = sqlite3_column_int(s, 7);
  p.codes.fps = sqlite3_column_double(s, 8);
  p.frames = sqlite3_column_int64(s, 9);
  p.created_unix_ms = sqlite3_column_int64(s, 10);
  const char* version = ColumnText(s, 11);
  if (version == nullptr) return CorruptProfile(p.id, "model_version is NULL");
  p.model_version = version;
  if (absl::Status later = ReadLaterColumns(s, &p); !later.ok()) return later;
  return p;
}

bool HasColumn(sqlite3* db, const char* column) {
  return Statement(db, absl::StrCat("SELECT ", column, " FROM ", kLegacyProfileTable, " LIMIT 0"))
      .ok();
}

}  // namespace

absl::StatusOr<std::optional<std::vector<ActorProfile>>> ReadLegacyProfiles(sqlite3* db) {
  Statement exists(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  if (!exists.ok()) return SqliteError(db, "prepare");
  exists.BindText(1, kLegacyProfileTable);
  const int found = sqlite3_step(exists.get());
  if (found == SQLITE_DONE) return std::nullopt;
  if (found != SQLITE_ROW) return SqliteError(db, "look for it");
  std::vector<std::string> columns;
  for (int c = 0; c < static_cast<int>(std::size(kColumns)); ++c) {
    // A column a database made before it lacks reads as NULL.
    const bool later = c >= kFirstLaterColumn;
    columns.push_back(later && !HasColumn(db, kColumns[c]) ? "NULL" : kColumns[c]);
  }
  Statement select(db, absl::StrCat("SELECT ", absl::StrJoin(columns, ", "), " FROM ",
                                    kLegacyProfileTable, " ORDER BY id"));
  if (!select.ok()) return SqliteError(db, "prepare");
  std::vector<ActorProfile> profiles;
  int rc;
  if (absl::Status s = ReadRows(select.get(), ReadRow, &profiles, &rc); !s.ok()) return s;
  if (rc != SQLITE_DONE) return SqliteError(db, "read");
  return profiles;
}

}  // namespace transmomo::server
