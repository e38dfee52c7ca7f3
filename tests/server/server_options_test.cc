// ResolveServerOptions (server/api/server.h): the machine-dependent defaults resolved for the
// cores, and every value out of range refused naming its flag.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "server/api/server.h"

namespace transmomo::server {
namespace {

TEST(ServerOptionsTest, ZeroDefaultsFollowTheCores) {
  ServerOptions o;
  o.engine.threads_per_slot = 2;
  o.engine.slots = 0;
  o.limits.max_concurrent_renders = 0;
  ASSERT_TRUE(ResolveServerOptions(8, &o).ok());
  EXPECT_EQ(o.engine.slots, 4);
  EXPECT_EQ(o.limits.max_concurrent_renders, 128);
  ServerOptions one;
  one.engine.threads_per_slot = 4;
  one.engine.slots = 0;
  EXPECT_EQ(ResolveServerOptions(2, &one).code(),  // 1 slot x 4 threads > 2 cores
            absl::StatusCode::kInvalidArgument);
}

TEST(ServerOptionsTest, ValuesOutOfRangeNameTheirFlag) {
  const std::vector<std::pair<std::function<void(ServerOptions*)>, std::string>> cases = {
      {[](ServerOptions* o) { o->engine.threads_per_slot = 0; }, "--threads_per_slot"},
      {[](ServerOptions* o) { o->engine.slots = 3; }, "--slots 3 x --threads_per_slot 1"},
      {[](ServerOptions* o) { o->engine.max_queued_calls = -2; }, "--max_queued_calls"},
      {[](ServerOptions* o) { o->min_pollers = 0; }, "--min_pollers"},
      {[](ServerOptions* o) { o->max_pollers = 0; }, "--max_pollers"},
      {[](ServerOptions* o) { o->limits.max_frames = 0; }, "--max_frames"},
      {[](ServerOptions* o) { o->max_message_bytes = 1000; }, "--max_message_bytes"},
      {[](ServerOptions* o) { o->limits.max_deadline_ms = 0; }, "--max_deadline_ms"},
      {[](ServerOptions* o) { o->limits.max_concurrent_renders = -1; }, "--max_concurrent_renders"},
      {[](ServerOptions* o) { o->drain = absl::Seconds(-1); }, "--drain_seconds"},
      {[](ServerOptions* o) { o->lame_duck = absl::Seconds(-1); }, "--lame_duck_seconds"},
  };
  for (const auto& [edit, flag] : cases) {
    ServerOptions o;
    o.engine.slots = 1;
    o.limits.max_concurrent_renders = 4;
    ASSERT_TRUE(ResolveServerOptions(2, &o).ok()) << flag;
    edit(&o);
    const absl::Status s = ResolveServerOptions(2, &o);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << flag;
    EXPECT_NE(s.message().find(flag), absl::string_view::npos) << s.message();
  }
}

}  // namespace
}  // namespace transmomo::server
