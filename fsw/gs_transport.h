// The Ground Station link as GsClient sees it: packets received (already checked,
// signatures removed), packets sent, the connection state and the counters of rejected
// packets. Two sources: the live link (a socket, ChannelTransport), which can record
// every receive to inputs.log, and the recorded link of a replay (vehicle_io.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bridge/wire/clock.h"
#include "bridge/wire/gs_stream.h"
#include "bridge/wire/socket.h"
#include "bridge/wire/inputs_log.h"
#include "fsw/inputs_log.h"

namespace hexsim::fsw {

/// What GsClient needs of its link.
class GsTransport {
 public:
  virtual ~GsTransport() = default;
  /// Receives at vehicle time `t_s` what is available without blocking (a pending
  /// connection is accepted first) and appends the packets accepted to `*out`, in
  /// arrival order.
  virtual void Receive(double t_s, std::vector<wire::gs::Packet>* out) = 0;
  /// Sends `packet` at vehicle time `t_s` (the signing clock) without blocking; false
  /// when the link refused it (no peer, buffer full).
  virtual bool Send(double t_s, const wire::gs::Packet& packet) = 0;
  /// True while a Ground Station is connected.
  virtual bool connected() const = 0;
  /// True when the link is signed.
  virtual bool keyed() const = 0;
  /// The decoder's counters. A recorded link keeps the rejected counts only.
  virtual const wire::gs::DecoderStats& decoder_stats() const = 0;
  /// The listener's counters. A recorded link keeps newcomers_dropped,
  /// connections_refused and peer_replacements only.
  virtual const wire::LinkStats& link_stats() const = 0;
  /// The URL to give the Ground Station (see GsClient::connect_url).
  virtual std::string connect_url() const = 0;
  /// The descriptor to poll for readability; -1 when there is none (a recorded link).
  virtual int fd() const = 0;
};

/// The verdict counters (wire::InputVerdicts) of a link's counters.
wire::InputVerdicts VerdictsOf(const wire::gs::DecoderStats& decoder, const wire::LinkStats& link);

/// The live link: a listening PacketChannel. Not copyable.
class ChannelTransport final : public GsTransport {
 public:
  /// Listens on `url` (see socket.h); signs and requires signatures with `key` when
  /// given, as `link_id` under `guard`. Throws std::invalid_argument for a malformed URL
  /// or bad parameters and wire::SocketError when it cannot be bound.
  ChannelTransport(const std::string& url, const wire::gs::SigningKey* key, uint8_t link_id,
                   const wire::gs::LinkGuardParams& guard);

  /// In lockstep (docs/lockstep.md rule 5): the simulator's count of the bytes it has
  /// sent on this link, read from `clock` (which must outlive this transport). While
  /// connected, Receive then skips the socket when every one of them has been received.
  void UseLockstepByteCount(const wire::SimClockReader* clock) { lockstep_clock_ = clock; }
  /// Records every Receive, and every refused Send, to `recorder` (which must outlive
  /// this transport); nullptr: none.
  void RecordTo(InputRecorder* recorder) { recorder_ = recorder; }

  void Receive(double t_s, std::vector<wire::gs::Packet>* out) override;
  bool Send(double t_s, const wire::gs::Packet& packet) override;
  bool connected() const override { return channel_.link().connected(); }
  bool keyed() const override { return channel_.keyed(); }
  const wire::gs::DecoderStats& decoder_stats() const override { return channel_.decoder_stats(); }
  const wire::LinkStats& link_stats() const override { return channel_.link().stats(); }
  std::string connect_url() const override;
  int fd() const override { return channel_.link().fd(); }

 private:
  void Record(double t_s, const std::vector<wire::gs::Packet>& packets, size_t first);

  wire::gs::PacketChannel channel_;
  const wire::SimClockReader* lockstep_clock_ = nullptr;
  InputRecorder* recorder_ = nullptr;
  wire::GsReceiveRecord record_;  // the last one recorded (its verdicts: as last recorded)
  uint64_t sends_ = 0;            // Send calls so far
};

}  // namespace hexsim::fsw
