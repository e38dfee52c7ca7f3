// GET /metrics over HTTP; see metrics_exposer.h.
#include "server/metrics/metrics_exposer.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/time/clock.h"

namespace transmomo::server {
namespace {

constexpr absl::Duration kRequestTimeout = absl::Seconds(2);  // to send the request head
constexpr absl::Duration kSendTimeout = absl::Seconds(5);     // to take the answer
constexpr size_t kMaxRequestBytes = 8192;                     // the request head
constexpr char kContentType[] = "text/plain; version=0.0.4; charset=utf-8";

// The socket address of "IPV4:PORT" or "[IPV6]:PORT".
absl::Status ParseListen(const std::string& listen, sockaddr_storage* addr, socklen_t* len) {
  const absl::Status bad = absl::InvalidArgumentError(absl::StrCat(
      "metrics address \"", listen, "\": expected IPV4:PORT or [IPV6]:PORT, e.g. 0.0.0.0:9464"));
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos) return bad;
  const std::string port_text = listen.substr(colon + 1);
  int port = -1;
  if (port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos ||
      !absl::SimpleAtoi(port_text, &port) || port > 65535) {
    return bad;
  }
  const std::string host = listen.substr(0, colon);
  std::memset(addr, 0, sizeof(*addr));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    auto* a6 = reinterpret_cast<sockaddr_in6*>(addr);
    a6->sin6_family = AF_INET6;
    a6->sin6_port = htons(static_cast<uint16_t>(port));
    if (inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), &a6->sin6_addr) != 1) {
      return bad;
    }
    *len = sizeof(sockaddr_in6);
  } else {
    auto* a4 = reinterpret_cast<sockaddr_in*>(addr);
    a4->sin_family = AF_INET;
    a4->sin_port = htons(static_cast<uint16_t>(port));
    if (inet_pton(AF_INET, host.c_str(), &a4->sin_addr) != 1) return bad;  // dotted quad only
    *len = sizeof(sockaddr_in);
  }
  return absl::OkStatus();
}

enum class Wait { kReady, kStop, kTimeout };

// Waits until `fd` has one of `events`, the exposer is stopped (`wake_fd` readable) or
// `deadline` passes.
Wait WaitFor(int fd, short events, int wake_fd, absl::Time deadline) {
  while (true) {
    const absl::Duration left = deadline - absl::Now();
    if (left <= absl::ZeroDuration()) return Wait::kTimeout;
    const int timeout_ms =
        left == absl::InfiniteDuration()
            ? -1
            : static_cast<int>(std::min<int64_t>(absl::ToInt64Milliseconds(left) + 1, 60000));
    pollfd fds[2] = {{fd, events, 0}, {wake_fd, POLLIN, 0}};
    const int n = poll(fds, 2, timeout_ms);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 || fds[1].revents != 0) return Wait::kStop;
    if (fds[0].revents != 0) return Wait::kReady;
  }
}

std::string Response(absl::string_view status, absl::string_view content_type,
                     absl::string_view extra_headers, const std::string& body, bool head) {
  return absl::StrCat("HTTP/1.1 ", status, "\r\nContent-Type: ", content_type,
                      "\r\nContent-Length: ", body.size(), "\r\n", extra_headers,
                      "Connection: close\r\n\r\n", head ? "" : body);
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsExposer>> MetricsExposer::Start(
    const std::string& listen, const ServerMetrics& metrics) {
  sockaddr_storage addr;
  socklen_t addr_len = 0;
  if (auto s = ParseListen(listen, &addr, &addr_len); !s.ok()) return s;
  const int fd = socket(addr.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return absl::UnavailableError(absl::StrCat("metrics: socket: ", strerror(errno)));
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));  // not SO_REUSEPORT: one owner
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), addr_len) != 0 || ::listen(fd, 16) != 0) {
    const int err = errno;
    close(fd);
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on ", listen, ": ", strerror(err)));
  }
  sockaddr_storage bound;
  socklen_t bound_len = sizeof(bound);
  getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_len);
  const int port =
      ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<const sockaddr_in6*>(&bound)->sin6_port
                                        : reinterpret_cast<const sockaddr_in*>(&bound)->sin_port);
  const int wake = eventfd(0, EFD_CLOEXEC);
  if (wake < 0) {
    const int err = errno;
    close(fd);
    return absl::UnavailableError(absl::StrCat("metrics: eventfd: ", strerror(err)));
  }
  std::unique_ptr<MetricsExposer> out(new MetricsExposer(&metrics, fd, wake, port));
  out->thread_ = std::thread([e = out.get()] { e->Serve(); });
  return out;
}

MetricsExposer::MetricsExposer(const ServerMetrics* metrics, int listen_fd, int wake_fd, int port)
    : metrics_(metrics), listen_fd_(listen_fd), wake_fd_(wake_fd), port_(port) {}

MetricsExposer::~MetricsExposer() {
  const uint64_t one = 1;
  (void)!write(wake_fd_, &one, sizeof(one));
  if (thread_.joinable()) thread_.join();
  close(listen_fd_);
  close(wake_fd_);
}

void MetricsExposer::Serve() {
  while (true) {
    if (WaitFor(listen_fd_, POLLIN, wake_fd_, absl::InfiniteFuture()) != Wait::kReady) return;
    const int connection = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (connection < 0) {
      // Out of descriptors and the like: try again a little later rather than spin.
      if (errno != EINTR && errno != EAGAIN && errno != ECONNABORTED) {
        absl::SleepFor(absl::Milliseconds(50));
      }
      continue;
    }
    Answer(connection);
    shutdown(connection, SHUT_WR);
    close(connection);
  }
}

void MetricsExposer::Answer(int connection) {
  // The request head, up to its blank line.
  std::string request;
  const absl::Time read_deadline = absl::Now() + kRequestTimeout;
  while (request.find("\r\n\r\n") == std::string::npos) {
    if (request.size() > kMaxRequestBytes) return;
    if (WaitFor(connection, POLLIN, wake_fd_, read_deadline) != Wait::kReady) return;
    char buf[2048];
    const ssize_t n = recv(connection, buf, sizeof(buf), 0);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
    if (n <= 0) return;  // closed or failed before a whole head
    request.append(buf, static_cast<size_t>(n));
  }

  // "METHOD TARGET HTTP/1.x".
  const std::string line = request.substr(0, request.find("\r\n"));
  const std::vector<absl::string_view> parts = absl::StrSplit(line, ' ');
  std::string response;
  if (parts.size() != 3 || !absl::StartsWith(parts[2], "HTTP/1.")) {
    response = Response("400 Bad Request", "text/plain", "", "bad request\n", false);
  } else if (parts[0] != "GET" && parts[0] != "HEAD") {
    response = Response("405 Method Not Allowed", "text/plain", "Allow: GET, HEAD\r\n",
                        "only GET /metrics\n", false);
  } else if (parts[1].substr(0, parts[1].find('?')) != "/metrics") {
    response = Response("404 Not Found", "text/plain", "", "not found: GET /metrics\n",
                        parts[0] == "HEAD");
  } else {
    response = Response("200 OK", kContentType, "", metrics_->TextExposition(), parts[0] == "HEAD");
  }

  const absl::Time send_deadline = absl::Now() + kSendTimeout;
  size_t sent = 0;
  while (sent < response.size()) {
    const ssize_t n =
        send(connection, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (WaitFor(connection, POLLOUT, wake_fd_, send_deadline) != Wait::kReady) return;
    } else {
      return;  // the client went away
    }
  }
}

}  // namespace transmomo::server
