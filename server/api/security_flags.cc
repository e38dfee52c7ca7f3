// The security flags of transmomo-server; see security_flags.h.
#include "server/api/security_flags.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <memory>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "server/auth/api_keys.h"

namespace transmomo::server {
namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct PkeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Certificate = std::unique_ptr<X509, X509Free>;
using PrivateKey = std::unique_ptr<EVP_PKEY, PkeyFree>;

// "--flag PATH" for messages.
std::string Named(const char* flag, const std::string& path) {
  return absl::StrCat(flag, " ", path);
}

absl::StatusOr<std::string> ReadWholeFile(const char* flag, const std::string& path) {
  return ReadSecretFile(path, Named(flag, path));
}

Bio MemoryBio(const std::string& pem) {
  return Bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())));
}

// The first certificate of a PEM chain; INVALID_ARGUMENT when there is none.
absl::StatusOr<Certificate> FirstCertificate(const char* flag, const std::string& path,
                                             const std::string& pem) {
  Bio bio = MemoryBio(pem);
  Certificate cert(bio == nullptr ? nullptr
                                  : PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  if (cert == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(Named(flag, path), ": no PEM certificate (\"BEGIN CERTIFICATE\") in it"));
  }
  return cert;
}

// Reads the TLS files into options->tls.
absl::Status ApplyTls(const SecurityFlags& flags, TlsOptions* tls) {
  const bool cert = !flags.tls_cert_file.empty(), key = !flags.tls_key_file.empty();
  if (cert != key) {
    return absl::InvalidArgumentError(
        "--tls-cert and --tls-key go together: give both (TLS) or neither (plain text)");
  }
  if (!cert) {
    if (!flags.tls_client_ca_file.empty()) {
      return absl::InvalidArgumentError(
          "--tls-client-ca needs --tls-cert and --tls-key: client certificates are checked over "
          "TLS only");
    }
    return absl::OkStatus();
  }
  auto chain = ReadWholeFile("--tls-cert", flags.tls_cert_file);
  if (!chain.ok()) return chain.status();
  auto leaf = FirstCertificate("--tls-cert", flags.tls_cert_file, *chain);
  if (!leaf.ok()) return leaf.status();
  auto key_pem = ReadWholeFile("--tls-key", flags.tls_key_file);
  if (!key_pem.ok()) return key_pem.status();
  Bio key_bio = MemoryBio(*key_pem);
  PrivateKey private_key(key_bio == nullptr
                             ? nullptr
                             : PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  if (private_key == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat(Named("--tls-key", flags.tls_key_file),
                     ": no unencrypted PEM private key (\"BEGIN PRIVATE KEY\") in it"));
  }
  const bool matches = X509_check_private_key(leaf->get(), private_key.get()) == 1;
  ERR_clear_error();
  if (!matches) {
    return absl::InvalidArgumentError(absl::StrCat(Named("--tls-key", flags.tls_key_file),
                                                   " is not the key of the certificate in ",
                                                   Named("--tls-cert", flags.tls_cert_file)));
  }
  tls->cert_chain = *std::move(chain);
  tls->private_key = *std::move(key_pem);
  if (!flags.tls_client_ca_file.empty()) {
    auto ca = ReadWholeFile("--tls-client-ca", flags.tls_client_ca_file);
    if (!ca.ok()) return ca.status();
    if (auto c = FirstCertificate("--tls-client-ca", flags.tls_client_ca_file, *ca); !c.ok()) {
      return c.status();
    }
    tls->client_ca = *std::move(ca);
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ApplySecurityFlags(const SecurityFlags& flags, ServerOptions* options) {
  const bool keys = !flags.api_keys_file.empty();
  if (keys && flags.insecure_no_auth) {
    return absl::InvalidArgumentError(
        "--api-keys and --insecure-no-auth contradict each other: give one of them");
  }
  if (!keys && !flags.insecure_no_auth) {
    return absl::InvalidArgumentError(
        "authentication is required: pass --api-keys FILE (lines \"KEY TENANT\"), or "
        "--insecure-no-auth to serve every caller without a key");
  }
  TlsOptions tls;
  if (auto s = ApplyTls(flags, &tls); !s.ok()) return s;
  std::shared_ptr<const ApiKeys> api_keys;
  if (keys) {
    auto parsed = ApiKeys::Load(flags.api_keys_file);
    if (!parsed.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--api-keys: ", parsed.status().message()));
    }
    api_keys = std::make_shared<const ApiKeys>(*std::move(parsed));
  }
  options->tls = std::move(tls);
  options->api_keys = std::move(api_keys);
  return absl::OkStatus();
}

}  // namespace transmomo::server
