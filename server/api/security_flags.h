// transmomo-server's security flags: --api-keys / --insecure-no-auth (one of the two is
// required) and --tls-cert / --tls-key / --tls-client-ca, checked and read into ServerOptions
// (the API key file parsed, the PEM files checked with OpenSSL) before anything starts.
#ifndef TRANSMOMO_SERVER_API_SECURITY_FLAGS_H_
#define TRANSMOMO_SERVER_API_SECURITY_FLAGS_H_

#include <string>

#include "absl/status/status.h"
#include "server/api/server.h"

namespace transmomo::server {

struct SecurityFlags {
  std::string api_keys_file;       // --api-keys: one "KEY TENANT" a line (api_keys.h)
  bool insecure_no_auth = false;   // --insecure-no-auth: every caller is the tenant ""
  std::string tls_cert_file;       // --tls-cert: PEM certificate chain
  std::string tls_key_file;        // --tls-key: PEM private key of its first certificate
  std::string tls_client_ca_file;  // --tls-client-ca: PEM roots that client certificates need
};

// Sets options->api_keys and options->tls from the files. INVALID_ARGUMENT (a message for the
// operator, naming the flag) when neither or both of --api-keys and --insecure-no-auth are
// given, for only one of --tls-cert and --tls-key, for --tls-client-ca without them, for a file
// that cannot be read or does not hold what its flag needs (PEM certificates, a PEM private key
// matching the certificate, a valid API key file).
absl::Status ApplySecurityFlags(const SecurityFlags& flags, ServerOptions* options);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_SECURITY_FLAGS_H_
