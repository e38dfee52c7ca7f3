// Actor id rules: 1-128 characters of [A-Za-z0-9._-], not starting with '.'; and tenant
// namespaces: tenant T's actor A is stored under the id "T/A" (actor ids cannot contain '/', so
// two namespaces never share an id), tenant "" (no authentication) under A itself.
#ifndef TRANSMOMO_SERVER_STORE_ACTOR_ID_H_
#define TRANSMOMO_SERVER_STORE_ACTOR_ID_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {

inline constexpr size_t kMaxActorIdLength = 128;

// OK, or INVALID_ARGUMENT whose message starts with `field` and says what is wrong.
absl::Status ValidateActorId(absl::string_view id, absl::string_view field = "actor_id");

// "T/" for tenant T, "" for tenant "": every store id of the tenant starts with it.
std::string TenantPrefix(absl::string_view tenant);
// The store id of `actor_id` in the namespace of `tenant`.
std::string StoreId(absl::string_view tenant, absl::string_view actor_id);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STORE_ACTOR_ID_H_
