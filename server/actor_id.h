// Actor id rules: 1-128 characters of [A-Za-z0-9._-], not starting with '.'.
#ifndef TRANSMOMO_SERVER_ACTOR_ID_H_
#define TRANSMOMO_SERVER_ACTOR_ID_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {

inline constexpr size_t kMaxActorIdLength = 128;

// OK, or INVALID_ARGUMENT whose message starts with `field` and says what is wrong.
absl::Status ValidateActorId(absl::string_view id, absl::string_view field = "actor_id");

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_ACTOR_ID_H_
