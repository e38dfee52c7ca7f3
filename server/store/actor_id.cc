// Actor id validation; see actor_id.h.
#include "server/store/actor_id.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace transmomo::server {

absl::Status ValidateActorId(absl::string_view id, absl::string_view field) {
  if (id.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, ": must not be empty (1-", kMaxActorIdLength, " characters of [A-Za-z0-9._-])"));
  }
  if (id.size() > kMaxActorIdLength) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": ", id.size(), " characters, at most ", kMaxActorIdLength));
  }
  if (id[0] == '.') {
    return absl::InvalidArgumentError(absl::StrCat(field, ": must not start with '.'"));
  }
  for (size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    if (!absl::ascii_isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ": character ", i, " is not one of [A-Za-z0-9._-]"));
    }
  }
  return absl::OkStatus();
}

std::string TenantPrefix(absl::string_view tenant) {
  return tenant.empty() ? std::string() : absl::StrCat(tenant, "/");
}

std::string StoreId(absl::string_view tenant, absl::string_view actor_id) {
  return absl::StrCat(TenantPrefix(tenant), actor_id);
}

}  // namespace transmomo::server
