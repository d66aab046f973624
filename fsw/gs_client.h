// hexfsw's end of the Ground Station link: listens for the Ground Station, drains its
// packets when asked (once per `D` frame, docs/lockstep.md rule 5), keeps the clock
// offset estimate from time-sync exchanges, sends time-sync requests and camera
// triggers when they are due, and turns pose packets into camera measurements in
// vehicle time.
//
// With a key the link is signed both ways (gs_signing.h) and the listener's peer rules
// hold (socket.h): only packets signed with the key count, an authenticated Ground
// Station keeps the link, and a time-sync reply counts only when it answers a request
// still outstanding (its header sequence number and t1 those of a request sent, among
// the last time_sync_outstanding).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bridge/wire/clock.h"
#include "bridge/wire/gs_stream.h"
#include "bridge/wire/time_sync.h"
#include "fsw/config.h"
#include "fsw/gs_transport.h"

namespace hexsim::fsw {

/// One pose packet as a camera measurement.
struct CameraMeasurement {
  uint32_t seq = 0;             ///< packet sequence number
  int64_t stamp_gs_us = 0;      ///< pose stamp, Ground Station clock
  bool has_time = false;        ///< false: no clock offset yet, t_img_s is meaningless
  bool duplicate = false;       ///< a pose with this sequence number was received before
  double t_img_s = 0.0;         ///< picture instant, vehicle clock
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< measured position
  double psi_rad = 0.0;         ///< measured heading
};

/// Counters of the Ground Station link.
struct GsCounters {
  uint64_t poses = 0;             ///< pose packets received
  uint64_t duplicates = 0;        ///< poses with a sequence number seen before
  uint64_t no_time = 0;           ///< poses received before a clock offset was known
  uint64_t sync_replies = 0;      ///< time-sync replies accepted by the estimator
  uint64_t sync_rejected = 0;     ///< time-sync replies the estimator refused
  uint64_t sync_requests = 0;     ///< time-sync requests sent
  uint64_t triggers = 0;          ///< camera triggers sent
  uint64_t send_failures = 0;     ///< packets the link refused (no peer, buffer full)
  uint64_t unexpected = 0;        ///< packets of a type the vehicle does not receive
  uint64_t sync_unsolicited = 0;  ///< time-sync replies answering no outstanding request
};

/// The receiver's rules of `link` (stale window, rate cap, peer rules).
wire::gs::LinkGuardParams LinkGuardOf(const GsLinkConfig& link);

/// The Ground Station link of the flight software. Not copyable.
class GsClient {
 public:
  /// Listens on `url` (tcp:// or udp://, see socket.h); signs and requires signatures
  /// with `key` when given, under `link`'s rules. Throws std::invalid_argument for a
  /// malformed URL or bad `link` values and wire::SocketError when it cannot be bound.
  GsClient(const std::string& url, const CameraConfig& camera, const GsLinkConfig& link = {},
           const std::optional<wire::gs::SigningKey>& key = std::nullopt);
  /// Uses `transport` (precondition: not null), live or recorded, under `link`'s rules.
  /// Throws std::invalid_argument for bad `link` values.
  GsClient(std::unique_ptr<GsTransport> transport, const CameraConfig& camera, const GsLinkConfig& link);

  /// The URL to give the Ground Station: the bound address, with 0.0.0.0 shown as
  /// 127.0.0.1 so that a local parent can connect to it.
  std::string connect_url() const;

  /// Accepts a pending connection and receives everything available without
  /// blocking at vehicle time `t_s`; time-sync replies update the offset estimate,
  /// poses are appended to `*out` in arrival order.
  void Drain(double t_s, std::vector<CameraMeasurement>* out);
  /// In lockstep (docs/lockstep.md rule 5): the simulator's count of the bytes it has
  /// sent on this link, read from `clock` (which must outlive this client). While
  /// connected, Drain then skips the socket when every one of them has been received.
  /// Precondition (checked, aborts): the client was made with the URL constructor.
  void UseLockstepByteCount(const wire::SimClockReader* clock);

  /// Sends the time-sync request and camera trigger that are due at `t_s` (never
  /// blocks): a time-sync request on every call until the offset estimate is valid,
  /// then every time_sync_period_s; a trigger every 1 / rate_hz on average (trigger
  /// mode). Nothing is sent while no Ground Station is connected. Returns the number
  /// of packets sent.
  int SendDue(double t_s);

  /// True when camera stamps can be mapped to vehicle time (fixed offset, or enough
  /// time-sync exchanges).
  bool has_clock_offset() const;
  /// The current offset estimate, Ground Station clock minus vehicle clock [s].
  double offset_s(double t_s) const;
  /// The time-sync estimator (for logs).
  const wire::gs::TimeSyncEstimator& time_sync() const { return time_sync_; }
  /// The descriptor that turns readable when Drain has something to do (the connection,
  /// or the listening socket while none is open).
  int fd() const { return transport_->fd(); }

  /// True while a Ground Station is connected.
  bool connected() const { return transport_->connected(); }
  const GsCounters& counters() const { return counters_; }
  /// Rejected-packet counters of the stream decoder.
  const wire::gs::DecoderStats& decoder_stats() const { return transport_->decoder_stats(); }
  /// Connection counters of the listener (newcomers dropped, connections refused).
  const wire::LinkStats& link_stats() const { return transport_->link_stats(); }
  /// True when the link is signed.
  bool keyed() const { return transport_->keyed(); }

  /// One line for events.log when packets were rejected by a signature rule, the rate
  /// cap or the peer rules since the last line, at most once per report_period_s of
  /// vehicle time `t_s`: the counts since the last line by reason; nullopt otherwise.
  std::optional<std::string> RejectReport(double t_s);

 private:
  int64_t VehicleToGsUs(int64_t t_vehicle_us) const;
  double GsToVehicleS(int64_t stamp_gs_us) const;
  bool SendPacket(double t_s, const wire::gs::Packet& packet);

  CameraConfig camera_;
  GsLinkConfig link_;
  std::unique_ptr<GsTransport> transport_;
  ChannelTransport* live_ = nullptr;  // transport_ when made from a URL
  std::deque<std::pair<uint32_t, int64_t>> outstanding_sync_;  // sent requests: sequence, t1
  std::vector<uint64_t> reported_;  // counters at the last RejectReport line
  double last_report_t_s_ = -1e300;
  wire::gs::TimeSyncEstimator time_sync_;
  std::vector<wire::gs::Packet> scratch_;
  std::deque<uint32_t> recent_pose_seqs_;      // for duplicate detection
  std::deque<std::pair<uint32_t, int64_t>> triggers_;  // sent triggers: sequence, vehicle time
  uint32_t next_sync_seq_ = 1;
  uint32_t next_trigger_seq_ = 1;
  bool sync_sent_ = false;
  double last_sync_t_s_ = 0.0;
  bool trigger_sent_ = false;
  double next_trigger_t_s_ = 0.0;
  GsCounters counters_;
};

}  // namespace hexsim::fsw
