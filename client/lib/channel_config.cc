// Channel targets and service config; see channel_config.h.
#include "client/lib/channel_config.h"

#include <arpa/inet.h>

#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace transmomo::client {
namespace {

enum class Family { kNone, kIpv4, kIpv6 };

// "1.2.3.4:50051" -> kIpv4, "[::1]:50051" -> kIpv6, anything else kNone.
Family AddressFamily(const std::string& hostport) {
  if (absl::StartsWith(hostport, "[")) {
    const size_t close = hostport.find("]:");
    if (close == std::string::npos) return Family::kNone;
    in6_addr a6;
    return inet_pton(AF_INET6, hostport.substr(1, close - 1).c_str(), &a6) == 1 ? Family::kIpv6
                                                                                : Family::kNone;
  }
  const size_t colon = hostport.rfind(':');
  if (colon == std::string::npos || colon + 1 == hostport.size()) return Family::kNone;
  in_addr a4;
  return inet_pton(AF_INET, hostport.substr(0, colon).c_str(), &a4) == 1 ? Family::kIpv4
                                                                         : Family::kNone;
}

}  // namespace

absl::StatusOr<std::string> GrpcTarget(const std::string& server) {
  if (server.empty()) return absl::InvalidArgumentError("--server must not be empty");
  if (server.find(',') == std::string::npos || absl::StrContains(server, "://") ||
      absl::StartsWith(server, "ipv4:") || absl::StartsWith(server, "ipv6:")) {
    return server;
  }
  std::vector<std::string> parts;
  for (absl::string_view p : absl::StrSplit(server, ',', absl::SkipWhitespace())) {
    parts.emplace_back(absl::StripAsciiWhitespace(p));
  }
  Family family = Family::kNone;
  for (const std::string& p : parts) {
    const Family f = AddressFamily(p);
    if (f == Family::kNone) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--server ", server, ": \"", p,
          "\" is not IP:PORT; several replicas are given by IP address (A:P,B:Q) or as one DNS "
          "name with several addresses (dns:///NAME:PORT)"));
    }
    if (family != Family::kNone && f != family) {
      return absl::InvalidArgumentError(
          absl::StrCat("--server ", server, ": mixes IPv4 and IPv6 addresses"));
    }
    family = f;
  }
  return absl::StrCat(family == Family::kIpv4 ? "ipv4:" : "ipv6:", absl::StrJoin(parts, ","));
}

std::string ServiceConfigJson() {
  const char* kRetried[][2] = {
      {"transmomo.v1.Retargeter", "Encode"},   {"transmomo.v1.Retargeter", "Decode"},
      {"transmomo.v1.Retargeter", "Retarget"}, {"transmomo.v1.Retargeter", "RenderView"},
      {"transmomo.v1.Retargeter", "GetActor"}, {"transmomo.v1.Retargeter", "ListActors"},
      {"grpc.health.v1.Health", "Check"},
  };
  std::vector<std::string> names;
  for (const auto& m : kRetried) {
    names.push_back(absl::StrCat(R"({"service":")", m[0], R"(","method":")", m[1], R"("})"));
  }
  return absl::StrCat(
      R"({"loadBalancingConfig":[{"round_robin":{}}],)",
      R"("healthCheckConfig":{"serviceName":"transmomo.v1.Retargeter"},)",
      R"("methodConfig":[{"name":[)", absl::StrJoin(names, ","),
      R"(],"retryPolicy":{"maxAttempts":5,"initialBackoff":"0.05s","maxBackoff":"1s",)",
      R"("backoffMultiplier":2,"retryableStatusCodes":["UNAVAILABLE","RESOURCE_EXHAUSTED"]}}]})");
}

}  // namespace transmomo::client
