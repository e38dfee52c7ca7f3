// The API key file and the key -> tenant lookup; see api_keys.h.
#include "server/auth/api_keys.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace transmomo::server {
namespace {

constexpr absl::string_view kHashPrefix = "sha256:";

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// 64 hex digits -> 32 bytes; nullopt for anything else.
std::optional<KeyHash> ParseHexHash(absl::string_view hex) {
  KeyHash out;
  if (hex.size() != 2 * out.size()) return std::nullopt;
  for (size_t i = 0; i < out.size(); ++i) {
    const int hi = HexDigit(hex[2 * i]), lo = HexDigit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out[i] = static_cast<unsigned char>(hi * 16 + lo);
  }
  return out;
}

}  // namespace

absl::Status ValidateTenantName(absl::string_view tenant) {
  if (tenant.empty() || tenant.size() > kMaxTenantLength) {
    return absl::InvalidArgumentError(
        absl::StrCat("tenant: ", tenant.size(), " characters, must be 1-", kMaxTenantLength));
  }
  for (size_t i = 0; i < tenant.size(); ++i) {
    const char c = tenant[i];
    if (!absl::ascii_isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      return absl::InvalidArgumentError(
          absl::StrCat("tenant: character ", i, " is not one of [A-Za-z0-9._-]"));
    }
  }
  return absl::OkStatus();
}

KeyHash HashApiKey(absl::string_view key) {
  KeyHash out;
  unsigned int size = 0;
  // EVP_Digest with SHA-256 only fails on allocation failure; a zero hash then matches nothing
  // that was stored (stored hashes come from the same function or from the file).
  if (EVP_Digest(key.data(), key.size(), out.data(), &size, EVP_sha256(), nullptr) != 1 ||
      size != out.size()) {
    out.fill(0);
  }
  return out;
}

std::string HashApiKeyHex(absl::string_view key) {
  static constexpr char kDigits[] = "0123456789abcdef";
  const KeyHash h = HashApiKey(key);
  std::string out;
  out.reserve(2 * h.size());
  for (unsigned char b : h) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 15]);
  }
  return out;
}

absl::StatusOr<ApiKeys> ApiKeys::Parse(absl::string_view text, absl::string_view name) {
  ApiKeys keys;
  std::map<KeyHash, int> first_line;  // duplicate detection
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    auto error = [&](absl::string_view what) {
      return absl::InvalidArgumentError(absl::StrCat(name, " line ", line_number, ": ", what));
    };
    std::vector<absl::string_view> fields;
    for (absl::string_view f : absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty())) {
      if (f[0] == '#') break;  // a comment to the end of the line
      fields.push_back(f);
    }
    if (fields.empty()) continue;
    if (fields.size() != 2) {
      return error(absl::StrCat("expected \"KEY TENANT\" or \"sha256:HEX TENANT\", got ",
                                fields.size(), " field", fields.size() == 1 ? "" : "s"));
    }
    const absl::string_view key = fields[0];
    Entry entry;
    if (absl::StartsWith(key, kHashPrefix)) {
      auto hash = ParseHexHash(key.substr(kHashPrefix.size()));
      if (!hash.has_value()) {
        return error("\"sha256:\" must be followed by the 64 hex digits of the key's SHA-256");
      }
      entry.hash = *hash;
    } else {
      for (char c : key) {
        if (c < 0x21 || c > 0x7e) {
          return error("the key has a character that is not printable ASCII");
        }
      }
      entry.hash = HashApiKey(key);
    }
    if (auto s = ValidateTenantName(fields[1]); !s.ok()) return error(s.message());
    entry.tenant = std::string(fields[1]);
    if (auto [it, inserted] = first_line.emplace(entry.hash, line_number); !inserted) {
      return error(absl::StrCat("the same key as line ", it->second));
    }
    keys.entries_.push_back(std::move(entry));
  }
  if (keys.entries_.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name, ": no keys (each line is \"KEY TENANT\" or \"sha256:HEX TENANT\")"));
  }
  return keys;
}

absl::StatusOr<std::string> ReadSecretFile(const std::string& path, absl::string_view name) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": cannot read: ", std::strerror(errno)));
  }
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  OPENSSL_cleanse(buf, sizeof(buf));
  if (failed) {
    OPENSSL_cleanse(text.data(), text.size());
    return absl::InvalidArgumentError(absl::StrCat(name, ": cannot read"));
  }
  return text;
}

absl::StatusOr<ApiKeys> ApiKeys::Load(const std::string& path) {
  auto text = ReadSecretFile(path, absl::StrCat("the API key file ", path));
  if (!text.ok()) return text.status();
  auto keys = Parse(*text, path);
  OPENSSL_cleanse(text->data(), text->size());
  return keys;
}

std::optional<std::string> ApiKeys::TenantOf(absl::string_view key) const {
  const KeyHash h = HashApiKey(key);
  // Every stored hash is compared, each in constant time; keys are unique, so at most one
  // matches, and its position is accumulated without a branch.
  size_t match = 0;  // 1 + the index of the match, 0 for none
  for (size_t i = 0; i < entries_.size(); ++i) {
    const size_t equal = CRYPTO_memcmp(entries_[i].hash.data(), h.data(), h.size()) == 0;
    match += equal * (i + 1);
  }
  if (match == 0) return std::nullopt;
  return entries_[match - 1].tenant;
}

size_t ApiKeys::tenant_count() const {
  std::set<absl::string_view> tenants;
  for (const Entry& e : entries_) tenants.insert(e.tenant);
  return tenants.size();
}

absl::StatusOr<std::string> ApiKeys::TenantOfCaller(const absl::string_view* authorization,
                                                    const absl::string_view* x_api_key) const {
  std::optional<absl::string_view> key;
  if (authorization != nullptr) {
    constexpr absl::string_view kScheme = "bearer ";  // case-insensitive (RFC 7235)
    if (authorization->size() > kScheme.size() &&
        absl::EqualsIgnoreCase(authorization->substr(0, kScheme.size()), kScheme)) {
      key = absl::StripAsciiWhitespace(authorization->substr(kScheme.size()));
    }
  }
  if (!key.has_value() && x_api_key != nullptr) key = absl::StripAsciiWhitespace(*x_api_key);
  if (!key.has_value() || key->empty()) {
    return absl::UnauthenticatedError(
        "missing API key: send the metadata \"authorization: Bearer KEY\" or \"x-api-key: KEY\"");
  }
  auto tenant = TenantOf(*key);
  if (!tenant.has_value()) return absl::UnauthenticatedError("unknown API key");
  return *std::move(tenant);
}

}  // namespace transmomo::server
