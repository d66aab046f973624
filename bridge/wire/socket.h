// Socket transports for the Ground Station link, chosen by URL:
// `tcp://HOST:PORT` or `udp://HOST:PORT` (HOST a numeric IPv4 address or
// "localhost"; PORT 0-65535, 0 = let the system pick a free port when listening).
//
// As in the report, the flight software listens and the Ground Station connects
// (and reconnects after a drop). Both ends are a PacketLink: non-blocking Send and
// Receive of bytes; no call blocks except the explicit Wait* helpers. The link never
// reads a clock: reconnect pacing uses the time the caller passes to Service(), so the
// same code runs on simulation time (SIL) and CLOCK_MONOTONIC (hardware).
//
// TCP is a byte stream: Receive returns whatever bytes are available and the
// receiver must frame them (gs_stream.h). UDP is datagram based: each Receive returns
// one datagram, each Send sends one. A TCP listener serves one peer at a time; a new
// connection replaces the old one (a reconnecting Ground Station). A UDP listener
// answers the address of the last datagram it received.
//
// Authenticated peers (HoldNewcomers, set by a keyed PacketChannel): a TCP listener
// holds each new connection as a newcomer (at most max_pending; a further one drops
// the oldest) beside its current peer, which keeps the link until it closes or a
// newcomer presents a valid signed packet (PromoteCandidate). A newcomer that has not
// done so within pending_timeout_s is closed; connections beyond max_accepts_per_s are
// accepted and closed at once, so the kernel's backlog never fills. While there is no
// current peer, Send goes to every newcomer (so a Ground Station that answers only
// requests can authenticate). A UDP listener answers the last sender whose datagram
// passed (MarkAuthenticated), and the last sender only until one has.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsim::wire {

/// The transport a link URL names.
enum class LinkProtocol { kTcp, kUdp };

/// A parsed link URL.
struct LinkUrl {
  LinkProtocol protocol = LinkProtocol::kTcp;
  std::string host;    ///< numeric IPv4 address ("localhost" is stored as 127.0.0.1)
  uint16_t port = 0;   ///< 0 = any free port (listening only)

  /// Formats the URL back, e.g. "tcp://127.0.0.1:5005".
  std::string ToString() const;
};

/// Parses `url` ("tcp://127.0.0.1:5005", "udp://0.0.0.0:0", "tcp://localhost:7").
/// Throws std::invalid_argument whose message quotes the whole text and says which
/// part is wrong (scheme, host, port, trailing characters).
LinkUrl ParseLinkUrl(const std::string& url);

/// A system call on a socket failed (bind, listen, socket); the message names the
/// URL and the system's error text.
class SocketError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Counters of one link end, for logs and tests.
struct LinkStats {
  uint64_t bytes_sent = 0;
  uint64_t bytes_received = 0;
  uint64_t sends = 0;            ///< Send calls that queued their bytes
  uint64_t send_failures = 0;    ///< Send calls refused: no peer, or the kernel buffer full
  uint64_t connects = 0;         ///< connections established (accepted or connected)
  uint64_t disconnects = 0;      ///< connections lost (peer closed, reset, error)
  uint64_t connect_attempts = 0; ///< connect() calls made by a client
  uint64_t connections_refused = 0;  ///< accepted and closed at once: over max_accepts_per_s
  uint64_t newcomers_dropped = 0;    ///< newcomers closed: timed out, displaced, or failed
  uint64_t peer_replacements = 0;    ///< newcomers that authenticated and became the peer
};

/// Peer rules of a listener whose peers authenticate (see the file comment).
struct ListenParams {
  size_t max_pending = 4;            ///< newcomers held at once (TCP)
  double pending_timeout_s = 2.0;    ///< a newcomer must authenticate within this [s]
  double max_accepts_per_s = 5.0;    ///< connections accepted per second, sustained
  double accept_burst = 5.0;         ///< connections accepted back to back
};

/// Throws hexsim::InputError naming the field unless max_pending is 1..64 and the
/// times and rates are finite and > 0 (the burst >= 1).
void Validate(const ListenParams& params);

/// Reconnect behaviour of a connecting (client) TCP link.
struct ConnectParams {
  double retry_interval_s = 0.5;  ///< minimum time between connect attempts (caller's clock)
};

/// One end of the Ground Station link. Not copyable; not thread-safe.
class PacketLink {
 public:
  virtual ~PacketLink() = default;
  PacketLink(const PacketLink&) = delete;
  PacketLink& operator=(const PacketLink&) = delete;

  /// Housekeeping at the caller's time `now_s` (any monotonic clock, seconds): a
  /// listener accepts a pending connection; a client completes a pending connect or,
  /// when disconnected and `retry_interval_s` has passed since its last attempt,
  /// tries again. Never blocks, never throws on network conditions.
  virtual void Service(double now_s) = 0;

  /// Queues `size` bytes for the peer without blocking. For UDP the bytes are one
  /// datagram. Returns false (and counts a send failure) when there is no peer or
  /// the bytes cannot be queued whole; on TCP a packet is never split by a failure:
  /// bytes the kernel takes only partly are kept and sent first by the next call.
  virtual bool Send(const uint8_t* data, size_t size) = 0;

  /// Copies available bytes (TCP) or the next datagram (UDP; truncated to
  /// `capacity`) into `buffer` without blocking and returns their number, 0 when
  /// nothing is available. A listener accepts a pending connection first. A peer
  /// that closed or reset the connection is noticed here (connected() turns false).
  virtual size_t Receive(uint8_t* buffer, size_t capacity) = 0;

  /// True when a peer can receive: TCP connected, UDP client always, UDP listener
  /// after its first datagram.
  virtual bool connected() const = 0;

  /// True for UDP (message boundaries kept), false for TCP (byte stream).
  virtual bool is_datagram() const = 0;

  /// The local URL; for a listener with port 0 it carries the port actually bound.
  virtual std::string local_url() const = 0;

  /// The descriptor to poll for readability: the connection when there is one, else
  /// a listener's listening socket; -1 while a client has no socket.
  virtual int fd() const = 0;

  /// True when Service or Receive may have something to do now: bytes to receive, a
  /// closed peer, a connection to accept, a connect in progress or to retry. One
  /// poll(2) that never blocks, so a caller draining the link often can skip Service
  /// and Receive (each a system call or two) when it answers false.
  virtual bool Ready() const = 0;

  /// Blocks up to `timeout_ms` (wall clock, for tools and tests) until bytes can be
  /// received, a listener has a connection to accept, or a client's connect
  /// completes; returns true if so.
  bool WaitReadable(int timeout_ms);

  /// Blocks up to `timeout_ms` (wall clock, in 10 ms polls) calling Service until
  /// connected(); Service sees `now_s` advanced by the time waited so far, so a
  /// client retries a refused connect every retry_interval_s. Returns connected().
  bool WaitConnected(int timeout_ms, double now_s = 0.0);

  /// Counters since construction.
  const LinkStats& stats() const { return stats_; }

  /// Switches a listener to the authenticated peer rules (see the file comment); does
  /// nothing on a connecting end. Precondition: Validate(params) passes (checked, aborts).
  virtual void HoldNewcomers(const ListenParams& params) {}

  /// Says that the datagram received last passed the signature check: a UDP listener
  /// answers its sender from now on. Nothing to do on other links.
  virtual void MarkAuthenticated() {}

  /// The ids of the newcomers a TCP listener holds, oldest first (none elsewhere).
  virtual void Candidates(std::vector<uint64_t>* ids) const { ids->clear(); }

  /// Reads available bytes of newcomer `id` without blocking; sets `*closed` (and
  /// forgets the newcomer) when it closed or is unknown.
  virtual size_t ReceiveCandidate(uint64_t id, uint8_t* buffer, size_t capacity, bool* closed) {
    *closed = true;
    return 0;
  }

  /// Newcomer `id` authenticated: it becomes the peer, the current one is closed
  /// (counted as a disconnect). Unknown ids are ignored.
  virtual void PromoteCandidate(uint64_t id) {}

  /// Closes newcomer `id` (it sent a packet that failed); unknown ids are ignored.
  virtual void DropCandidate(uint64_t id) {}

 protected:
  PacketLink() = default;
  LinkStats stats_;
};

/// Opens the listening end named by `url` (bind + listen for TCP, bind for UDP).
/// Port 0 picks a free port, reported by local_url(). Throws std::invalid_argument
/// for a malformed URL and SocketError naming the URL when the socket cannot be
/// bound (e.g. port in use).
std::unique_ptr<PacketLink> ListenLink(const std::string& url);

/// Opens the connecting end named by `url` and makes a first connect attempt (TCP)
/// or connects the datagram socket (UDP). A refused TCP connect is not an error: the
/// link stays disconnected and Service() retries. Throws std::invalid_argument for a
/// malformed URL or port 0, SocketError when no socket can be created.
std::unique_ptr<PacketLink> ConnectLink(const std::string& url, const ConnectParams& params = {});

}  // namespace hexsim::wire
