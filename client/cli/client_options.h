// ClientOptions: how a client reaches the service (server or replicas, API key, TLS files, the
// default deadline), shared by the client library (retargeter_client.h) and the CLI's options
// (commands.h). Plain C++ + Abseil, no gRPC.
#ifndef TRANSMOMO_CLIENT_CLI_CLIENT_OPTIONS_H_
#define TRANSMOMO_CLIENT_CLI_CLIENT_OPTIONS_H_

#include <string>

#include "absl/time/time.h"

namespace transmomo::client {

// How to reach the service. Errors name each option by the CLI flag that sets it.
struct ClientOptions {
  std::string server = "localhost:50051";  // --server: channel_config.h's forms
  // --api-key, sent as "authorization: Bearer KEY" on every call; empty: $TRANSMOMO_API_KEY,
  // else no key. Surrounding spaces are dropped.
  std::string api_key;
  std::string tls_ca;           // --tls-ca: PEM roots that sign the server's certificate
  std::string tls_cert;         // --tls-cert: PEM client certificate chain (mTLS; with tls_key)
  std::string tls_key;          // --tls-key: PEM private key of tls_cert
  std::string tls_server_name;  // --tls-server-name: the name the certificate must carry
  absl::Duration deadline = absl::Seconds(120);  // --deadline_ms: each call's default deadline
};

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_CLIENT_OPTIONS_H_
