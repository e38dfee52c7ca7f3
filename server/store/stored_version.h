// The check behind every store's ProfileStore::Replace: whether a stored profile is still the
// version a write expects, and the ABORTED status when it is not. Plain C++ + Abseil.
#ifndef TRANSMOMO_SERVER_STORE_STORED_VERSION_H_
#define TRANSMOMO_SERVER_STORE_STORED_VERSION_H_

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "server/store/profile_store.h"

namespace transmomo::server {

inline bool IsVersion(const StoredVersion& stored, const StoredVersion& expected) {
  return stored.model_version == expected.model_version &&
         stored.created_unix_ms == expected.created_unix_ms;
}

inline absl::Status Changed(absl::string_view id) {
  return absl::AbortedError(absl::StrCat(
      "actor \"", id, "\" was re-created or deleted since it was read; nothing was written"));
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_STORED_VERSION_H_
