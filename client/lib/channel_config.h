// How the CLI reaches the service: the --server value turned into a gRPC target, and the
// service config every channel gets.
//
//  * "HOST:PORT"                  one server (a name or an address);
//  * "A:P,B:Q,..."                several replicas by IP address (IPv4 or [IPv6]), balanced
//                                 round robin (gRPC target "ipv4:A:P,B:Q" / "ipv6:...");
//  * "dns:///NAME:PORT" or any other gRPC target URI: passed as it is (a DNS name with several
//                                 addresses, such as a Kubernetes headless Service, is
//                                 balanced round robin over all of them).
// The service config selects the round_robin policy, over the replicas whose health service
// answers SERVING for transmomo.v1.Retargeter (gRPC client-side health checking: a draining
// replica drops out of the rotation as soon as it reports NOT_SERVING), and retries calls that are
// safe to repeat (Encode, Decode, Retarget, RenderView before its first frame, GetActor,
// ListActors, Health) up to 5 attempts on UNAVAILABLE and RESOURCE_EXHAUSTED, within the call's
// deadline: gRPC waits a random time up to a backoff that doubles from 50 ms (at most 1 s), or the
// server's retry pushback (grpc-retry-pushback-ms) when it sends one, and each attempt goes to the
// next replica. A replica that dies mid-call, or one whose queue is full, is so absorbed by
// another. The server paces the retries of refused calls: its pushback says when capacity frees
// up, or is -1 when no retry could be served before the call's deadline (the call then fails at
// once with the server's RESOURCE_EXHAUSTED and its message). There is no retryThrottling: once
// failures outnumber successes it stops every retry, so under overload each refusal would be an
// immediate failure, and callers that try again at once flood the server with refusals
// (docs/performance.md, "Admission under load"). CreateActor and DeleteActor are not retried (a
// retry after an unseen success would answer ALREADY_EXISTS / NOT_FOUND).
#ifndef TRANSMOMO_CLIENT_LIB_CHANNEL_CONFIG_H_
#define TRANSMOMO_CLIENT_LIB_CHANNEL_CONFIG_H_

#include <string>

#include "absl/status/statusor.h"

namespace transmomo::client {

absl::StatusOr<std::string> GrpcTarget(const std::string& server);

// The JSON service config described above.
std::string ServiceConfigJson();

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_LIB_CHANNEL_CONFIG_H_
