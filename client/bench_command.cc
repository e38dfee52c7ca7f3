// `transmomo bench`: a load generator against a running service (or several replicas), for
// soak and scale-out tests. N caller threads, each on its own channel, issue a weighted mix of
// calls for a fixed time or call count; the result is JSON on stdout: calls, errors by status
// code, latency percentiles and throughput, overall and per method. Exit code 0 when every call
// succeeded, 1 otherwise (so a CI step fails on any error).
//
//   transmomo bench SOURCE_CLIP [--target CLIP] [--callers N] [--seconds S | --calls N]
//                   [--mix retarget=6,render=1,actor=3] [--render_frames F]
// Before the run it creates an actor "bench-<pid>-<time>" from --target (else from the source)
// and deletes it afterwards. Calls: retarget = Retarget onto that actor (always the decoder
// method: --method does not apply, so figures stay comparable); render = RenderView of
// that retarget cut to its first --render_frames frames (every frame read); actor = GetActor or
// ListActors (alternating).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/command_support.h"
#include "client/commands.h"

namespace transmomo::client {
namespace {

using Clock = std::chrono::steady_clock;

enum Method { kRetarget, kRender, kGetActor, kListActors, kMethods };
constexpr const char* kMethodNames[kMethods] = {"Retarget", "RenderView", "GetActor", "ListActors"};

struct Sample {
  Method method;
  grpc::StatusCode code;
  double ms;
};

struct Mix {
  int retarget = 6, render = 1, actor = 3;
};

absl::StatusOr<Mix> ParseMix(const std::string& text) {
  Mix m{0, 0, 0};
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipEmpty())) {
    std::pair<std::string, std::string> kv = absl::StrSplit(part, absl::MaxSplits('=', 1));
    int w = 0;
    if (!absl::SimpleAtoi(kv.second, &w) || w < 0 || w > 1000) {
      return absl::InvalidArgumentError(
          absl::StrCat("--mix: \"", part, "\" must be NAME=WEIGHT with a weight in [0, 1000]"));
    }
    if (kv.first == "retarget") {
      m.retarget = w;
    } else if (kv.first == "render") {
      m.render = w;
    } else if (kv.first == "actor") {
      m.actor = w;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat("--mix: unknown call \"", kv.first, "\" (retarget, render, actor)"));
    }
  }
  if (m.retarget + m.render + m.actor == 0) {
    return absl::InvalidArgumentError("--mix: every weight is 0");
  }
  return m;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

nlohmann::json Summary(const std::vector<Sample>& samples, double seconds) {
  std::vector<double> ms;
  std::map<std::string, int64_t> errors;
  int64_t ok = 0;
  for (const Sample& s : samples) {
    ms.push_back(s.ms);
    if (s.code == grpc::StatusCode::OK) {
      ++ok;
    } else {
      ++errors[absl::StatusCodeToString(static_cast<absl::StatusCode>(s.code))];
    }
  }
  nlohmann::json j;
  j["calls"] = samples.size();
  j["ok"] = ok;
  j["errors"] = errors;
  j["latency_ms"] = {{"p50", Percentile(ms, 0.5)},
                     {"p90", Percentile(ms, 0.9)},
                     {"p99", Percentile(ms, 0.99)},
                     {"max", ms.empty() ? 0 : *std::max_element(ms.begin(), ms.end())}};
  j["throughput_per_s"] = seconds > 0 ? samples.size() / seconds : 0;
  return j;
}

class Caller {
 public:
  Caller(const CliOptions& o, const std::shared_ptr<grpc::Channel>& channel,
         const v1::RetargetRequest& retarget, const v1::RenderViewRequest& render, const Mix& mix,
         int index)
      : o_(o),
        retarget_(retarget),
        render_(render),
        mix_(mix),
        rng_(1000 + index),
        stub_(v1::Retargeter::NewStub(channel)) {}

  // One call of the mix; returns its sample.
  Sample CallOnce() {
    const int total = mix_.retarget + mix_.render + mix_.actor;
    const int pick = std::uniform_int_distribution<int>(0, total - 1)(rng_);
    const auto start = Clock::now();
    grpc::ClientContext ctx;
    grpc::Status status;
    Method method;
    if (pick < mix_.retarget) {
      method = kRetarget;
      SetDeadline(o_, &ctx);
      v1::RetargetResponse resp;
      status = stub_->Retarget(&ctx, retarget_, &resp);
    } else if (pick < mix_.retarget + mix_.render) {
      method = kRender;
      SetDeadline(RenderDeadlineMs(o_, o_.render_frames), &ctx);
      auto reader = stub_->RenderView(&ctx, render_);
      v1::RenderViewResponse msg;
      while (reader->Read(&msg)) {
      }
      status = reader->Finish();
    } else if (actor_turn_++ % 2 == 0) {
      method = kGetActor;
      SetDeadline(o_, &ctx);
      v1::GetActorRequest req;
      req.set_actor_id(retarget_.actor_id());
      v1::GetActorResponse resp;
      status = stub_->GetActor(&ctx, req, &resp);
    } else {
      method = kListActors;
      SetDeadline(o_, &ctx);
      v1::ListActorsRequest req;
      req.set_page_size(10);
      v1::ListActorsResponse resp;
      status = stub_->ListActors(&ctx, req, &resp);
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (!status.ok() && !o_.quiet) {
      std::lock_guard<std::mutex> lock(log_mu_);
      std::cerr << "bench: " << kMethodNames[method] << ": "
                << absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code()))
                << ": " << status.error_message() << "\n";
    }
    return {method, status.error_code(), ms};
  }

 private:
  static std::mutex log_mu_;
  const CliOptions& o_;
  const v1::RetargetRequest& retarget_;
  const v1::RenderViewRequest& render_;
  Mix mix_;
  std::mt19937 rng_;
  int actor_turn_ = 0;
  std::unique_ptr<v1::Retargeter::Stub> stub_;
};
std::mutex Caller::log_mu_;

}  // namespace

int RunBench(const CliOptions& o, const std::vector<std::string>& args) {
  if (args.size() != 1) {
    return Usage(
        "transmomo bench SOURCE_CLIP [--target CLIP] [--callers N] [--seconds S | --calls N] "
        "[--mix retarget=6,render=1,actor=3] [--render_frames F]");
  }
  if (o.callers < 1 || o.callers > 256) return Usage("--callers must lie in [1, 256]");
  if ((o.seconds > 0) == (o.calls > 0)) return Usage("give one of --seconds S and --calls N");
  if (o.render_frames < 1) return Usage("--render_frames must be >= 1");
  auto mix = ParseMix(o.mix);
  if (!mix.ok()) return Fail(mix.status());

  // The actor every caller retargets onto.
  auto target = LoadSequence(o, o.target.empty() ? args[0] : o.target);
  if (!target.ok()) return Fail(target.status());
  const std::string actor = absl::StrCat("bench-", getpid(), "-",
                                         std::chrono::duration_cast<std::chrono::milliseconds>(
                                             std::chrono::system_clock::now().time_since_epoch())
                                             .count());
  auto channel = Channel(o);
  if (!channel.ok()) return Fail(channel.status());
  auto stub = v1::Retargeter::NewStub(*channel);
  {
    v1::CreateActorRequest req;
    req.set_actor_id(actor);
    *req.mutable_sequence() = *target;
    grpc::ClientContext ctx;
    SetDeadline(o, &ctx);
    v1::CreateActorResponse resp;
    if (auto s = stub->CreateActor(&ctx, req, &resp); !s.ok()) return Fail(s);
  }
  CliOptions with_actor = o;
  with_actor.target.clear();
  with_actor.actor = actor;
  with_actor.method = "decoder";  // the bench measures the decoder method whatever --method says
  auto retarget = BuildRetarget(with_actor, args[0]);
  if (!retarget.ok()) return Fail(retarget.status());
  v1::RenderViewRequest render;
  *render.mutable_retarget() = *retarget;
  {  // the render's source cut to --render_frames
    v1::KeypointSequence* src = render.mutable_retarget()->mutable_source();
    const int frames = std::min(src->frames(), o.render_frames);
    src->mutable_data()->Truncate(frames * src->joints() * 3);
    src->set_frames(frames);
  }

  std::vector<std::shared_ptr<grpc::Channel>> channels;  // one per caller
  for (int i = 0; i < o.callers; ++i) {
    auto c = Channel(o);
    if (!c.ok()) return Fail(c.status());
    channels.push_back(*std::move(c));
  }
  std::vector<std::vector<Sample>> per_caller(o.callers);
  std::atomic<int64_t> issued{0};
  const auto start = Clock::now();
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(o.seconds * 1000));
  std::vector<std::thread> threads;
  for (int i = 0; i < o.callers; ++i) {
    threads.emplace_back([&, i] {
      Caller caller(o, channels[i], *retarget, render, *mix, i);
      while (true) {
        if (o.calls > 0 ? issued.fetch_add(1) >= o.calls : Clock::now() >= end) break;
        per_caller[i].push_back(caller.CallOnce());
      }
    });
  }
  for (std::thread& t : threads) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  {
    v1::DeleteActorRequest req;
    req.set_actor_id(actor);
    grpc::ClientContext ctx;
    SetDeadline(o, &ctx);
    v1::DeleteActorResponse resp;
    if (auto s = stub->DeleteActor(&ctx, req, &resp); !s.ok() && !o.quiet) {
      std::cerr << "bench: could not delete the actor " << actor << ": " << s.error_message()
                << "\n";
    }
  }

  std::vector<Sample> all;
  for (const auto& v : per_caller) all.insert(all.end(), v.begin(), v.end());
  nlohmann::json j = Summary(all, seconds);
  j["server"] = o.server;
  j["callers"] = o.callers;
  j["seconds"] = seconds;
  nlohmann::json by_method = nlohmann::json::object();
  for (int m = 0; m < kMethods; ++m) {
    std::vector<Sample> mine;
    for (const Sample& s : all) {
      if (s.method == m) mine.push_back(s);
    }
    if (!mine.empty()) by_method[kMethodNames[m]] = Summary(mine, seconds);
  }
  j["by_method"] = by_method;
  std::cout << j.dump(o.json ? -1 : 2) << "\n";
  return j["ok"].get<int64_t>() == static_cast<int64_t>(all.size()) ? 0 : 1;
}

}  // namespace transmomo::client
