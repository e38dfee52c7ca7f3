// The CLI's --server parsing (client/lib/channel_config.h): one address, IP replica lists, URIs,
// and the refusals that say what to write instead.
#include "client/lib/channel_config.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace transmomo::client {
namespace {

TEST(GrpcTargetTest, OneAddressAndUrisPassThrough) {
  EXPECT_EQ(*GrpcTarget("localhost:50051"), "localhost:50051");
  EXPECT_EQ(*GrpcTarget("dns:///transmomo.default.svc:50051"),
            "dns:///transmomo.default.svc:50051");
  EXPECT_EQ(*GrpcTarget("ipv4:10.0.0.1:1,10.0.0.2:2"), "ipv4:10.0.0.1:1,10.0.0.2:2");
}

TEST(GrpcTargetTest, ReplicaListsBecomeAddressTargets) {
  EXPECT_EQ(*GrpcTarget("127.0.0.1:1,127.0.0.1:2, 10.1.2.3:3"),
            "ipv4:127.0.0.1:1,127.0.0.1:2,10.1.2.3:3");
  EXPECT_EQ(*GrpcTarget("[::1]:1,[fe80::2]:2"), "ipv6:[::1]:1,[fe80::2]:2");
}

TEST(GrpcTargetTest, RefusesWhatCannotBeBalanced) {
  auto names = GrpcTarget("a.example:1,b.example:2");
  ASSERT_FALSE(names.ok());
  EXPECT_NE(names.status().message().find("dns:///NAME:PORT"), std::string::npos);
  EXPECT_FALSE(GrpcTarget("127.0.0.1:1,[::1]:2").ok());    // mixed families
  EXPECT_FALSE(GrpcTarget("127.0.0.1,127.0.0.2:2").ok());  // no port
  EXPECT_FALSE(GrpcTarget("").ok());
}

TEST(ServiceConfigTest, RoundRobinAndRetriesOnlyForRepeatableCalls) {
  const nlohmann::json j = nlohmann::json::parse(ServiceConfigJson());
  EXPECT_TRUE(j["loadBalancingConfig"][0].contains("round_robin"));
  const auto& method = j["methodConfig"][0];
  EXPECT_EQ(method["retryPolicy"]["retryableStatusCodes"][0], "UNAVAILABLE");
  EXPECT_EQ(method["retryPolicy"]["retryableStatusCodes"][1], "RESOURCE_EXHAUSTED");
  EXPECT_EQ(method["retryPolicy"]["maxAttempts"], 5);
  // No retryThrottling: under overload it turns every refusal into an immediate failure; the
  // server paces retries with its pushback instead (channel_config.h).
  EXPECT_FALSE(j.contains("retryThrottling"));
  std::vector<std::string> names;
  for (const auto& n : method["name"]) names.push_back(n["method"]);
  EXPECT_NE(std::find(names.begin(), names.end(), "Retarget"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "CreateActor"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "DeleteActor"), names.end());
}

}  // namespace
}  // namespace transmomo::client
