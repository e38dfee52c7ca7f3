// The "redis:HOST:PORT[/PREFIX]" spec of a Redis profile store; see profile_store.h.
#include <algorithm>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "server/store/profile_store.h"

namespace transmomo::server {
namespace {

absl::Status BadSpec(absl::string_view spec, absl::string_view why) {
  return absl::InvalidArgumentError(absl::StrCat("--store: \"", spec, "\": ", why,
                                                 " (expected redis:HOST:PORT or redis://HOST:PORT, "
                                                 "optionally followed by /PREFIX)"));
}

}  // namespace

absl::StatusOr<RedisStoreOptions> ParseRedisSpec(absl::string_view spec) {
  absl::string_view rest = spec;
  if (!absl::ConsumePrefix(&rest, "redis://") && !absl::ConsumePrefix(&rest, "redis:")) {
    return BadSpec(spec, "not a redis spec");
  }
  RedisStoreOptions o;
  if (const size_t slash = rest.find('/'); slash != absl::string_view::npos) {
    const absl::string_view prefix = rest.substr(slash + 1);
    if (prefix.empty()) return BadSpec(spec, "the key prefix after '/' is empty");
    for (char ch : prefix) {
      if (ch <= ' ' || ch >= 127) return BadSpec(spec, "the key prefix must be printable ASCII");
    }
    o.prefix = std::string(prefix);
    rest = rest.substr(0, slash);
  }
  absl::string_view host, port;
  if (absl::StartsWith(rest, "[")) {  // [IPv6]:PORT
    const size_t close = rest.find(']');
    if (close == absl::string_view::npos || rest.substr(close + 1, 1) != ":") {
      return BadSpec(spec, "a bracketed host must be followed by :PORT");
    }
    host = rest.substr(1, close - 1);
    port = rest.substr(close + 2);
  } else {
    const size_t colon = rest.rfind(':');
    if (colon == absl::string_view::npos) return BadSpec(spec, "the port is missing");
    host = rest.substr(0, colon);
    port = rest.substr(colon + 1);
    if (absl::StrContains(host, ':')) return BadSpec(spec, "put an IPv6 host in brackets");
  }
  if (host.empty()) return BadSpec(spec, "the host is empty");
  if (absl::StrContains(host, '@'))
    return BadSpec(spec, "user names and passwords are not supported");
  const bool digits = !port.empty() && std::all_of(port.begin(), port.end(), [](char ch) {
    return absl::ascii_isdigit(static_cast<unsigned char>(ch));
  });
  int port_number = 0;
  if (!digits || !absl::SimpleAtoi(port, &port_number) || port_number < 1 || port_number > 65535) {
    return BadSpec(spec, absl::StrCat("the port \"", port, "\" is not a number in [1, 65535]"));
  }
  o.host = std::string(host);
  o.port = port_number;
  return o;
}

}  // namespace transmomo::server
