// `transmomo bench`: a load generator against a running service (or several replicas), for
// soak and scale-out tests. N closed-loop callers, each on its own channel, issue a weighted mix of
// calls for a fixed time or call count; the result is JSON on stdout: calls, errors by status
// code, latency percentiles and throughput, overall and per method; on stderr one line per
// method and failing status code (its count and its first message), never one per call. Exit
// code 0 when every call succeeded, 1 otherwise (so a CI step fails on any error).
//
//   transmomo bench SOURCE_CLIP [--target CLIP] [--callers N] [--seconds S | --calls N]
//                   [--mix retarget=6,render=1,actor=3] [--render_frames F]
// Before the run it creates an actor "bench-<pid>-<time>" from --target (else from the source)
// and deletes it afterwards. Calls: retarget = Retarget onto that actor (always the decoder
// method: --method does not apply, so figures stay comparable); render = RenderView of
// that retarget cut to its first --render_frames frames (every frame read); actor = GetActor or
// ListActors (alternating). A caller whose call was refused with a retry-after
// (transmomo-retry-after-ms, docs/api.md) waits that long, at most 1 s, before its next call.
#include <grpcpp/alarm.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"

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

nlohmann::json Percentiles(const std::vector<double>& ms) {
  return {{"p50", Percentile(ms, 0.5)},
          {"p90", Percentile(ms, 0.9)},
          {"p99", Percentile(ms, 0.99)},
          {"max", ms.empty() ? 0 : *std::max_element(ms.begin(), ms.end())}};
}

nlohmann::json Summary(const std::vector<Sample>& samples, double seconds) {
  std::vector<double> ms, ok_ms;
  std::map<std::string, int64_t> errors;
  int64_t ok = 0;
  for (const Sample& s : samples) {
    ms.push_back(s.ms);
    if (s.code == grpc::StatusCode::OK) {
      ++ok;
      ok_ms.push_back(s.ms);
    } else {
      ++errors[absl::StatusCodeToString(static_cast<absl::StatusCode>(s.code))];
    }
  }
  nlohmann::json j;
  j["calls"] = samples.size();
  j["ok"] = ok;
  j["errors"] = errors;
  j["latency_ms"] = Percentiles(ms);        // every call
  j["ok_latency_ms"] = Percentiles(ok_ms);  // the calls served
  j["throughput_per_s"] = seconds > 0 ? samples.size() / seconds : 0;
  j["goodput_per_s"] = seconds > 0 ? ok / seconds : 0;
  return j;
}

// One closed-loop caller on gRPC's callback API: it issues a call of the mix, and when that
// call completes it records the sample and issues the next, until the run ends. The callers
// need no threads of their own (gRPC's callback threads run the completions), so the load
// generator takes less of the CPU it shares with a server on the same machine than one
// blocking thread per caller did (docs/performance.md). A caller's samples are touched only by
// its own completions, which never overlap.
class Caller {
 public:
  // `keep_going` says whether to issue another call; `done` is told once the last completed.
  Caller(const BenchCommand& o, RetargeterClient client, const v1::RetargetRequest& retarget,
         const v1::RenderViewRequest& render, const Mix& mix, int index,
         std::function<bool()> keep_going, std::function<void()> done)
      : o_(o),
        retarget_(retarget),
        render_(render),
        mix_(mix),
        rng_(1000 + index),
        client_(std::move(client)),
        keep_going_(std::move(keep_going)),
        done_(std::move(done)) {
    get_actor_.set_actor_id(retarget_.actor_id());
    list_actors_.set_page_size(10);
  }

  // Issues the first call (or reports done at once if there is none to make).
  void Start() { Next(); }
  const std::vector<Sample>& samples() const { return samples_; }
  // The first message of each (method, status code) that failed.
  const std::map<std::pair<int, grpc::StatusCode>, std::string>& first_errors() const {
    return first_errors_;
  }

 private:
  // The state of one call in flight.
  struct Pending {
    Method method = kRetarget;
    Clock::time_point start;
    grpc::ClientContext ctx;
    v1::RetargetResponse retarget;
    v1::GetActorResponse get_actor;
    v1::ListActorsResponse list_actors;
  };

  // Reads every frame of a RenderView stream, then completes like a unary call.
  class RenderReader final : public grpc::ClientReadReactor<v1::RenderViewResponse> {
   public:
    RenderReader(Caller* caller, std::unique_ptr<Pending> call)
        : caller_(caller), call_(std::move(call)) {
      caller_->client_.stub()->async()->RenderView(&call_->ctx, &caller_->render_, this);
      StartRead(&frame_);
      StartCall();
    }
    void OnReadDone(bool ok) override {
      if (ok) StartRead(&frame_);
    }
    void OnDone(const grpc::Status& status) override {
      caller_->Completed(std::move(call_), status);
      delete this;
    }

   private:
    Caller* caller_;
    std::unique_ptr<Pending> call_;
    v1::RenderViewResponse frame_;
  };

  void Next() {
    if (!keep_going_()) {
      done_();
      return;
    }
    auto call = std::make_unique<Pending>();
    const int total = mix_.retarget + mix_.render + mix_.actor;
    const int pick = std::uniform_int_distribution<int>(0, total - 1)(rng_);
    if (pick < mix_.retarget) {
      call->method = kRetarget;
    } else if (pick < mix_.retarget + mix_.render) {
      call->method = kRender;
    } else {
      call->method = actor_turn_++ % 2 == 0 ? kGetActor : kListActors;
    }
    client_.PrepareContext(
        &call->ctx,
        call->method == kRender
            ? absl::Milliseconds(RenderDeadlineMs(
                  o_.connection.deadline, o_.bench.render_deadline_ms, o_.bench.render_frames))
            : absl::ZeroDuration());
    call->start = Clock::now();
    Pending* p = call.release();  // owned by the completion from here on
    auto complete = [this, p](grpc::Status status) {
      Completed(std::unique_ptr<Pending>(p), status);
    };
    switch (p->method) {
      case kRetarget:
        client_.stub()->async()->Retarget(&p->ctx, &retarget_, &p->retarget, std::move(complete));
        break;
      case kRender:
        new RenderReader(this, std::unique_ptr<Pending>(p));  // deletes itself when done
        break;
      case kGetActor:
        client_.stub()->async()->GetActor(&p->ctx, &get_actor_, &p->get_actor, std::move(complete));
        break;
      default:
        client_.stub()->async()->ListActors(&p->ctx, &list_actors_, &p->list_actors,
                                            std::move(complete));
        break;
    }
  }

  void Completed(std::unique_ptr<Pending> call, const grpc::Status& status) {
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - call->start).count();
    int64_t retry_after_ms = 0;
    if (!status.ok()) {
      first_errors_.emplace(std::pair{static_cast<int>(call->method), status.error_code()},
                            status.error_message());
      retry_after_ms = RetryAfterMs(call->ctx);
    }
    samples_.push_back({call->method, status.error_code(), ms});
    call.reset();
    if (retry_after_ms <= 0) {
      Next();
      return;
    }
    // A refusal said when to come back: the next call waits that long (at most kMaxRetryAfter),
    // as a client that heeds the server does, on an alarm rather than a blocked thread.
    backoff_ = std::make_unique<grpc::Alarm>();
    backoff_->Set(std::chrono::system_clock::now() +
                      std::min<std::chrono::milliseconds>(std::chrono::milliseconds(retry_after_ms),
                                                          kMaxRetryAfter),
                  [this](bool) { Next(); });
  }

  // The server's transmomo-retry-after-ms trailer of a finished call, or 0.
  static int64_t RetryAfterMs(const grpc::ClientContext& ctx) {
    const auto& trailers = ctx.GetServerTrailingMetadata();
    const auto it = trailers.find("transmomo-retry-after-ms");
    int64_t ms = 0;
    if (it == trailers.end() ||
        !absl::SimpleAtoi(absl::string_view(it->second.data(), it->second.size()), &ms)) {
      return 0;
    }
    return ms;
  }

  static constexpr std::chrono::milliseconds kMaxRetryAfter{1000};

  const BenchCommand& o_;
  const v1::RetargetRequest& retarget_;
  const v1::RenderViewRequest& render_;
  v1::GetActorRequest get_actor_;
  v1::ListActorsRequest list_actors_;
  Mix mix_;
  std::mt19937 rng_;
  int actor_turn_ = 0;
  RetargeterClient client_;
  std::function<bool()> keep_going_;
  std::function<void()> done_;
  std::unique_ptr<grpc::Alarm> backoff_;  // the wait before the next call after a refusal
  std::vector<Sample> samples_;
  std::map<std::pair<int, grpc::StatusCode>, std::string> first_errors_;
};

}  // namespace

namespace {

// The requests every caller sends: a retarget of the source onto `actor` (the decoder method,
// whatever --method says) and its render cut to --render_frames.
absl::Status BenchRequests(const BenchCommand& o, const std::string& source,
                           const std::string& actor, v1::RetargetRequest* retarget,
                           v1::RenderViewRequest* render) {
  RetargetOptions with_actor = o.retarget;
  with_actor.target.clear();
  with_actor.actor = actor;
  with_actor.method = "decoder";
  auto request = BuildRetarget(with_actor, source);
  if (!request.ok()) return request.status();
  *retarget = *std::move(request);
  *render->mutable_retarget() = *retarget;
  v1::KeypointSequence* src = render->mutable_retarget()->mutable_source();
  const int frames = std::min(src->frames(), o.bench.render_frames);
  src->mutable_data()->Truncate(frames * src->joints() * 3);
  src->set_frames(frames);
  return absl::OkStatus();
}

// Runs --callers callers (one channel each) until --seconds pass or --calls are issued; their
// samples and first errors per (method, code) in *all and *first_errors. The seconds it took.
absl::StatusOr<double> RunCallers(
    const BenchCommand& o, const v1::RetargetRequest& retarget, const v1::RenderViewRequest& render,
    const Mix& mix, std::vector<Sample>* all,
    std::map<std::pair<int, grpc::StatusCode>, std::string>* first_errors) {
  std::vector<RetargeterClient> clients;
  for (int i = 0; i < o.bench.callers; ++i) {
    auto c = RetargeterClient::Connect(o.connection);
    if (!c.ok()) return c.status();
    clients.push_back(*std::move(c));
  }
  std::atomic<int64_t> issued{0};
  absl::Mutex mu;
  int running = o.bench.callers;
  const auto start = Clock::now();
  const auto end = start + std::chrono::milliseconds(static_cast<int64_t>(o.bench.seconds * 1000));
  auto keep_going = [&] {
    return o.bench.calls > 0 ? issued.fetch_add(1) < o.bench.calls : Clock::now() < end;
  };
  auto done = [&] {
    absl::MutexLock lock(&mu);
    --running;
  };
  std::vector<std::unique_ptr<Caller>> callers;
  for (int i = 0; i < o.bench.callers; ++i) {
    callers.push_back(
        std::make_unique<Caller>(o, clients[i], retarget, render, mix, i, keep_going, done));
  }
  for (auto& caller : callers) caller->Start();
  {
    absl::MutexLock lock(&mu);
    mu.Await(absl::Condition(
        +[](int* n) { return *n == 0; }, &running));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  for (const auto& c : callers) {
    all->insert(all->end(), c->samples().begin(), c->samples().end());
    first_errors->insert(c->first_errors().begin(), c->first_errors().end());
  }
  return seconds;
}

// One line per method and status code on stderr, never one per call.
void ReportErrors(const std::vector<Sample>& all,
                  const std::map<std::pair<int, grpc::StatusCode>, std::string>& first_errors) {
  for (const auto& [key, message] : first_errors) {
    int64_t failed = 0, calls = 0;
    for (const Sample& s : all) {
      if (s.method != key.first) continue;
      ++calls;
      if (s.code == key.second) ++failed;
    }
    std::cerr << "bench: " << kMethodNames[key.first] << " "
              << absl::StatusCodeToString(static_cast<absl::StatusCode>(key.second)) << ": "
              << failed << " of " << calls << " calls, first: " << message << "\n";
  }
}

// The bench's JSON: the summary of every call and of each method's.
nlohmann::json BenchJson(const BenchCommand& o, const std::vector<Sample>& all, double seconds) {
  nlohmann::json j = Summary(all, seconds);
  j["server"] = o.connection.server;
  j["callers"] = o.bench.callers;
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
  return j;
}

}  // namespace

int RunBench(const BenchCommand& o, const std::vector<std::string>& args) {
  const BenchOptions& b = o.bench;
  if (args.size() != 1) {
    return Usage(
        "transmomo bench SOURCE_CLIP [--target CLIP | --actor ID] [--callers N] [--seconds S | "
        "--calls N] "
        "[--mix retarget=6,render=1,actor=3] [--render_frames F]");
  }
  if (b.callers < 1 || b.callers > 1024) return Usage("--callers must lie in [1, 1024]");
  if ((b.seconds > 0) == (b.calls > 0)) return Usage("give one of --seconds S and --calls N");
  if (b.render_frames < 1) return Usage("--render_frames must be >= 1");
  auto mix = ParseMix(b.mix);
  if (!mix.ok()) return Fail(mix.status());

  if (!o.retarget.actor.empty() && !o.retarget.target.empty()) {
    return Usage("give at most one of --actor ID and --target CLIP");
  }
  auto client = RetargeterClient::Connect(o.connection);
  if (!client.ok()) return Fail(client.status());
  // The actor every caller retargets onto: --actor, else a throw-away one made from --target (or
  // the source).
  const bool own_actor = o.retarget.actor.empty();
  const std::string actor =
      own_actor ? absl::StrCat("bench-", getpid(), "-",
                               std::chrono::duration_cast<std::chrono::milliseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count())
                : o.retarget.actor;
  if (own_actor) {
    auto target =
        LoadSequence(o.retarget.input, o.retarget.target.empty() ? args[0] : o.retarget.target);
    if (!target.ok()) return Fail(target.status());
    v1::CreateActorRequest req;
    req.set_actor_id(actor);
    *req.mutable_sequence() = *target;
    if (auto resp = client->CreateActor(req); !resp.ok()) return Fail(resp.status());
  }
  v1::RetargetRequest retarget;
  v1::RenderViewRequest render;
  if (auto s = BenchRequests(o, args[0], actor, &retarget, &render); !s.ok()) return Fail(s);
  std::vector<Sample> all;
  std::map<std::pair<int, grpc::StatusCode>, std::string> first_errors;
  auto seconds = RunCallers(o, retarget, render, *mix, &all, &first_errors);
  if (!seconds.ok()) return Fail(seconds.status());
  if (own_actor) {
    if (auto resp = client->DeleteActor(actor); !resp.ok() && !b.quiet) {
      std::cerr << "bench: could not delete the actor " << actor << ": " << resp.status().message()
                << "\n";
    }
  }
  if (!b.quiet) ReportErrors(all, first_errors);
  const nlohmann::json j = BenchJson(o, all, *seconds);
  std::cout << j.dump(b.json ? -1 : 2) << "\n";
  return j["ok"].get<int64_t>() == static_cast<int64_t>(all.size()) ? 0 : 1;
}

}  // namespace transmomo::client
