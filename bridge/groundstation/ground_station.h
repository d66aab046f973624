// The Ground Station stage of the emulator (report Sections III-B2 and IV, and the
// camera-trigger mode of Section V): it samples Cortex data, derives body velocities
// with a dirty derivative, corrupts the pose the way a camera measurement would be
// (noise, processing delay, link delay, drops, reordering, a clock of its own) and
// produces Ground Station packets with their delivery times. It also answers the
// vehicle's time-sync requests and camera triggers.
//
// Transport-agnostic: the caller moves bytes. Per simulation run:
//   - OnCortexSample at the MoCap rate with each sample the Cortex stage kept;
//   - OnVehicleBytes with the bytes the vehicle sent, at the time they were read;
//   - PopDue(t) until it returns false whenever t reaches NextEventTime(), and write
//     each packet to the vehicle at its delivery time.
// Everything runs on simulation time; every random draw comes from `seed`, so the
// same call sequence gives a byte-identical packet stream.
//
// Timeline of one pushed pose: MoCap sample at t (GS clock stamp of t), sent at
// t + processing_delay_s, delivered after a link delay drawn from the downlink
// distribution (truncated at 0), unless dropped. A trigger answer: the buffered sample
// nearest the trigger instant, sent at max(trigger arrival, instant + processing
// delay). A time-sync reply: t2 = GS clock at the request's arrival (uplink delay),
// t3 = t2 + turnaround, then the downlink delay. Without reordering, a pose is never
// delivered before one sent earlier (TCP); with it (UDP), each keeps its own delay.
// Time-sync replies always keep their own delay, as NTP's datagrams do beside the
// report's TCP pose stream: queued behind poses they would see a longer downlink
// than uplink delay, which no offset estimator can tell from a clock offset.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <queue>
#include <random>
#include <vector>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/groundstation/dirty_derivative.h"
#include "bridge/schema/schema.h"
#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_stream.h"

namespace hexsim::groundstation {

/// Push: the Ground Station sends at its own rate (the report's setup). Trigger: it
/// answers the vehicle's camera triggers (the report's Section V next step).
enum class GroundStationMode { kPush, kTrigger };

/// A one-way link delay: normal with `mean_s` and `std_s`, truncated at 0.
struct LinkDelayParams {
  double mean_s = 0.19;  ///< report Section IV: about 0.19 s
  double std_s = 0.06;   ///< report Section IV: about 0.06 s
};

/// Sampling and velocity derivation.
struct GsSamplingParams {
  double rate_hz = 10.0;            ///< push-mode sample rate (report: about 10 Hz)
  double phase_s = 0.0;             ///< first sample instant; then every 1 / rate_hz
  double velocity_cutoff_hz = 2.0;  ///< dirty-derivative cutoff, tau = 1 / (2 pi f)
  /// Trigger mode: how much MoCap history is kept to answer a trigger [s].
  double trigger_buffer_s = 2.0;
  /// Trigger mode: the nearest buffered sample must lie this close to the trigger
  /// instant, else the trigger goes unanswered (MoCap dropout, instant too old) [s].
  double trigger_max_mismatch_s = 0.05;
};

/// Delays, drops and ordering of the link.
struct GsLinkParams {
  double processing_delay_s = 0.1;  ///< image-processing time before sending (report: 0.1 s)
  LinkDelayParams downlink;         ///< ground -> vehicle
  LinkDelayParams uplink;           ///< vehicle -> ground (triggers, time-sync requests)
  double turnaround_s = 0.0005;     ///< time-sync request arrival to reply departure
  double drop_probability = 0.0;    ///< independent loss of each downlink packet [0, 1]
  double outage_rate_hz = 0.0;      ///< random link outages per second (Poisson)
  double outage_mean_s = 1.0;       ///< mean outage length (exponential) [s]
  bool allow_reordering = false;    ///< false: delivery times made monotonic (TCP)
};

/// Camera-like noise on the pose, as standard deviations.
struct GsNoiseParams {
  double position_std_m = 0.02;    ///< on n, e, d (report: 0.02 m)
  double heading_std_rad = 0.017;  ///< on psi (report: 0.017 rad)
  double attitude_std_rad = 0.0;   ///< on phi, theta
};

/// The Ground Station clock: gs(t) = t + offset_s + drift_ppm 1e-6 t (+ any steps).
struct GsClockParams {
  double offset_s = 0.0;
  double drift_ppm = 0.0;
};

/// The report's two bugs, reproducible on purpose; both off by default.
struct GsFaultParams {
  /// Keep only 1 of every N pose packets (the `c_counter` bug: N = 5); 1 = off.
  int keep_one_in_n = 1;
  /// Scale the unit normal noise by the variance instead of the standard deviation
  /// (0.02 m becomes 0.0004 m, 0.017 rad becomes 0.000289 rad).
  bool noise_std_as_variance = false;
};

/// All parameters of the Ground Station stage.
struct GroundStationParams {
  GroundStationMode mode = GroundStationMode::kPush;
  GsSamplingParams sampling;
  GsLinkParams link;
  GsNoiseParams noise;
  GsClockParams clock;
  GsFaultParams faults;
  /// The vehicle clock as the emulator knows it: vehicle = sim time + this [s]
  /// (hexfsw in SIL reads sim time, so 0). Used to place a trigger's instant.
  double vehicle_clock_offset_s = 0.0;
  /// Bounds for packets from the vehicle.
  wire::gs::PacketLimits limits;
  uint64_t seed = 1;  ///< seeds every draw of this stage
};

/// Throws hexsim::InputError naming the field and its value ("GroundStationParams.link.
/// uplink.std_s must be finite and >= 0, got -1") when a value is out of range.
void Validate(const GroundStationParams& params);

/// The schema of one link direction's delay (bridge/schema/schema.h).
template <class V>
void VisitParams(V& v, LinkDelayParams& d) {
  v.Num("mean_s", d.mean_s, 0, 10);
  v.Num("std_s", d.std_s, 0, 10);
}

/// The schema of the Ground Station stage (bridge/schema/schema.h), shared by a
/// scenario's `ground_station:` section and hexgs's configuration. The seed, the
/// vehicle clock offset and the packet limits are set by the program, not read.
template <class V>
void VisitParams(V& v, GroundStationParams& p) {
  v.Choice("mode", p.mode,
           schema::Choices<GroundStationMode>{{"push", GroundStationMode::kPush},
                                              {"trigger", GroundStationMode::kTrigger}});
  v.Section("sampling", [&] {
    v.Num("rate_hz", p.sampling.rate_hz, 0.1, 200);
    v.Num("phase_s", p.sampling.phase_s, 0, 10);
    v.Num("velocity_cutoff_hz", p.sampling.velocity_cutoff_hz, 0.01, 100);
    v.Num("trigger_buffer_s", p.sampling.trigger_buffer_s, 0.01, 60);
    v.Num("trigger_max_mismatch_s", p.sampling.trigger_max_mismatch_s, 1e-6, 10);
  });
  v.Section("link", [&] {
    v.Num("processing_delay_s", p.link.processing_delay_s, 0, 10);
    v.Num("turnaround_s", p.link.turnaround_s, 0, 1);
    v.Num("drop_probability", p.link.drop_probability, 0, 1);
    v.Num("outage_rate_hz", p.link.outage_rate_hz, 0, 100);
    v.Num("outage_mean_s", p.link.outage_mean_s, 1e-6, 1e6);
    v.Section("downlink", [&] { VisitParams(v, p.link.downlink); });
    v.Section("uplink", [&] { VisitParams(v, p.link.uplink); });
    v.Bool("allow_reordering", p.link.allow_reordering);
  });
  v.Section("noise", [&] {
    v.Num("position_std_m", p.noise.position_std_m, 0, 10);
    v.Num("heading_std_rad", p.noise.heading_std_rad, 0, 10);
    v.Num("attitude_std_rad", p.noise.attitude_std_rad, 0, 10);
  });
  v.Section("clock", [&] {
    v.Num("offset_s", p.clock.offset_s, -1e6, 1e6);
    v.Num("drift_ppm", p.clock.drift_ppm, -1e4, 1e4);
  });
  v.Section("faults", [&] {
    v.Int("keep_one_in_n", p.faults.keep_one_in_n, 1, 1000);
    v.Bool("noise_std_as_variance", p.faults.noise_std_as_variance);
  });
}

/// Counters of the Ground Station stage.
struct GroundStationStats {
  uint64_t samples = 0;                ///< MoCap samples taken (push) or buffered (trigger)
  uint64_t missed_samples = 0;         ///< push instants without a fresh MoCap sample
  uint64_t poses_created = 0;          ///< pose packets made
  uint64_t poses_suppressed = 0;       ///< withheld by keep_one_in_n
  uint64_t packets_sent = 0;           ///< handed to the link (all types)
  uint64_t dropped_random = 0;         ///< lost by drop_probability
  uint64_t dropped_outage = 0;         ///< lost in a random or scheduled outage
  uint64_t delivered = 0;              ///< returned by PopDue
  uint64_t triggers = 0;               ///< camera triggers received
  uint64_t triggers_unanswerable = 0;  ///< no MoCap sample near the instant, or push mode
  uint64_t time_sync_requests = 0;     ///< time-sync requests received
  uint64_t unexpected_packets = 0;     ///< valid packets of a type the vehicle must not send
};

/// A packet on its way, with its timeline (for tests and logs).
struct PacketInFlight {
  double created_s = 0.0;     ///< sim time the packet was made
  double send_s = 0.0;        ///< sim time it leaves the Ground Station
  double deliver_s = 0.0;     ///< sim time it reaches the vehicle (set when sent)
  uint64_t order = 0;         ///< creation index, then send index: breaks ties
  bool ordered = true;        ///< subject to the no-reordering rule (not time-sync replies)
  std::vector<uint8_t> bytes; ///< the encoded packet
};

/// The Ground Station stage. Not thread-safe; calls must come in non-decreasing time.
class GroundStation {
 public:
  /// Throws hexsim::InputError (see Validate) for bad parameters.
  explicit GroundStation(const GroundStationParams& params = {});

  /// Takes a MoCap sample the Cortex stage kept (at its sample time). In push mode a
  /// pose is made at each sample instant; in trigger mode the sample is buffered and
  /// pending triggers it decides are answered.
  void OnCortexSample(const CortexSample& sample);

  /// Lets sim time reach `t_s` without a MoCap sample (e.g. during a dropout): packets
  /// whose send time has come are sent (dropped or given a delivery time).
  void AdvanceTo(double t_s) { SendDue(t_s); }

  /// From now on accepts only vehicle packets signed with `key` (gs_signing.h); the
  /// rest are counted by reason in uplink_decoder_stats.
  void RequireSignatures(const wire::gs::SigningKey& key) { uplink_.RequireSignatures(key); }

  /// Takes bytes the vehicle sent (camera triggers, time-sync requests), read at sim
  /// time `t_s`; bytes may split or join packets. Bad bytes are counted
  /// (uplink_decoder_stats) and ignored; never throws on them.
  void OnVehicleBytes(const uint8_t* data, size_t size, double t_s);

  /// If a packet's delivery time is <= `t_s`, moves the earliest one (delivery order;
  /// ties by creation) into `*packet` and returns true; else returns false. Sends,
  /// drops and delays the packets whose send time has come first.
  bool PopDue(double t_s, std::vector<uint8_t>* packet);

  /// The earliest sim time at which PopDue may return a packet or has a send to
  /// process; +infinity when nothing is pending.
  double NextEventTime() const;

  /// Like PopDue but also reports the packet's timeline.
  bool PopDueWithTimeline(double t_s, PacketInFlight* packet);

  /// The Ground Station clock at sim time `t_s` [us].
  int64_t GsClockUs(double t_s) const;

  /// Adds a link outage from `start_s` for `duration_s`: packets sent inside it are lost.
  void ScheduleOutage(double start_s, double duration_s);

  /// Steps the Ground Station clock by `delta_s` from sim time `t_s` on (a scenario's
  /// clock-step fault). Precondition: t_s not before earlier calls.
  void StepClock(double t_s, double delta_s);

  const GroundStationStats& stats() const { return stats_; }
  const wire::gs::DecoderStats& uplink_decoder_stats() const { return uplink_.stats(); }
  const GroundStationParams& params() const { return params_; }

 private:
  struct Buffered {
    CortexSample sample;
    Eigen::Vector3d v_frd_m_s;
    Eigen::Vector3d w_frd_rad_s;
  };
  struct PendingTrigger {
    uint32_t sequence;
    double instant_s;  // sim time of the picture
    double arrival_s;  // sim time the trigger reached the Ground Station
  };
  struct LaterSend {
    bool operator()(const PacketInFlight& a, const PacketInFlight& b) const;
  };
  struct LaterDelivery {
    bool operator()(const PacketInFlight& a, const PacketInFlight& b) const;
  };

  Buffered Derive(const CortexSample& sample);
  void MakePose(const Buffered& b, uint32_t trigger_seq, double created_s, double send_s);
  void Enqueue(double created_s, double send_s, const wire::gs::Packet& packet, bool ordered);
  void AnswerTriggers();
  void SendDue(double t_s);
  bool InOutage(double t_s);
  double ClockSteps(double t_s) const;

  GroundStationParams params_;
  GroundStationStats stats_;
  std::mt19937_64 noise_rng_;
  std::mt19937_64 delay_rng_;
  std::mt19937_64 uplink_rng_;
  std::mt19937_64 drop_rng_;
  std::mt19937_64 outage_rng_;

  DirtyDerivative position_rate_;
  DirtyDerivative euler_rate_;
  bool have_last_euler_ = false;
  Eigen::Vector3d last_euler_rad_ = Eigen::Vector3d::Zero();

  uint64_t next_instant_ = 0;  // index k of the next push instant phase + k / rate
  int counter_ = 0;            // keep_one_in_n counter
  uint32_t pose_sequence_ = 0;
  uint64_t order_ = 0;

  std::deque<Buffered> buffer_;               // trigger mode MoCap history
  std::vector<PendingTrigger> triggers_;      // waiting for a sample at or after the instant
  wire::gs::PacketDecoder uplink_;
  std::vector<wire::gs::Packet> uplink_packets_;

  std::priority_queue<PacketInFlight, std::vector<PacketInFlight>, LaterSend> to_send_;
  std::priority_queue<PacketInFlight, std::vector<PacketInFlight>, LaterDelivery> in_flight_;
  double last_delivery_s_ = -1e300;

  // Outages: scheduled ones plus a renewal process queried in send order.
  std::vector<std::pair<double, double>> outages_;  // scheduled [start, end)
  bool outages_started_ = false;
  double next_outage_start_s_ = 0.0;
  double outage_end_s_ = -1.0;
  std::vector<std::pair<double, double>> clock_steps_;  // (from t_s, delta_s)
};

}  // namespace hexsim::groundstation
