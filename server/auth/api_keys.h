// API keys and the tenants they belong to: the parser of the `--api-keys` file and the lookup
// key -> tenant. Plain C++ (no gRPC); SHA-256 from OpenSSL libcrypto.
//
// The file has one key a line, `KEY TENANT` or `sha256:HEX TENANT` (HEX: the SHA-256 of the
// key, 64 hex digits), fields separated by spaces or tabs. Blank lines and comments (from a
// field starting with '#' to the end of the line) are ignored, so a key cannot start with '#'.
// A plain key is printable ASCII without spaces (what gRPC metadata can carry). A tenant name
// is 1-64 characters of [A-Za-z0-9._-]; a tenant may have several keys (rotation). The same key
// twice, in either form, is refused. Errors name the line, never the key.
//
// Only the SHA-256 of each key is kept; TenantOf hashes the key it is given and compares it
// with every stored hash in constant time.
#ifndef TRANSMOMO_SERVER_AUTH_API_KEYS_H_
#define TRANSMOMO_SERVER_AUTH_API_KEYS_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {

inline constexpr size_t kMaxTenantLength = 64;

// OK, or INVALID_ARGUMENT saying what is wrong with the tenant name.
absl::Status ValidateTenantName(absl::string_view tenant);

using KeyHash = std::array<unsigned char, 32>;

// SHA-256 of the key's bytes.
KeyHash HashApiKey(absl::string_view key);
// The same as 64 lowercase hex digits, as written after "sha256:" in the file.
std::string HashApiKeyHex(absl::string_view key);

// The whole of a file that holds secrets (API keys, TLS private keys): the read buffer is wiped
// after use. INVALID_ARGUMENT "NAME: cannot read: REASON" (NAME names the file in messages).
absl::StatusOr<std::string> ReadSecretFile(const std::string& path, absl::string_view name);

class ApiKeys {
 public:
  // `text`: the file's contents; `name` prefixes every error ("NAME line 3: ...").
  // INVALID_ARGUMENT for a malformed line, a bad tenant name, a duplicate key or no key at all.
  static absl::StatusOr<ApiKeys> Parse(absl::string_view text, absl::string_view name);
  // Reads and parses the file at `path` (its text is wiped from memory afterwards).
  // INVALID_ARGUMENT also when the file cannot be read.
  static absl::StatusOr<ApiKeys> Load(const std::string& path);

  // The tenant of `key`, or nullopt for an unknown key.
  std::optional<std::string> TenantOf(absl::string_view key) const;

  // The caller's tenant from its request headers: the key of "authorization: Bearer KEY"
  // (the scheme in any case), else of "x-api-key: KEY" (null: header absent; surrounding
  // whitespace ignored). UNAUTHENTICATED "missing API key: ..." without a key, "unknown API
  // key" for one not in the file (the key itself is never echoed).
  absl::StatusOr<std::string> TenantOfCaller(const absl::string_view* authorization,
                                             const absl::string_view* x_api_key) const;

  size_t key_count() const { return entries_.size(); }
  size_t tenant_count() const;

 private:
  struct Entry {
    KeyHash hash;
    std::string tenant;
  };
  std::vector<Entry> entries_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_AUTH_API_KEYS_H_
