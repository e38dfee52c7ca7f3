// How the CLI reaches the service: the --server value turned into a gRPC target, and the
// service config every channel gets.
//
//  * "HOST:PORT"                  one server (a name or an address);
//  * "A:P,B:Q,..."                several replicas by IP address (IPv4 or [IPv6]), balanced
//                                 round robin (gRPC target "ipv4:A:P,B:Q" / "ipv6:...");
//  * "dns:///NAME:PORT" or any other gRPC target URI: passed as it is (a DNS name with several
//                                 addresses, such as a Kubernetes headless Service, is
//                                 balanced round robin over all of them).
// The service config selects the round_robin policy and retries calls that are safe to repeat
// (Encode, Decode, Retarget, RenderView before its first frame, GetActor, ListActors, Health)
// up to 4 attempts on UNAVAILABLE, with exponential backoff from 50 ms: a replica that dies
// mid-call is absorbed by another. CreateActor and DeleteActor are not retried (a retry after
// an unseen success would answer ALREADY_EXISTS / NOT_FOUND).
#ifndef TRANSMOMO_CLIENT_CHANNEL_CONFIG_H_
#define TRANSMOMO_CLIENT_CHANNEL_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"

namespace transmomo::client {

absl::StatusOr<std::string> GrpcTarget(const std::string& server);

// The JSON service config described above.
std::string ServiceConfigJson();

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CHANNEL_CONFIG_H_
