// A throw-away redis-server for tests: a child process on a free port of 127.0.0.1, with no
// persistence and its files in a temp folder, killed at the end; plus direct hiredis commands
// for damaging data behind a store's back. Tests skip when no redis-server is installed.
#ifndef TRANSMOMO_TESTS_SERVER_REDIS_TEST_SERVER_H_
#define TRANSMOMO_TESTS_SERVER_REDIS_TEST_SERVER_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo::testing {

class RedisTestServer {
 public:
  // /usr/bin/redis-server if executable, else the first redis-server on PATH; "" if none.
  static std::string FindBinary();
  // Starts one on a free port and waits until it answers PING.
  static absl::StatusOr<std::unique_ptr<RedisTestServer>> Start();

  ~RedisTestServer();  // kills it
  RedisTestServer(const RedisTestServer&) = delete;
  RedisTestServer& operator=(const RedisTestServer&) = delete;

  int port() const { return port_; }
  // SIGKILL, and waits for the process to end; the port is closed afterwards.
  void Kill();
  // A fresh (empty) server on the same port, waiting until it answers PING.
  absl::Status Restart();
  // SIGSTOP / SIGCONT: a server that accepts connections but never answers.
  void Pause();
  void Resume();

  // One command over a fresh connection. Each reply element as text (a single element for a
  // scalar reply; integers in decimal; nil as "(nil)"); an error reply is INTERNAL.
  absl::StatusOr<std::vector<std::string>> Command(const std::vector<std::string>& args) const;

 private:
  RedisTestServer(std::string binary, std::string dir) : binary_(binary), dir_(dir) {}
  absl::Status Launch(int port);

  const std::string binary_;
  const std::string dir_;  // --dir and the log file
  int port_ = 0;
  pid_t pid_ = -1;
  bool paused_ = false;
};

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_REDIS_TEST_SERVER_H_
