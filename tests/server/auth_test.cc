// Transport security, API keys and tenant isolation: the API key file parser
// (server/auth/api_keys.h) and transmomo-server's security flags (server/api/security_flags.h) on
// their own; in-process servers with API keys (UNAUTHENTICATED on every Retargeter RPC, the health
// service open, tenants that cannot see each other's actors), the CLI sending its key from
// --api-key or $TRANSMOMO_API_KEY, and TLS / mTLS servers with a throw-away CA made by the
// `openssl` CLI (those tests are skipped where it is missing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "client/cli/proto_json.h"
#include "formats/transmomo_json.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "server/api/security_flags.h"
#include "server/auth/api_keys.h"
#include "server/store/actor_id.h"
#include "tests/server/test_clips.h"
#include "tests/server/test_model.h"
#include "tests/server/test_server.h"

namespace transmomo::testing {
namespace {

using server::ApiKeys;

const std::string& Model() {
  static const std::string* model = new std::string(MakeTestModelFile());
  return *model;
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---------------------------------------------------------------------------------------------
// The API key file.

TEST(ApiKeysTest, ReadsPlainAndHashedKeysBesideCommentsAndBlankLines) {
  const std::string text = absl::StrCat(
      "# keys of the test tenants\n"
      "\n"
      "alice-key-1 alice\n"
      "   alice-key-2\talice   # rotated in March\r\n"
      "sha256:",
      server::HashApiKeyHex("bob-key-1"),
      " bob\n"
      "  # an indented comment\n"
      "sha256:",
      absl::AsciiStrToUpper(server::HashApiKeyHex("carol-key-1")), " carol.team_1-x\n");
  auto keys = ApiKeys::Parse(text, "keys.txt");
  ASSERT_TRUE(keys.ok()) << keys.status();
  EXPECT_EQ(keys->key_count(), 4u);
  EXPECT_EQ(keys->tenant_count(), 3u);
  EXPECT_EQ(keys->TenantOf("alice-key-1"), "alice");
  EXPECT_EQ(keys->TenantOf("alice-key-2"), "alice");
  EXPECT_EQ(keys->TenantOf("bob-key-1"), "bob");  // stored only as its hash
  EXPECT_EQ(keys->TenantOf("carol-key-1"), "carol.team_1-x");
  EXPECT_EQ(keys->TenantOf("alice-key-3"), std::nullopt);
  EXPECT_EQ(keys->TenantOf(""), std::nullopt);
  EXPECT_EQ(keys->TenantOf("alice"), std::nullopt);  // a tenant name is not a key
  // The hash line is not a key itself.
  EXPECT_EQ(keys->TenantOf("sha256:" + server::HashApiKeyHex("bob-key-1")), std::nullopt);
}

TEST(ApiKeysTest, TenantOfCallerReadsEitherHeaderAndNeverEchoesTheKey) {
  auto keys = ApiKeys::Parse("alice-key alice\nbob-key bob\n", "keys.txt");
  ASSERT_TRUE(keys.ok()) << keys.status();
  auto tenant = [&](std::optional<absl::string_view> authorization,
                    std::optional<absl::string_view> x_api_key) {
    return keys->TenantOfCaller(authorization ? &*authorization : nullptr,
                                x_api_key ? &*x_api_key : nullptr);
  };
  EXPECT_EQ(*tenant("Bearer alice-key", std::nullopt), "alice");
  EXPECT_EQ(*tenant("bEaReR   alice-key ", std::nullopt), "alice");  // scheme in any case
  EXPECT_EQ(*tenant(std::nullopt, " bob-key"), "bob");
  EXPECT_EQ(*tenant("Basic abc", "bob-key"), "bob");           // not a bearer token: x-api-key
  EXPECT_EQ(*tenant("Bearer alice-key", "bob-key"), "alice");  // authorization first
  const auto missing = tenant(std::nullopt, std::nullopt);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_TRUE(absl::StartsWith(missing.status().message(), "missing API key"));
  EXPECT_EQ(tenant("Bearer ", std::nullopt).status().code(), absl::StatusCode::kUnauthenticated);
  const auto unknown = tenant("Bearer mallory-key", std::nullopt);
  EXPECT_EQ(unknown.status().message(), "unknown API key");
}

TEST(ApiKeysTest, HashIsSha256InLowercaseHex) {
  EXPECT_EQ(server::HashApiKeyHex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(server::HashApiKeyHex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(ApiKeysTest, MalformedLinesAreRefusedNamingTheirLine) {
  const std::string good = "good-key alice\n";
  struct Case {
    std::string text;
    std::string want;  // in the message
  };
  const std::vector<Case> cases = {
      {good + "lonely-key\n", "keys.txt line 2: expected \"KEY TENANT\""},
      {good + "# fine\nsecret-key alice extra\n", "keys.txt line 3: expected"},
      {good + "sha256:abcdef alice\n", "line 2: \"sha256:\" must be followed by the 64 hex"},
      {good + "sha256:" + std::string(64, 'g') + " alice\n", "line 2: \"sha256:\""},
      {"secret-key ali/ce\n", "line 1: tenant: character 3 is not one of [A-Za-z0-9._-]"},
      {"secret-key " + std::string(65, 't') + "\n", "line 1: tenant: 65 characters"},
      {good + "\nsecret\x01key alice\n", "line 3: the key has a character that is not printable"},
      {"secret-key al\xc3\xa9\n", "line 1: tenant: character 2"},
  };
  for (const Case& c : cases) {
    auto keys = ApiKeys::Parse(c.text, "keys.txt");
    ASSERT_FALSE(keys.ok()) << c.text;
    EXPECT_EQ(keys.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StrContains(keys.status().message(), c.want))
        << keys.status() << "\nwanted: " << c.want;
    EXPECT_FALSE(absl::StrContains(keys.status().message(), "secret")) << keys.status();
  }
}

TEST(ApiKeysTest, DuplicateKeysAreRefusedInEitherForm) {
  auto plain = ApiKeys::Parse("k-one alice\nk-two bob\nk-one bob\n", "f");
  ASSERT_FALSE(plain.ok());
  EXPECT_TRUE(absl::StrContains(plain.status().message(), "f line 3: the same key as line 1"))
      << plain.status();
  // The same key once plain and once hashed, even for the same tenant.
  auto mixed = ApiKeys::Parse(
      absl::StrCat("# c\nk-one alice\nsha256:", server::HashApiKeyHex("k-one"), " alice\n"), "f");
  ASSERT_FALSE(mixed.ok());
  EXPECT_TRUE(absl::StrContains(mixed.status().message(), "f line 3: the same key as line 2"))
      << mixed.status();
  // One tenant with several different keys is fine.
  EXPECT_TRUE(ApiKeys::Parse("k-one alice\nk-two alice\n", "f").ok());
}

TEST(ApiKeysTest, AFileWithoutKeysOrUnreadableIsRefused) {
  auto empty = ApiKeys::Parse("# nothing yet\n\n   \n", "keys.txt");
  ASSERT_FALSE(empty.ok());
  EXPECT_TRUE(absl::StrContains(empty.status().message(), "keys.txt: no keys")) << empty.status();

  const std::string dir = MakeTempDir("api-keys");
  const std::string path = dir + "/keys.txt";
  WriteFile(path, "file-key dave\n");
  auto loaded = ApiKeys::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->TenantOf("file-key"), "dave");
  auto missing = ApiKeys::Load(dir + "/nope.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(absl::StrContains(missing.status().message(), "cannot read")) << missing.status();
  WriteFile(path, "file-key dave\nfile-key erin\n");
  auto bad = ApiKeys::Load(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(absl::StrContains(bad.status().message(), path + " line 2")) << bad.status();
}

TEST(ApiKeysTest, TenantNamesAndStoreIds) {
  for (const std::string& ok : {std::string("a"), std::string("Alice.Team-1_x"),
                                std::string(".hidden"), std::string(64, 'z')}) {
    EXPECT_TRUE(server::ValidateTenantName(ok).ok()) << ok;
  }
  for (const std::string& bad : {std::string(), std::string(65, 'z'), std::string("a/b"),
                                 std::string("a b"), std::string("a:b")}) {
    EXPECT_FALSE(server::ValidateTenantName(bad).ok()) << bad;
  }
  EXPECT_EQ(server::StoreId("alice", "walker"), "alice/walker");
  EXPECT_EQ(server::StoreId("", "walker"), "walker");
  EXPECT_EQ(server::TenantPrefix("alice"), "alice/");
  EXPECT_EQ(server::TenantPrefix(""), "");
}

// ---------------------------------------------------------------------------------------------
// transmomo-server's security flags.

TEST(SecurityFlagsTest, AuthenticationMustBeChosen) {
  server::ServerOptions options;
  EXPECT_EQ(options.api_keys, nullptr);  // the library default (and the tests'): auth off
  EXPECT_EQ(TestServerOptions(Model()).api_keys, nullptr);

  server::SecurityFlags neither;
  auto s = server::ApplySecurityFlags(neither, &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(s.message(), "--api-keys FILE")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "--insecure-no-auth")) << s;

  const std::string dir = MakeTempDir("security-flags");
  WriteFile(dir + "/keys.txt", "k-one alice\n");
  server::SecurityFlags both;
  both.api_keys_file = dir + "/keys.txt";
  both.insecure_no_auth = true;
  s = server::ApplySecurityFlags(both, &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(s.message(), "contradict")) << s;

  server::SecurityFlags insecure;
  insecure.insecure_no_auth = true;
  ASSERT_TRUE(server::ApplySecurityFlags(insecure, &options).ok());
  EXPECT_EQ(options.api_keys, nullptr);
  EXPECT_TRUE(options.tls.cert_chain.empty());

  server::SecurityFlags keyed;
  keyed.api_keys_file = dir + "/keys.txt";
  ASSERT_TRUE(server::ApplySecurityFlags(keyed, &options).ok());
  ASSERT_NE(options.api_keys, nullptr);
  EXPECT_EQ(options.api_keys->TenantOf("k-one"), "alice");

  WriteFile(dir + "/bad.txt", "k-one alice\nk-two\n");
  keyed.api_keys_file = dir + "/bad.txt";
  s = server::ApplySecurityFlags(keyed, &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(s.message(), "--api-keys: ")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "line 2")) << s;
  keyed.api_keys_file = dir + "/missing.txt";
  s = server::ApplySecurityFlags(keyed, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "cannot read")) << s;
}

TEST(SecurityFlagsTest, TlsFlagsGoTogetherAndMustBeReadable) {
  const std::string dir = MakeTempDir("tls-flags");
  WriteFile(dir + "/not-pem.txt", "hello\n");
  server::ServerOptions options;
  server::SecurityFlags f;
  f.insecure_no_auth = true;
  f.tls_cert_file = dir + "/not-pem.txt";
  auto s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "--tls-cert and --tls-key go together")) << s;
  f.tls_cert_file.clear();
  f.tls_key_file = dir + "/not-pem.txt";
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "go together")) << s;
  f.tls_key_file.clear();
  f.tls_client_ca_file = dir + "/not-pem.txt";
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "--tls-client-ca needs --tls-cert")) << s;
  f.tls_client_ca_file.clear();
  f.tls_cert_file = dir + "/missing.pem";
  f.tls_key_file = dir + "/not-pem.txt";
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(s.message(), "--tls-cert " + dir + "/missing.pem: cannot read"))
      << s;
  f.tls_cert_file = dir + "/not-pem.txt";
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "no PEM certificate")) << s;
  EXPECT_TRUE(options.tls.cert_chain.empty());  // nothing applied on failure
}

TEST(SecurityFlagsTest, StartRefusesHalfAKeyPair) {
  server::ServerOptions options = TestServerOptions(Model());
  options.tls.cert_chain = "-----BEGIN CERTIFICATE-----\n";
  auto s = server::TransmomoServer::Start(options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  options.tls = {};
  options.tls.client_ca = "-----BEGIN CERTIFICATE-----\n";
  s = server::TransmomoServer::Start(options);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
}

// ---------------------------------------------------------------------------------------------
// A server with API keys.

constexpr char kAliceKey[] = "alice-key-4f1c9e";
constexpr char kBobKey[] = "bob-key-77d0a2";  // in the file only as its SHA-256
constexpr char kCarolKey[] = "carol-key-0b93e1";
constexpr char kDaveKey[] = "dave-key-c5a8f7";
constexpr char kErinKey[] = "erin-key-9e04b6";
constexpr char kFrankKey[] = "frank-key-31d7c2";

// Every Retargeter RPC with an empty request.
struct Rpc {
  const char* name;
  std::function<grpc::Status(v1::Retargeter::Stub*, grpc::ClientContext*)> call;
};

// The unary RPC `method` as an Rpc named `name`.
template <typename Request, typename Response>
Rpc UnaryRpc(const char* name,
             grpc::Status (v1::Retargeter::Stub::*method)(grpc::ClientContext*, const Request&,
                                                          Response*)) {
  return {name, [method](v1::Retargeter::Stub* s, grpc::ClientContext* c) {
            Response r;
            return (s->*method)(c, Request(), &r);
          }};
}

std::vector<Rpc> AllRpcs() {
  using Stub = v1::Retargeter::Stub;
  return {
      UnaryRpc("Encode", &Stub::Encode),
      UnaryRpc("Decode", &Stub::Decode),
      UnaryRpc("Retarget", &Stub::Retarget),
      {"RenderView",
       [](Stub* s, grpc::ClientContext* c) { return ReadAll(s, c, v1::RenderViewRequest()); }},
      UnaryRpc("CreateActor", &Stub::CreateActor),
      UnaryRpc("GetActor", &Stub::GetActor),
      UnaryRpc("ListActors", &Stub::ListActors),
      UnaryRpc("DeleteActor", &Stub::DeleteActor),
  };
}

grpc::Status CheckHealth(const std::shared_ptr<grpc::Channel>& channel,
                         const std::string& service = "") {
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext ctx;
  SetDeadline(&ctx, 10);
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse resp;
  grpc::Status s = stub->Check(&ctx, req, &resp);
  if (s.ok() && resp.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
    return grpc::Status(grpc::StatusCode::UNKNOWN, "not SERVING");
  }
  return s;
}

class AuthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("auth"));
    const std::string keys = *dir_ + "/keys.txt";
    WriteFile(keys, absl::StrCat("# tenants of the auth tests\n", kAliceKey, " alice\nsha256:",
                                 server::HashApiKeyHex(kBobKey), " bob\n", kCarolKey, " carol\n",
                                 kDaveKey, " dave\n", kErinKey, " erin\n", kFrankKey, " frank\n"));
    server::ServerOptions options = TestServerOptions(Model());
    server::SecurityFlags flags;
    flags.api_keys_file = keys;
    if (auto s = server::ApplySecurityFlags(flags, &options); !s.ok()) {
      FAIL() << s;
    }
    server_ = new TestServer(options);
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(server_, nullptr); }

  // A context carrying `key` as "authorization: Bearer KEY" (none for "").
  static void WithKey(grpc::ClientContext* ctx, const std::string& key) {
    SetDeadline(ctx, 60);
    if (!key.empty()) ctx->AddMetadata("authorization", "Bearer " + key);
  }

  // The unary RPC `method` with `req`, called with `key` (WithKey); the answer lands in *resp
  // where one is given.
  template <typename Request, typename Response>
  static grpc::Status CallAs(
      const std::string& key,
      grpc::Status (v1::Retargeter::Stub::*method)(grpc::ClientContext*, const Request&, Response*),
      const std::common_type_t<Request>& req, std::common_type_t<Response>* resp = nullptr) {
    grpc::ClientContext ctx;
    WithKey(&ctx, key);
    Response ignored;
    return (server_->stub().get()->*method)(&ctx, req, resp != nullptr ? resp : &ignored);
  }

  static grpc::Status CreateActor(const std::string& key, const std::string& id, Figure figure,
                                  int frames, bool overwrite = false,
                                  v1::CreateActorResponse* out = nullptr) {
    v1::CreateActorRequest req;
    req.set_actor_id(id);
    *req.mutable_sequence() = MakeSequence(figure, frames);
    req.set_overwrite(overwrite);
    return CallAs(key, &v1::Retargeter::Stub::CreateActor, req, out);
  }

  static grpc::Status GetActor(const std::string& key, const std::string& id,
                               v1::ActorProfile* out = nullptr) {
    v1::GetActorRequest req;
    req.set_actor_id(id);
    v1::GetActorResponse resp;
    grpc::Status s = CallAs(key, &v1::Retargeter::Stub::GetActor, req, &resp);
    if (out != nullptr) *out = resp.profile();
    return s;
  }

  static grpc::Status DeleteActor(const std::string& key, const std::string& id) {
    v1::DeleteActorRequest req;
    req.set_actor_id(id);
    return CallAs(key, &v1::Retargeter::Stub::DeleteActor, req);
  }

  static grpc::Status RetargetOnto(const std::string& key, const std::string& id) {
    v1::RetargetRequest req;
    *req.mutable_source() = MakeSequence(Figure::kDancer, 16);
    req.set_actor_id(id);
    return CallAs(key, &v1::Retargeter::Stub::Retarget, req);
  }

  static grpc::Status RenderOnto(const std::string& key, const std::string& id, int* frames) {
    v1::RenderViewRequest req;
    *req.mutable_retarget()->mutable_source() = MakeSequence(Figure::kDancer, 8);
    req.mutable_retarget()->set_actor_id(id);
    req.set_width(64);
    req.set_height(64);
    grpc::ClientContext ctx;
    WithKey(&ctx, key);
    auto reader = server_->stub()->RenderView(&ctx, req);
    v1::RenderViewResponse msg;
    *frames = 0;
    while (reader->Read(&msg)) ++*frames;
    return reader->Finish();
  }

  // Every page of ListActors with `page_size`; the tokens go to *tokens.
  static std::vector<v1::ActorProfile> ListAll(const std::string& key, int page_size,
                                               std::vector<std::string>* tokens = nullptr) {
    std::vector<v1::ActorProfile> all;
    const auto list = [&key](const v1::ListActorsRequest& req, v1::ListActorsResponse* resp) {
      return CallAs(key, &v1::Retargeter::Stub::ListActors, req, resp);
    };
    for (const auto& page : ListActorPages(list, page_size)) {
      for (const auto& p : page.actors()) all.push_back(p);
      const std::string& token = page.next_page_token();
      if (tokens != nullptr && !token.empty()) tokens->push_back(token);
    }
    return all;
  }

  static std::vector<std::string> Ids(const std::vector<v1::ActorProfile>& profiles) {
    std::vector<std::string> ids;
    for (const auto& p : profiles) ids.push_back(p.actor_id());
    return ids;
  }

  static std::string* dir_;
  static TestServer* server_;
};

std::string* AuthTest::dir_ = nullptr;
TestServer* AuthTest::server_ = nullptr;

TEST_F(AuthTest, EveryRpcRefusesCallersWithoutAKnownKey) {
  struct Metadata {
    const char* header;  // nullptr: none
    std::string value;
    const char* want;  // message prefix
  };
  const std::vector<Metadata> refused = {
      {nullptr, "", "missing API key"},
      {"authorization", "Bearer not-a-real-key", "unknown API key"},
      {"x-api-key", "not-a-real-key", "unknown API key"},
      {"authorization", "Basic not-a-real-key", "missing API key"},
      {"authorization", std::string("Bearer ") + kAliceKey + "x", "unknown API key"},
      {"x-api-key", "sha256:" + server::HashApiKeyHex(kBobKey), "unknown API key"},
  };
  const int64_t before = server_->server().service().counters().calls_unauthenticated.load();
  int64_t refusals = 0;
  for (const Rpc& rpc : AllRpcs()) {
    for (const Metadata& m : refused) {
      grpc::ClientContext ctx;
      SetDeadline(&ctx, 30);
      if (m.header != nullptr) ctx.AddMetadata(m.header, m.value);
      auto stub = server_->stub();
      const grpc::Status s = rpc.call(stub.get(), &ctx);
      EXPECT_EQ(s.error_code(), grpc::StatusCode::UNAUTHENTICATED)
          << rpc.name << " with " << (m.header ? m.header : "no key") << ": " << s.error_message();
      EXPECT_TRUE(absl::StartsWith(s.error_message(), m.want))
          << rpc.name << ": " << s.error_message();
      EXPECT_FALSE(absl::StrContains(s.error_message(), "not-a-real-key")) << s.error_message();
      EXPECT_FALSE(absl::StrContains(s.error_message(), kAliceKey)) << s.error_message();
      ++refusals;
    }
    // With a known key, in any of the accepted spellings, the same empty request gets past
    // authentication: INVALID_ARGUMENT for the request (OK for ListActors).
    const std::vector<std::pair<std::string, std::string>> accepted = {
        {"authorization", std::string("Bearer ") + kAliceKey},
        {"authorization", std::string("bearer ") + kBobKey},
        {"x-api-key", kCarolKey},
    };
    for (const auto& [header, value] : accepted) {
      grpc::ClientContext ctx;
      SetDeadline(&ctx, 30);
      ctx.AddMetadata(header, value);
      auto stub = server_->stub();
      const grpc::Status s = rpc.call(stub.get(), &ctx);
      const grpc::StatusCode want = std::string(rpc.name) == "ListActors"
                                        ? grpc::StatusCode::OK
                                        : grpc::StatusCode::INVALID_ARGUMENT;
      EXPECT_EQ(s.error_code(), want)
          << rpc.name << " with " << header << ": " << s.error_message();
    }
  }
  EXPECT_EQ(server_->server().service().counters().calls_unauthenticated.load() - before, refusals);
}

TEST_F(AuthTest, HealthNeedsNoKey) {
  EXPECT_TRUE(CheckHealth(server_->channel()).ok());
  EXPECT_TRUE(CheckHealth(server_->channel(), server::kServiceName).ok());
}

TEST_F(AuthTest, TenantsCannotReachEachOthersActors) {
  ASSERT_TRUE(CreateActor(kAliceKey, "walker", Figure::kWalker, 40).ok());
  // What a caller is told about an actor id that exists nowhere, with "ghost" as the id.
  const auto as_walker = [](const grpc::Status& s) {
    return absl::StrReplaceAll(s.error_message(), {{"ghost", "walker"}});
  };
  const grpc::Status get_ghost = GetActor(kBobKey, "ghost");
  ASSERT_EQ(get_ghost.error_code(), grpc::StatusCode::NOT_FOUND);

  // Bob cannot read, use or delete Alice's walker, and is told just what a missing id tells.
  const grpc::Status get = GetActor(kBobKey, "walker");
  EXPECT_EQ(get.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(get.error_message(), as_walker(get_ghost));
  const grpc::Status del = DeleteActor(kBobKey, "walker");
  EXPECT_EQ(del.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(del.error_message(), as_walker(DeleteActor(kBobKey, "ghost")));
  const grpc::Status retarget = RetargetOnto(kBobKey, "walker");
  EXPECT_EQ(retarget.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(retarget.error_message(), as_walker(RetargetOnto(kBobKey, "ghost")));
  int frames = 0;
  const grpc::Status render = RenderOnto(kBobKey, "walker", &frames);
  EXPECT_EQ(render.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(frames, 0);
  EXPECT_EQ(render.error_message(), as_walker(RenderOnto(kBobKey, "ghost", &frames)));
  for (const grpc::Status* s : {&get, &del, &retarget, &render}) {
    EXPECT_FALSE(absl::StrContains(s->error_message(), "alice")) << s->error_message();
  }

  // Alice's walker is still there and usable by Alice.
  v1::ActorProfile alices;
  ASSERT_TRUE(GetActor(kAliceKey, "walker", &alices).ok());
  EXPECT_EQ(alices.actor_id(), "walker");
  EXPECT_EQ(alices.frames(), 40);
  EXPECT_TRUE(RetargetOnto(kAliceKey, "walker").ok());
  ASSERT_TRUE(RenderOnto(kAliceKey, "walker", &frames).ok());
  EXPECT_EQ(frames, 8);

  // Bob's own walker: a create without overwrite succeeds in his namespace and leaves Alice's.
  v1::CreateActorResponse created;
  ASSERT_TRUE(CreateActor(kBobKey, "walker", Figure::kDancer, 56, false, &created).ok());
  EXPECT_FALSE(created.replaced());
  EXPECT_EQ(created.profile().actor_id(), "walker");
  v1::ActorProfile bobs;
  ASSERT_TRUE(GetActor(kBobKey, "walker", &bobs).ok());
  EXPECT_EQ(bobs.frames(), 56);
  ASSERT_TRUE(GetActor(kAliceKey, "walker", &alices).ok());
  EXPECT_EQ(alices.frames(), 40);
  // Re-creating without overwrite is refused in one's own namespace, naming only the actor id.
  const grpc::Status again = CreateActor(kAliceKey, "walker", Figure::kWalker, 40);
  EXPECT_EQ(again.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_TRUE(absl::StrContains(again.error_message(), "\"walker\"")) << again.error_message();
  EXPECT_FALSE(absl::StrContains(again.error_message(), "alice")) << again.error_message();
  // The store holds both under their namespaces.
  EXPECT_TRUE(server_->server().store().Get("alice/walker").ok());
  EXPECT_TRUE(server_->server().store().Get("bob/walker").ok());
  EXPECT_EQ(server_->server().store().Get("walker").status().code(), absl::StatusCode::kNotFound);

  // Bob deleting his walker leaves Alice's.
  ASSERT_TRUE(DeleteActor(kBobKey, "walker").ok());
  EXPECT_EQ(GetActor(kBobKey, "walker").error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(GetActor(kAliceKey, "walker").ok());
}

TEST_F(AuthTest, ListActorsShowsOnlyTheCallersActors) {
  // Carol and Dave (alone in these namespaces): ids that interleave in byte order.
  for (const char* id : {"c-one", "m-two", "z-three", "mid"}) {
    ASSERT_TRUE(CreateActor(kCarolKey, id, Figure::kWalker, 24).ok()) << id;
  }
  for (const char* id : {"a-first", "m-two", "n-dave", "zz"}) {
    ASSERT_TRUE(CreateActor(kDaveKey, id, Figure::kDancer, 32).ok()) << id;
  }
  const std::vector<std::string> carol = {"c-one", "m-two", "mid", "z-three"};
  const std::vector<std::string> dave = {"a-first", "m-two", "n-dave", "zz"};
  for (int page_size : {1, 2, 3, 4, 10}) {
    std::vector<v1::ActorProfile> got = ListAll(kCarolKey, page_size);
    EXPECT_EQ(Ids(got), carol) << "page size " << page_size;
    for (const auto& p : got) EXPECT_EQ(p.frames(), 24) << p.actor_id();
    got = ListAll(kDaveKey, page_size);
    EXPECT_EQ(Ids(got), dave) << "page size " << page_size;
    for (const auto& p : got) EXPECT_EQ(p.frames(), 32) << p.actor_id();
  }
  // A full last page has no token (the next tenant's ids do not count as "more").
  {
    v1::ListActorsRequest req;
    req.set_page_size(4);
    grpc::ClientContext ctx;
    WithKey(&ctx, kCarolKey);
    v1::ListActorsResponse resp;
    ASSERT_TRUE(server_->stub()->ListActors(&ctx, req, &resp).ok());
    EXPECT_EQ(resp.actors_size(), 4);
    EXPECT_EQ(resp.next_page_token(), "");
  }

  // Carol's page tokens in Dave's hands: they only ever page through Dave's own actors.
  std::vector<std::string> tokens;
  ListAll(kCarolKey, 1, &tokens);
  ASSERT_EQ(tokens.size(), 3u);  // after c-one, m-two, mid
  const std::vector<std::vector<std::string>> dave_after = {
      {"m-two", "n-dave", "zz"}, {"n-dave", "zz"}, {"n-dave", "zz"}};
  for (size_t i = 0; i < tokens.size(); ++i) {
    v1::ListActorsRequest req;
    req.set_page_size(10);
    req.set_page_token(tokens[i]);
    grpc::ClientContext ctx;
    WithKey(&ctx, kDaveKey);
    v1::ListActorsResponse resp;
    ASSERT_TRUE(server_->stub()->ListActors(&ctx, req, &resp).ok());
    std::vector<std::string> ids;
    for (const auto& p : resp.actors()) {
      ids.push_back(p.actor_id());
      EXPECT_EQ(p.frames(), 32) << "token " << i << " showed " << p.actor_id();
    }
    EXPECT_EQ(ids, dave_after[i]) << "token " << i;
  }
  // A forged token naming another namespace is not a token at all.
  v1::ListActorsRequest forged;
  forged.set_page_token(absl::WebSafeBase64Escape("after:carol/c-one"));
  grpc::ClientContext ctx;
  WithKey(&ctx, kDaveKey);
  v1::ListActorsResponse resp;
  const grpc::Status s = server_->stub()->ListActors(&ctx, forged, &resp);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_EQ(resp.actors_size(), 0);
}

// Without authentication every caller is the tenant "": namespaced ids (left by a server with
// keys on the same store) are neither listed nor reachable.
TEST(NoAuthTest, ListsOnlyIdsWithoutANamespace) {
  TestServer server(TestServerOptions(Model()));
  auto stub = server.stub();
  {
    v1::CreateActorRequest req;
    req.set_actor_id("b");
    *req.mutable_sequence() = MakeSequence(Figure::kWalker, 24);
    grpc::ClientContext ctx;
    SetDeadline(&ctx);
    v1::CreateActorResponse resp;
    ASSERT_TRUE(stub->CreateActor(&ctx, req, &resp).ok());
  }
  auto profile = server.server().store().Get("b");
  ASSERT_TRUE(profile.ok()) << profile.status();
  for (const char* id : {"a", "a/x", "b/1", "b/2", "b/3", "ba", "c/z", "d", "d/d", "e/1"}) {
    server::ActorProfile p = *profile;
    p.id = id;
    ASSERT_TRUE(server.server().store().Put(p, false, nullptr).ok()) << id;
  }
  const std::vector<std::string> want = {"a", "b", "ba", "d"};
  for (int page_size : {1, 2, 3, 4, 5, 50}) {
    std::vector<std::string> ids;
    std::string token;
    int pages = 0;
    do {
      v1::ListActorsRequest req;
      req.set_page_size(page_size);
      req.set_page_token(token);
      grpc::ClientContext ctx;
      SetDeadline(&ctx);
      v1::ListActorsResponse resp;
      ASSERT_TRUE(stub->ListActors(&ctx, req, &resp).ok());
      for (const auto& p : resp.actors()) ids.push_back(p.actor_id());
      token = resp.next_page_token();
      ASSERT_LT(++pages, 10);
    } while (!token.empty());
    EXPECT_EQ(ids, want) << "page size " << page_size;
    EXPECT_EQ(pages, (static_cast<int>(want.size()) + page_size - 1) / page_size)
        << "page size " << page_size;  // no empty trailing page
  }
}

// ---------------------------------------------------------------------------------------------
// The CLI's key.

TEST_F(AuthTest, CliSendsTheKeyFromTheFlagOrTheEnvironment) {
  const std::string clip = *dir_ + "/cli-walker.json";
  ASSERT_TRUE(client::WriteTextFile(
                  clip, formats::TransmomoJson(
                            KeypointClipFromProto(MakeSequence(Figure::kWalker, 30)))
                            .dump())
                  .ok());
  unsetenv("TRANSMOMO_API_KEY");
  client::ActorCommand o;
  o.connection.server = server_->address();
  o.input.quiet = o.output.quiet = true;
  o.output.path = *dir_ + "/cli-out.json";

  EXPECT_EQ(client::RunHealth({o.connection}, {}), 0);                // no key needed
  EXPECT_EQ(client::RunActor(o, {"create", "cli-walker", clip}), 1);  // UNAUTHENTICATED
  o.connection.api_key = kErinKey;                                    // --api-key
  ASSERT_EQ(client::RunActor(o, {"create", "cli-walker", clip}), 0);
  EXPECT_TRUE(server_->server().store().Get("erin/cli-walker").ok());

  o.connection.api_key.clear();
  EXPECT_EQ(client::RunActor(o, {"get", "cli-walker"}), 1);
  setenv("TRANSMOMO_API_KEY", (std::string(" ") + kErinKey + "\n").c_str(), 1);
  std::remove(o.output.path.c_str());
  ASSERT_EQ(client::RunActor(o, {"get", "cli-walker"}), 0);
  const nlohmann::json got = nlohmann::json::parse(ReadFile(o.output.path));
  EXPECT_EQ(got["actor_id"], "cli-walker");
  EXPECT_EQ(got["frames"], 30);
  // --api-key wins over the environment: Frank has no cli-walker.
  o.connection.api_key = kFrankKey;
  EXPECT_EQ(client::RunActor(o, {"get", "cli-walker"}), 1);
  // A key gRPC metadata cannot carry is a usage error before any call.
  o.connection.api_key = "two words";
  EXPECT_FALSE(client::ApiKey(o.connection).ok());
  EXPECT_EQ(client::RunActor(o, {"get", "cli-walker"}), 1);
  o.connection.api_key.clear();
  auto from_env = client::ApiKey(o.connection);
  ASSERT_TRUE(from_env.ok());
  EXPECT_EQ(*from_env, kErinKey);  // trimmed
  unsetenv("TRANSMOMO_API_KEY");
  EXPECT_EQ(*client::ApiKey(o.connection), "");
}

TEST(CliTlsOptionsTest, ChannelCredentialsRefuseHalfAKeyPairAndUnreadableFiles) {
  client::HealthCommand o;
  ASSERT_TRUE(client::ChannelCredentials(o.connection).ok());  // plain text
  o.connection.tls_server_name = "localhost";
  EXPECT_TRUE(absl::StrContains(client::ChannelCredentials(o.connection).status().message(),
                                "--tls-server-name needs TLS"));
  o.connection.tls_server_name.clear();
  o.connection.tls_cert = "/nonexistent/client.pem";
  EXPECT_TRUE(absl::StrContains(client::ChannelCredentials(o.connection).status().message(),
                                "--tls-cert and --tls-key go together"));
  o.connection.tls_cert.clear();
  o.connection.tls_ca = "/nonexistent/ca.pem";
  auto s = client::ChannelCredentials(o.connection);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(absl::StrContains(s.status().message(), "--tls-ca /nonexistent/ca.pem: cannot read"))
      << s.status();
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 1);
}

// ---------------------------------------------------------------------------------------------
// TLS and mTLS, with certificates made by the openssl CLI.

constexpr char kMakeCertificates[] = R"sh(set -e
cat > ca.cnf <<'EOF'
[req]
distinguished_name = dn
prompt = no
[dn]
CN = transmomo test CA
[v3_ca]
basicConstraints = critical,CA:TRUE
keyUsage = critical,keyCertSign,cRLSign
subjectKeyIdentifier = hash
EOF
cat > leaf.cnf <<'EOF'
[req]
distinguished_name = dn
prompt = no
[dn]
CN = transmomo test
EOF
cat > server.ext <<'EOF'
basicConstraints = CA:FALSE
keyUsage = critical,digitalSignature,keyEncipherment
extendedKeyUsage = serverAuth
subjectAltName = DNS:localhost,IP:127.0.0.1
EOF
cat > client.ext <<'EOF'
basicConstraints = CA:FALSE
keyUsage = critical,digitalSignature,keyEncipherment
extendedKeyUsage = clientAuth
EOF
ec="-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes"
for ca in ca other-ca; do
  openssl req -x509 -config ca.cnf -extensions v3_ca $ec -keyout $ca.key -out $ca.pem -days 2
done
serial=10
leaf() {  # name, signing CA, extensions
  openssl req -new -config leaf.cnf $ec -keyout $1.key -out $1.csr
  serial=$((serial + 1))
  openssl x509 -req -in $1.csr -CA $2.pem -CAkey $2.key -set_serial $serial -days 2 \
    -extfile $3 -out $1.pem
}
leaf server ca server.ext
leaf client ca client.ext
leaf stranger other-ca client.ext
)sh";

class TlsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (std::system("openssl version >/dev/null 2>&1") != 0) return;  // SetUp skips
    dir_ = new std::string(MakeTempDir("tls"));
    WriteFile(*dir_ + "/make-certificates.sh", kMakeCertificates);
    const std::string cmd =
        absl::StrCat("cd '", *dir_, "' && sh make-certificates.sh >openssl.log 2>&1");
    if (std::system(cmd.c_str()) != 0) {
      FAIL() << "the openssl CLI could not make the test certificates:\n"
             << ReadFile(*dir_ + "/openssl.log");
    }
    server::SecurityFlags tls;
    tls.insecure_no_auth = true;
    tls.tls_cert_file = *dir_ + "/server.pem";
    tls.tls_key_file = *dir_ + "/server.key";
    server::ServerOptions options = TestServerOptions(Model());
    if (auto s = server::ApplySecurityFlags(tls, &options); !s.ok()) FAIL() << s;
    tls_server_ = new TestServer(options);

    // mTLS, with API keys on top.
    WriteFile(*dir_ + "/keys.txt", absl::StrCat(kAliceKey, " alice\n"));
    server::SecurityFlags mtls = tls;
    mtls.insecure_no_auth = false;
    mtls.api_keys_file = *dir_ + "/keys.txt";
    mtls.tls_client_ca_file = *dir_ + "/ca.pem";
    options = TestServerOptions(Model());
    if (auto s = server::ApplySecurityFlags(mtls, &options); !s.ok()) FAIL() << s;
    EXPECT_FALSE(options.tls.client_ca.empty());
    mtls_server_ = new TestServer(options);
  }
  static void TearDownTestSuite() {
    delete tls_server_;
    delete mtls_server_;
    tls_server_ = mtls_server_ = nullptr;
  }
  void SetUp() override {
    if (dir_ == nullptr) GTEST_SKIP() << "the openssl CLI is not installed";
    ASSERT_NE(tls_server_, nullptr);
    ASSERT_NE(mtls_server_, nullptr);
  }

  static std::string Path(const std::string& name) { return *dir_ + "/" + name; }

  // A TLS channel trusting `ca`, presenting `client` (its .pem and .key) unless empty.
  static std::shared_ptr<grpc::Channel> TlsChannel(const TestServer& server, const std::string& ca,
                                                   const std::string& client = "",
                                                   const std::string& name_override = "") {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = ReadFile(Path(ca + ".pem"));
    if (!client.empty()) {
      ssl.pem_cert_chain = ReadFile(Path(client + ".pem"));
      ssl.pem_private_key = ReadFile(Path(client + ".key"));
    }
    grpc::ChannelArguments args;
    if (!name_override.empty()) args.SetSslTargetNameOverride(name_override);
    return grpc::CreateCustomChannel(server.address(), grpc::SslCredentials(ssl), args);
  }

  static grpc::Status ListActors(const std::shared_ptr<grpc::Channel>& channel,
                                 const std::string& key = "") {
    auto stub = v1::Retargeter::NewStub(channel);
    grpc::ClientContext ctx;
    SetDeadline(&ctx, 10);
    if (!key.empty()) ctx.AddMetadata("authorization", "Bearer " + key);
    v1::ListActorsResponse resp;
    return stub->ListActors(&ctx, v1::ListActorsRequest(), &resp);
  }

  static std::string* dir_;
  static TestServer* tls_server_;
  static TestServer* mtls_server_;
};

std::string* TlsTest::dir_ = nullptr;
TestServer* TlsTest::tls_server_ = nullptr;
TestServer* TlsTest::mtls_server_ = nullptr;

TEST_F(TlsTest, TlsClientTrustingTheCaIsServed) {
  const auto channel = TlsChannel(*tls_server_, "ca");
  EXPECT_TRUE(CheckHealth(channel).ok());
  const grpc::Status s = ListActors(channel);
  EXPECT_TRUE(s.ok()) << s.error_message();
  // The certificate names localhost too.
  EXPECT_TRUE(CheckHealth(TlsChannel(*tls_server_, "ca", "", "localhost")).ok());
}

TEST_F(TlsTest, PlainTextAndUntrustingClientsAreRefused) {
  const grpc::Status plain = ListActors(tls_server_->channel());
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();
  EXPECT_EQ(CheckHealth(tls_server_->channel()).error_code(), grpc::StatusCode::UNAVAILABLE);
  const grpc::Status other = ListActors(TlsChannel(*tls_server_, "other-ca"));
  EXPECT_EQ(other.error_code(), grpc::StatusCode::UNAVAILABLE) << other.error_message();
  // A certificate for another name than the one asked for.
  const grpc::Status name = ListActors(TlsChannel(*tls_server_, "ca", "", "elsewhere.example"));
  EXPECT_EQ(name.error_code(), grpc::StatusCode::UNAVAILABLE) << name.error_message();
}

TEST_F(TlsTest, MutualTlsNeedsAClientCertificateFromTheCa) {
  const grpc::Status bare = ListActors(TlsChannel(*mtls_server_, "ca"), kAliceKey);
  EXPECT_EQ(bare.error_code(), grpc::StatusCode::UNAVAILABLE) << bare.error_message();
  const grpc::Status stranger = ListActors(TlsChannel(*mtls_server_, "ca", "stranger"), kAliceKey);
  EXPECT_EQ(stranger.error_code(), grpc::StatusCode::UNAVAILABLE) << stranger.error_message();
  const grpc::Status plain = ListActors(mtls_server_->channel(), kAliceKey);
  EXPECT_EQ(plain.error_code(), grpc::StatusCode::UNAVAILABLE) << plain.error_message();

  const auto channel = TlsChannel(*mtls_server_, "ca", "client");
  EXPECT_TRUE(CheckHealth(channel).ok());
  const grpc::Status keyed = ListActors(channel, kAliceKey);
  EXPECT_TRUE(keyed.ok()) << keyed.error_message();
  // A certificate does not replace the API key.
  EXPECT_EQ(ListActors(channel).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

TEST_F(TlsTest, CliConnectsWithTlsFlags) {
  client::ActorCommand o;
  o.input.quiet = o.output.quiet = true;
  o.connection.deadline = absl::Seconds(10);
  o.connection.server = tls_server_->address();
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 1);  // plain text to a TLS port
  o.connection.tls_ca = Path("ca.pem");
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 0);
  o.connection.tls_server_name = "elsewhere.example";
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 1);
  o.connection.tls_server_name = "localhost";
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 0);
  o.connection.tls_server_name.clear();
  o.connection.tls_ca = Path("other-ca.pem");
  EXPECT_EQ(client::RunHealth({o.connection}, {}), 1);

  // mTLS with the API key: actor list works only with the client certificate.
  o.connection.server = mtls_server_->address();
  o.connection.tls_ca = Path("ca.pem");
  o.connection.api_key = kAliceKey;
  o.output.path = Path("list.json");
  EXPECT_EQ(client::RunActor(o, {"list"}), 1);
  o.connection.tls_cert = Path("client.pem");
  o.connection.tls_key = Path("client.key");
  ASSERT_EQ(client::RunActor(o, {"list"}), 0);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(o.output.path)), nlohmann::json::array());
}

TEST_F(TlsTest, FlagsRefuseAKeyOfAnotherCertificate) {
  server::ServerOptions options;
  server::SecurityFlags f;
  f.insecure_no_auth = true;
  f.tls_cert_file = Path("server.pem");
  f.tls_key_file = Path("client.key");
  auto s = server::ApplySecurityFlags(f, &options);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(s.message(), "is not the key of the certificate")) << s;
  f.tls_key_file = Path("server.pem");  // a certificate where a key belongs
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "no unencrypted PEM private key")) << s;
  f.tls_key_file = Path("server.key");
  f.tls_client_ca_file = Path("server.key");  // a key where certificates belong
  s = server::ApplySecurityFlags(f, &options);
  EXPECT_TRUE(absl::StrContains(s.message(), "--tls-client-ca")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "no PEM certificate")) << s;
  f.tls_client_ca_file = Path("ca.pem");
  ASSERT_TRUE(server::ApplySecurityFlags(f, &options).ok());
  EXPECT_EQ(options.tls.cert_chain, ReadFile(Path("server.pem")));
  EXPECT_EQ(options.tls.client_ca, ReadFile(Path("ca.pem")));
}

}  // namespace
}  // namespace transmomo::testing
