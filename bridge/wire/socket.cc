#include "bridge/wire/socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include "bridge/wire/check.h"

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

  // Gives up the descriptor without closing it (a newcomer becoming the peer).
  int Release() {
    const int fd = fd_;
    fd_ = -1;
    backlog_.clear();
    return fd;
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

// A token bucket on the caller's clock: `rate` per second up to `burst`.
class RateBucket {
 public:
  void Reset(double rate, double burst, double now_s) {
    rate_ = rate;
    burst_ = burst;
    tokens_ = burst;
    at_s_ = now_s;
  }
  void Advance(double now_s) {
    if (now_s <= at_s_) return;
    tokens_ = std::min(burst_, tokens_ + (now_s - at_s_) * rate_);
    at_s_ = now_s;
  }
  bool Take() {
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_ = 0.0, burst_ = 0.0, tokens_ = 0.0, at_s_ = 0.0;
};

// Connections one TryAccept call takes at most: bounded work per call under a flood.
constexpr int kMaxAcceptsPerCall = 16;

// TCP listening end: one peer at a time. Without HoldNewcomers the newest connection
// wins; with it, newcomers wait until they authenticate (file comment of socket.h).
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
        ::listen(listen_fd_, 16) != 0) {
      const std::string message = SysError("cannot listen", text);
      ::close(listen_fd_);
      throw SocketError(message);
    }
    url_.port = BoundPort(listen_fd_);
  }
  ~TcpListenLink() override { ::close(listen_fd_); }

  void HoldNewcomers(const ListenParams& params) override {
    bool valid = true;
    try {
      Validate(params);
    } catch (const std::invalid_argument&) {
      valid = false;
    }
    HEXSIM_CHECK_MSG(valid, "HoldNewcomers: invalid ListenParams");
    hold_ = true;
    params_ = params;
    accepts_.Reset(params.max_accepts_per_s, params.accept_burst, now_s_);
  }

  void Service(double now_s) override {
    now_s_ = std::max(now_s_, now_s);
    accepts_.Advance(now_s_);
    TryAccept();
    // Newcomers that did not authenticate in time.
    for (size_t i = 0; i < candidates_.size();) {
      if (now_s_ - candidates_[i].since_s > params_.pending_timeout_s) {
        candidates_.erase(candidates_.begin() + static_cast<std::ptrdiff_t>(i));
        ++stats_.newcomers_dropped;
      } else {
        ++i;
      }
    }
  }

  bool Send(const uint8_t* data, size_t size) override {
    TryAccept();
    if (peer_.open()) return SendOnPeer(&peer_, data, size, &stats_);
    // No peer: every newcomer hears it (time-sync requests a Ground Station answers).
    bool any = false;
    for (Candidate& c : candidates_) {
      LinkStats ignored;
      bool failed = false;
      any = c.peer->Send(data, size, &ignored, &failed) || any;
    }
    if (!any) return Refused();
    ++stats_.sends;
    stats_.bytes_sent += size;
    return true;
  }

  size_t Receive(uint8_t* buffer, size_t capacity) override {
    // A replacing connection ends the old stream: return 0 so the caller sees it.
    if (TryAccept()) return 0;
    if (!peer_.open()) return 0;
    return ReceiveOnPeer(&peer_, buffer, capacity, &stats_);
  }

  void Candidates(std::vector<uint64_t>* ids) const override {
    ids->clear();
    for (const Candidate& c : candidates_) ids->push_back(c.id);
  }

  size_t ReceiveCandidate(uint64_t id, uint8_t* buffer, size_t capacity, bool* closed) override {
    *closed = true;
    Candidate* c = Find(id);
    if (c == nullptr) return 0;
    bool lost = false;
    const size_t n = c->peer->Receive(buffer, capacity, &stats_, &lost);
    *closed = lost;
    if (lost) Erase(id);
    return n;
  }

  void PromoteCandidate(uint64_t id) override {
    Candidate* c = Find(id);
    if (c == nullptr) return;
    if (peer_.open()) {
      peer_.Close();
      ++stats_.disconnects;
    }
    peer_.Adopt(c->peer->Release());
    ++stats_.peer_replacements;
    Erase(id);
  }

  void DropCandidate(uint64_t id) override {
    if (Find(id) == nullptr) return;
    Erase(id);
    ++stats_.newcomers_dropped;
  }

  bool connected() const override { return peer_.open() || !candidates_.empty(); }
  bool is_datagram() const override { return false; }
  std::string local_url() const override { return url_.ToString(); }
  int fd() const override { return peer_.open() ? peer_.fd() : listen_fd_; }
  bool Ready() const override {
    // Newcomers are looked at on every call while they are held (their timeouts too).
    if (!candidates_.empty()) return true;
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {peer_.open() ? peer_.fd() : -1, POLLIN, 0}};
    return PollRetrying(fds, 2, 0) != 0;  // an error says "look": Service and Receive report it
  }

 private:
  struct Candidate {
    uint64_t id;
    std::unique_ptr<TcpPeer> peer;
    double since_s;
  };

  Candidate* Find(uint64_t id) {
    for (Candidate& c : candidates_) {
      if (c.id == id) return &c;
    }
    return nullptr;
  }
  void Erase(uint64_t id) {
    candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                     [&](const Candidate& c) { return c.id == id; }),
                      candidates_.end());
  }

  // Accepts pending connections; true when one replaced an existing peer (only without
  // HoldNewcomers, where the newest connection wins).
  bool TryAccept() {
    if (!hold_) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return false;
      const bool replaced = peer_.open();
      if (replaced) ++stats_.disconnects;
      peer_.Adopt(fd);
      ++stats_.connects;
      return replaced;
    }
    for (int i = 0; i < kMaxAcceptsPerCall; ++i) {
      const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) break;
      if (!accepts_.Take()) {
        ::close(fd);
        ++stats_.connections_refused;
        continue;
      }
      ++stats_.connects;
      if (candidates_.size() >= params_.max_pending) {
        candidates_.erase(candidates_.begin());
        ++stats_.newcomers_dropped;
      }
      auto peer = std::make_unique<TcpPeer>();
      peer->Adopt(fd);
      candidates_.push_back({next_id_++, std::move(peer), now_s_});
    }
    return false;
  }
  bool Refused() {
    ++stats_.send_failures;
    return false;
  }

  LinkUrl url_;
  int listen_fd_ = -1;
  TcpPeer peer_;
  bool hold_ = false;
  ListenParams params_;
  RateBucket accepts_;
  double now_s_ = 0.0;
  uint64_t next_id_ = 1;
  std::vector<Candidate> candidates_;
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
          last_from_ = from;
          // Held: the last authenticated sender keeps the replies once there is one.
          if (!hold_ || !have_authenticated_) peer_ = from;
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

  void HoldNewcomers(const ListenParams&) override { hold_ = listen_; }
  void MarkAuthenticated() override {
    if (!hold_ || !have_peer_) return;
    if (have_authenticated_ && !SameAddress(peer_, last_from_)) ++stats_.peer_replacements;
    peer_ = last_from_;
    have_authenticated_ = true;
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
  static bool SameAddress(const sockaddr_in& a, const sockaddr_in& b) {
    return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
  }

  sockaddr_in peer_{};
  bool have_peer_ = false;
  bool hold_ = false;                // HoldNewcomers: replies to authenticated senders
  bool have_authenticated_ = false;
  sockaddr_in last_from_{};          // sender of the datagram received last
};

}  // namespace

void Validate(const ListenParams& p) {
  if (p.max_pending < 1 || p.max_pending > 64) {
    ThrowFieldError("ListenParams.max_pending", "within [1, 64]", static_cast<double>(p.max_pending));
  }
  RequireFinitePositive(p.pending_timeout_s, "ListenParams.pending_timeout_s");
  RequireFinitePositive(p.max_accepts_per_s, "ListenParams.max_accepts_per_s");
  if (!(p.accept_burst >= 1.0 && p.accept_burst < 1e6)) {
    ThrowFieldError("ListenParams.accept_burst", "within [1, 1e6)", p.accept_burst);
  }
}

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
