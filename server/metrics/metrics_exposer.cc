// GET /metrics over HTTP, served by libmicrohttpd; see metrics_exposer.h.
#include "server/metrics/metrics_exposer.h"

#include <arpa/inet.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace transmomo::server {
namespace {

constexpr unsigned kConnectionTimeoutSeconds = 5;  // idle time before a connection is closed
constexpr unsigned kConnectionLimit = 64;          // connections served at once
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

// Queues a response of `body` with `status`; HEAD gets the headers only (libmicrohttpd drops
// the body of a HEAD answer itself).
MHD_Result Reply(MHD_Connection* connection, unsigned status, const char* content_type,
                 const std::string& body, const char* allow = nullptr) {
  MHD_Response* response = MHD_create_response_from_buffer(
      body.size(), const_cast<char*>(body.data()), MHD_RESPMEM_MUST_COPY);
  if (response == nullptr) return MHD_NO;
  MHD_add_response_header(response, MHD_HTTP_HEADER_CONTENT_TYPE, content_type);
  MHD_add_response_header(response, MHD_HTTP_HEADER_CONNECTION, "close");
  if (allow != nullptr) MHD_add_response_header(response, MHD_HTTP_HEADER_ALLOW, allow);
  const MHD_Result queued = MHD_queue_response(connection, status, response);
  MHD_destroy_response(response);
  return queued;
}

// libmicrohttpd's access handler: called once the request head is in (GET and HEAD carry no
// body, so the first call answers).
MHD_Result Handle(void* metrics, MHD_Connection* connection, const char* url, const char* method,
                  const char* version, const char* upload_data, size_t* upload_data_size,
                  void** request_state) {
  const absl::string_view m(method);
  if (m != MHD_HTTP_METHOD_GET && m != MHD_HTTP_METHOD_HEAD) {
    return Reply(connection, MHD_HTTP_METHOD_NOT_ALLOWED, "text/plain", "only GET /metrics\n",
                 "GET, HEAD");
  }
  if (absl::string_view(url) != "/metrics") {  // libmicrohttpd strips the query string
    return Reply(connection, MHD_HTTP_NOT_FOUND, "text/plain", "not found: GET /metrics\n");
  }
  return Reply(connection, MHD_HTTP_OK, kContentType,
               static_cast<const ServerMetrics*>(metrics)->TextExposition());
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsExposer>> MetricsExposer::Start(
    const std::string& listen, const ServerMetrics& metrics) {
  sockaddr_storage addr;
  socklen_t addr_len = 0;
  if (auto s = ParseListen(listen, &addr, &addr_len); !s.ok()) return s;
  // The socket is bound here, so that a bad or busy address is a clear error with its errno;
  // libmicrohttpd serves it and closes it when stopped.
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
  std::unique_ptr<MetricsExposer> out(new MetricsExposer(&metrics, port));
  // One internal thread polls every connection (a scrape is a few KB of text). Its stack is
  // the process default, so it starts beside LibTorch's static TLS.
  out->daemon_ = MHD_start_daemon(MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL |
                                      (bound.ss_family == AF_INET6 ? MHD_USE_IPv6 : 0),
                                  0, nullptr, nullptr, &Handle,
                                  const_cast<ServerMetrics*>(&metrics), MHD_OPTION_LISTEN_SOCKET,
                                  fd, MHD_OPTION_CONNECTION_TIMEOUT, kConnectionTimeoutSeconds,
                                  MHD_OPTION_CONNECTION_LIMIT, kConnectionLimit, MHD_OPTION_END);
  if (out->daemon_ == nullptr) {
    close(fd);
    return absl::UnavailableError(
        absl::StrCat("cannot serve metrics on ", listen, ": libmicrohttpd did not start"));
  }
  return out;
}

MetricsExposer::MetricsExposer(const ServerMetrics* metrics, int port)
    : metrics_(metrics), port_(port) {}

MetricsExposer::~MetricsExposer() {
  if (daemon_ != nullptr) MHD_stop_daemon(daemon_);  // closes the connections and the socket
}

}  // namespace transmomo::server
