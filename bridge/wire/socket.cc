#include "bridge/wire/socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace hexsim::wire {
namespace {

// Bytes a TCP end keeps for a peer whose kernel buffer is full before refusing more.
constexpr size_t kMaxPendingBytes = 64 * 1024;

std::string UrlError(const std::string& url, const std::string& why) {
  return "bad link URL '" + url + "': " + why;
}

std::string SysError(const std::string& what, const std::string& url) {
  return what + " for '" + url + "': " + std::strerror(errno);
}

sockaddr_in ToSockaddr(const LinkUrl& url) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(url.port);
  ::inet_pton(AF_INET, url.host.c_str(), &addr.sin_addr);
  return addr;
}

uint16_t BoundPort(int fd) {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  return ntohs(addr.sin_port);
}

void SetNoDelay(int fd) {
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

// Polls `fd` for `events` for up to `timeout_ms`; true if any requested event is set.
// poll(2) retried on EINTR; the number of ready descriptors, or -1 on an error.
int PollRetrying(pollfd* fds, nfds_t count, int timeout_ms) {
  int r;
  do {
    r = ::poll(fds, count, timeout_ms);
  } while (r < 0 && errno == EINTR);
  return r;
}

bool PollFd(int fd, short events, int timeout_ms) {
  if (fd < 0) return false;
  pollfd p{fd, events, 0};
  const int r = PollRetrying(&p, 1, timeout_ms);
  return r > 0 && (p.revents & (events | POLLERR | POLLHUP)) != 0;
}

// A connected TCP socket's byte pump, shared by the listening and connecting ends:
// whole-packet non-blocking sends with a small backlog, reads that notice the peer
// going away.
class TcpPeer {
 public:
  ~TcpPeer() { Close(); }
  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  void Adopt(int fd) {
    Close();
    fd_ = fd;
    SetNoDelay(fd_);
  }

  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    backlog_.clear();
  }

  // Returns false when the connection failed (caller counts the disconnect).
  bool Flush(LinkStats* stats) {
    while (!backlog_.empty()) {
      const ssize_t n = ::send(fd_, backlog_.data(), backlog_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        stats->bytes_sent += static_cast<uint64_t>(n);
        backlog_.erase(backlog_.begin(), backlog_.begin() + n);
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;
      return false;
    }
    return true;
  }

  // Send result: queued (true), refused (false, *failed_connection tells why).
  bool Send(const uint8_t* data, size_t size, LinkStats* stats, bool* failed_connection) {
    *failed_connection = false;
    if (!Flush(stats)) {
      *failed_connection = true;
      return false;
    }
    if (!backlog_.empty()) {
      if (backlog_.size() + size > kMaxPendingBytes) return false;
      backlog_.insert(backlog_.end(), data, data + size);
      return true;
    }
    size_t sent = 0;
    while (sent < size) {
      const ssize_t n = ::send(fd_, data + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent += static_cast<size_t>(n);
        stats->bytes_sent += static_cast<uint64_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      *failed_connection = true;
      return false;
    }
    if (sent < size) backlog_.insert(backlog_.end(), data + sent, data + size);
    return true;
  }

  // Returns bytes read; sets *lost when the peer closed or the connection failed.
  size_t Receive(uint8_t* buffer, size_t capacity, LinkStats* stats, bool* lost) {
    *lost = false;
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, capacity, MSG_DONTWAIT);
      if (n > 0) {
        stats->bytes_received += static_cast<uint64_t>(n);
        return static_cast<size_t>(n);
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return 0;
      *lost = true;  // 0 = orderly close; other errors = reset
      return 0;
    }
  }

 private:
  int fd_ = -1;
  std::vector<uint8_t> backlog_;
};

// Sends one packet on a connected peer, counting it; a connection that failed is
// closed and counted as lost.
bool SendOnPeer(TcpPeer* peer, const uint8_t* data, size_t size, LinkStats* stats) {
  bool failed = false;
  if (!peer->Send(data, size, stats, &failed)) {
    if (failed) {
      peer->Close();
      ++stats->disconnects;
    }
    ++stats->send_failures;
    return false;
  }
  ++stats->sends;
  return true;
}

// Receives from a connected peer; a peer that closed or failed is closed and counted.
size_t ReceiveOnPeer(TcpPeer* peer, uint8_t* buffer, size_t capacity, LinkStats* stats) {
  bool lost = false;
  const size_t n = peer->Receive(buffer, capacity, stats, &lost);
  if (lost) {
    peer->Close();
    ++stats->disconnects;
  }
  return n;
}

// TCP listening end: one peer at a time, the newest connection wins.
class TcpListenLink final : public PacketLink {
 public:
  explicit TcpListenLink(const LinkUrl& url) : url_(url) {
    const std::string text = url.ToString();
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw SocketError(SysError("cannot create TCP socket", text));
    int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    const sockaddr_in addr = ToSockaddr(url);
    if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
        ::listen(listen_fd_, 4) != 0) {
      const std::string message = SysError("cannot listen", text);
      ::close(listen_fd_);
      throw SocketError(message);
    }
    url_.port = BoundPort(listen_fd_);
  }
  ~TcpListenLink() override { ::close(listen_fd_); }

  void Service(double) override { TryAccept(); }

  bool Send(const uint8_t* data, size_t size) override {
    TryAccept();
    if (!peer_.open()) return Refused();
    return SendOnPeer(&peer_, data, size, &stats_);
  }

  size_t Receive(uint8_t* buffer, size_t capacity) override {
    // A replacing connection ends the old stream: return 0 so the caller sees it.
    if (TryAccept()) return 0;
    if (!peer_.open()) return 0;
    return ReceiveOnPeer(&peer_, buffer, capacity, &stats_);
  }

  bool connected() const override { return peer_.open(); }
  bool is_datagram() const override { return false; }
  std::string local_url() const override { return url_.ToString(); }
  int fd() const override { return peer_.open() ? peer_.fd() : listen_fd_; }
  bool Ready() const override {
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {peer_.open() ? peer_.fd() : -1, POLLIN, 0}};
    return PollRetrying(fds, 2, 0) != 0;  // an error says "look": Service and Receive report it
  }

 private:
  // Accepts one pending connection; true when it replaced an existing peer.
  bool TryAccept() {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return false;
    const bool replaced = peer_.open();
    if (replaced) ++stats_.disconnects;
    peer_.Adopt(fd);
    ++stats_.connects;
    return replaced;
  }
  bool Refused() {
    ++stats_.send_failures;
    return false;
  }

  LinkUrl url_;
  int listen_fd_ = -1;
  TcpPeer peer_;
};

// TCP connecting end: non-blocking connect, retried by Service after a refusal or drop.
class TcpConnectLink final : public PacketLink {
 public:
  TcpConnectLink(const LinkUrl& url, const ConnectParams& params) : url_(url), params_(params) {
    Attempt();
  }

  void Service(double now_s) override {
    if (connecting_) CheckConnect();
    if (peer_.open() || connecting_) return;
    if (!have_attempt_time_ || now_s - last_attempt_s_ >= params_.retry_interval_s) {
      last_attempt_s_ = now_s;
      have_attempt_time_ = true;
      Attempt();
    }
  }

  bool Send(const uint8_t* data, size_t size) override {
    if (connecting_) CheckConnect();
    if (!connected()) return Refused();
    return SendOnPeer(&peer_, data, size, &stats_);
  }

  size_t Receive(uint8_t* buffer, size_t capacity) override {
    if (connecting_) CheckConnect();
    if (!connected()) return 0;
    return ReceiveOnPeer(&peer_, buffer, capacity, &stats_);
  }

  bool connected() const override { return peer_.open() && !connecting_; }
  bool is_datagram() const override { return false; }
  std::string local_url() const override {
    LinkUrl local = url_;
    if (peer_.open()) {
      local.host = "127.0.0.1";
      local.port = BoundPort(peer_.fd());
    }
    return local.ToString();
  }
  int fd() const override { return peer_.fd(); }
  bool Ready() const override {
    if (connecting_ || !peer_.open()) return true;
    return PollFd(peer_.fd(), POLLIN, 0);
  }

 private:
  void Attempt() {
    ++stats_.connect_attempts;
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) throw SocketError(SysError("cannot create TCP socket", url_.ToString()));
    const sockaddr_in addr = ToSockaddr(url_);
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
      peer_.Adopt(fd);
      connecting_ = false;
      ++stats_.connects;
    } else if (errno == EINPROGRESS) {
      peer_.Adopt(fd);
      connecting_ = true;
    } else {
      ::close(fd);  // refused or unreachable: stay disconnected, Service retries
    }
  }

  void CheckConnect() {
    if (!PollFd(peer_.fd(), POLLOUT, 0)) return;
    int error = 0;
    socklen_t len = sizeof error;
    ::getsockopt(peer_.fd(), SOL_SOCKET, SO_ERROR, &error, &len);
    connecting_ = false;
    if (error == 0) {
      ++stats_.connects;
    } else {
      peer_.Close();
    }
  }

  bool Refused() {
    ++stats_.send_failures;
    return false;
  }

  LinkUrl url_;
  ConnectParams params_;
  TcpPeer peer_;
  bool connecting_ = false;
  bool have_attempt_time_ = false;
  double last_attempt_s_ = 0.0;
};

// UDP end: a listener answers the last sender; a client is a connected datagram socket.
class UdpLink final : public PacketLink {
 public:
  UdpLink(const LinkUrl& url, bool listen) : url_(url), listen_(listen) {
    const std::string text = url.ToString();
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw SocketError(SysError("cannot create UDP socket", text));
    const sockaddr_in addr = ToSockaddr(url);
    const int r = listen ? ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr)
                         : ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    if (r != 0) {
      const std::string message = SysError(listen ? "cannot bind" : "cannot connect", text);
      ::close(fd_);
      throw SocketError(message);
    }
    if (listen) url_.port = BoundPort(fd_);
    if (!listen) ++stats_.connects;
  }
  ~UdpLink() override { ::close(fd_); }

  void Service(double) override {}

  bool Send(const uint8_t* data, size_t size) override {
    if (!connected()) return Refused();
    ssize_t n;
    do {
      n = listen_ ? ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&peer_),
                             sizeof peer_)
                  : ::send(fd_, data, size, MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);
    if (n != static_cast<ssize_t>(size)) return Refused();
    stats_.bytes_sent += size;
    ++stats_.sends;
    return true;
  }

  size_t Receive(uint8_t* buffer, size_t capacity) override {
    for (;;) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd_, buffer, capacity, MSG_DONTWAIT,
                                   reinterpret_cast<sockaddr*>(&from), &len);
      if (n >= 0) {
        if (listen_) {
          if (!have_peer_) ++stats_.connects;
          peer_ = from;
          have_peer_ = true;
        }
        stats_.bytes_received += static_cast<uint64_t>(n);
        if (n == 0) continue;  // empty datagram: nothing to deliver
        return static_cast<size_t>(n);
      }
      if (errno == EINTR || errno == ECONNREFUSED) continue;  // ICMP from an absent peer
      return 0;
    }
  }

  bool connected() const override { return !listen_ || have_peer_; }
  bool is_datagram() const override { return true; }
  std::string local_url() const override {
    LinkUrl local = url_;
    if (!listen_) {
      local.host = "127.0.0.1";
      local.port = BoundPort(fd_);
    }
    return local.ToString();
  }
  int fd() const override { return fd_; }
  bool Ready() const override { return PollFd(fd_, POLLIN, 0); }

 private:
  bool Refused() {
    ++stats_.send_failures;
    return false;
  }

  LinkUrl url_;
  bool listen_;
  int fd_ = -1;
  sockaddr_in peer_{};
  bool have_peer_ = false;
};

}  // namespace

std::string LinkUrl::ToString() const {
  return std::string(protocol == LinkProtocol::kTcp ? "tcp://" : "udp://") + host + ":" +
         std::to_string(port);
}

// URL grammar: ("tcp" | "udp") "://" host ":" port, host numeric IPv4 or localhost.
LinkUrl ParseLinkUrl(const std::string& url) {
  LinkUrl parsed;
  const size_t scheme_end = url.find("://");
  if (scheme_end == std::string::npos) {
    throw std::invalid_argument(UrlError(url, "expected tcp://HOST:PORT or udp://HOST:PORT"));
  }
  const std::string scheme = url.substr(0, scheme_end);
  if (scheme == "tcp") {
    parsed.protocol = LinkProtocol::kTcp;
  } else if (scheme == "udp") {
    parsed.protocol = LinkProtocol::kUdp;
  } else {
    throw std::invalid_argument(UrlError(url, "unknown scheme '" + scheme + "' (use tcp or udp)"));
  }
  const std::string rest = url.substr(scheme_end + 3);
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument(UrlError(url, "missing ':PORT'"));
  const std::string host = rest.substr(0, colon);
  const std::string port = rest.substr(colon + 1);
  if (host.empty()) throw std::invalid_argument(UrlError(url, "missing host"));
  parsed.host = host == "localhost" ? "127.0.0.1" : host;
  in_addr probe{};
  if (::inet_pton(AF_INET, parsed.host.c_str(), &probe) != 1) {
    throw std::invalid_argument(UrlError(url, "host '" + host + "' is not an IPv4 address"));
  }
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) {
    throw std::invalid_argument(UrlError(url, "port '" + port + "' is not a number 0-65535"));
  }
  const unsigned long value = std::stoul(port);
  if (value > 65535) {
    throw std::invalid_argument(UrlError(url, "port '" + port + "' is not a number 0-65535"));
  }
  parsed.port = static_cast<uint16_t>(value);
  return parsed;
}

bool PacketLink::WaitReadable(int timeout_ms) {
  return PollFd(fd(), POLLIN, timeout_ms);
}

// Waits in 10 ms slices so that no clock is read; Service sees the waited time.
bool PacketLink::WaitConnected(int timeout_ms, double now_s) {
  constexpr int kSliceMs = 10;
  for (int waited = 0;; waited += kSliceMs) {
    Service(now_s + waited * 1e-3);
    if (connected()) return true;
    if (waited >= timeout_ms) return false;
    ::poll(nullptr, 0, kSliceMs);
  }
}

std::unique_ptr<PacketLink> ListenLink(const std::string& url) {
  const LinkUrl parsed = ParseLinkUrl(url);
  if (parsed.protocol == LinkProtocol::kTcp) return std::make_unique<TcpListenLink>(parsed);
  return std::make_unique<UdpLink>(parsed, true);
}

std::unique_ptr<PacketLink> ConnectLink(const std::string& url, const ConnectParams& params) {
  const LinkUrl parsed = ParseLinkUrl(url);
  if (parsed.port == 0) throw std::invalid_argument(UrlError(url, "port 0 cannot be connected to"));
  if (parsed.protocol == LinkProtocol::kTcp) return std::make_unique<TcpConnectLink>(parsed, params);
  return std::make_unique<UdpLink>(parsed, false);
}

}  // namespace hexsim::wire
