// A throw-away redis-server child process for tests; see redis_test_server.h.
#include "tests/server/redis_test_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <hiredis/hiredis.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "tests/server/test_model.h"

namespace transmomo::testing {
namespace {

// A port that was free a moment ago (bound to port 0, then released).
absl::StatusOr<int> FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return absl::InternalError("socket() failed");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  close(fd);
  if (!ok) return absl::InternalError("cannot bind a socket to 127.0.0.1:0");
  return ntohs(addr.sin_port);
}

redisContext* Connect(int port, int timeout_ms) {
  const timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  redisContext* c = redisConnectWithTimeout("127.0.0.1", port, tv);
  if (c == nullptr) return nullptr;
  if (c->err != 0 || redisSetTimeout(c, tv) != REDIS_OK) {
    redisFree(c);
    return nullptr;
  }
  return c;
}

bool Pings(int port) {
  redisContext* c = Connect(port, 200);
  if (c == nullptr) return false;
  auto* reply = static_cast<redisReply*>(redisCommand(c, "PING"));
  const bool pong = reply != nullptr && reply->type == REDIS_REPLY_STATUS &&
                    std::string(reply->str, reply->len) == "PONG";
  if (reply != nullptr) freeReplyObject(reply);
  redisFree(c);
  return pong;
}

void Render(const redisReply& r, std::vector<std::string>* out) {
  switch (r.type) {
    case REDIS_REPLY_ARRAY:
      for (size_t i = 0; i < r.elements; ++i) Render(*r.element[i], out);
      break;
    case REDIS_REPLY_INTEGER:
      out->push_back(absl::StrCat(r.integer));
      break;
    case REDIS_REPLY_NIL:
      out->push_back("(nil)");
      break;
    default:
      out->push_back(std::string(r.str, r.len));
  }
}

}  // namespace

std::string RedisTestServer::FindBinary() {
  if (access("/usr/bin/redis-server", X_OK) == 0) return "/usr/bin/redis-server";
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  for (absl::string_view dir : absl::StrSplit(path, ':', absl::SkipEmpty())) {
    std::string candidate = absl::StrCat(dir, "/redis-server");
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

absl::StatusOr<std::unique_ptr<RedisTestServer>> RedisTestServer::Start() {
  std::string binary = FindBinary();
  if (binary.empty()) return absl::FailedPreconditionError("redis-server is not installed");
  std::unique_ptr<RedisTestServer> server(new RedisTestServer(binary, MakeTempDir("redis")));
  absl::Status last;
  for (int attempt = 0; attempt < 5; ++attempt) {  // another process may take the free port
    auto port = FreePort();
    if (!port.ok()) return port.status();
    last = server->Launch(*port);
    if (last.ok()) return server;
  }
  return last;
}

absl::Status RedisTestServer::Launch(int port) {
  const std::string port_text = absl::StrCat(port);
  const std::string log = absl::StrCat(dir_, "/redis-", port, ".log");
  std::vector<std::string> args = {
      binary_,        "--port", port_text,     "--bind", "127.0.0.1", "--save", "",
      "--appendonly", "no",     "--daemonize", "no",     "--dir",     dir_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return absl::InternalError("fork() failed");
  if (pid == 0) {                      // only async-signal-safe calls until exec
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive a crashed test binary
    if (getppid() != parent) _exit(126);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  pid_ = pid;
  port_ = port;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid_ = -1;
      return absl::UnavailableError(
          absl::StrCat("redis-server on port ", port, " exited (status ", status, "); see ", log));
    }
    if (Pings(port)) return absl::OkStatus();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Kill();
  return absl::DeadlineExceededError(
      absl::StrCat("redis-server on port ", port, " did not answer PING within 10 s; see ", log));
}

RedisTestServer::~RedisTestServer() { Kill(); }

void RedisTestServer::Kill() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
  paused_ = false;
}

absl::Status RedisTestServer::Restart() {
  Kill();
  absl::Status s;
  for (int attempt = 0; attempt < 20; ++attempt) {
    s = Launch(port_);
    if (s.ok()) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return s;
}

void RedisTestServer::Pause() {
  if (pid_ > 0 && kill(pid_, SIGSTOP) == 0) paused_ = true;
}

void RedisTestServer::Resume() {
  if (pid_ > 0 && paused_ && kill(pid_, SIGCONT) == 0) paused_ = false;
}

absl::StatusOr<std::vector<std::string>> RedisTestServer::Command(
    const std::vector<std::string>& args) const {
  redisContext* c = Connect(port_, 2000);
  if (c == nullptr) return absl::UnavailableError(absl::StrCat("cannot connect to port ", port_));
  std::vector<const char*> argv;
  std::vector<size_t> lens;
  for (const auto& a : args) {
    argv.push_back(a.data());
    lens.push_back(a.size());
  }
  auto* reply = static_cast<redisReply*>(
      redisCommandArgv(c, static_cast<int>(args.size()), argv.data(), lens.data()));
  absl::StatusOr<std::vector<std::string>> out;
  if (reply == nullptr) {
    out = absl::UnavailableError(absl::StrCat("no reply: ", c->errstr));
  } else if (reply->type == REDIS_REPLY_ERROR) {
    out = absl::InternalError(std::string(reply->str, reply->len));
  } else {
    std::vector<std::string> text;
    Render(*reply, &text);
    out = std::move(text);
  }
  if (reply != nullptr) freeReplyObject(reply);
  redisFree(c);
  return out;
}

}  // namespace transmomo::testing
