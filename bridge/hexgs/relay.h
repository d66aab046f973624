// The Ground Station relay at the heart of hexgs: MoCap poses (mocap_pose.h) in, the
// axis mapping to NED, then exactly the emulator's Ground Station stage
// (bridge/groundstation/ground_station.h: dirty-derivative velocities, push or trigger
// mode, time-sync replies, optional corruption) and its packets out.
//
// Transport- and clock-agnostic like the stage: the caller passes the relay time (on
// hardware CLOCK_MONOTONIC of the ground computer, which is then the Ground Station
// clock that hexfsw's time sync measures) and moves the bytes:
//   relay.OnPose(pose, t_receive_s);              // each datagram from the MoCap bridge
//   relay.OnVehicleBytes(bytes, n, t_read_s);     // bytes hexfsw sent (time sync, triggers)
//   while (relay.PopDue(t_now_s, &packet)) link.Send(packet);
#pragma once

#include <cstdint>
#include <vector>

#include "bridge/groundstation/ground_station.h"
#include "bridge/hexgs/axis_mapping.h"
#include "bridge/schema/schema.h"
#include "bridge/hexgs/mocap_pose.h"

namespace hexsim::hexgs {

/// Which instant a MoCap sample is taken to be valid at, in relay time.
enum class SampleTime {
  /// t = arrival time - latency_s: for a MoCap stream whose own clock is unknown.
  kReceive,
  /// t = MoCap time + offset, the offset being the smallest arrival minus MoCap time
  /// seen so far minus latency_s: keeps the MoCap system's frame spacing, assumes its
  /// clock runs at the ground computer's rate.
  kSource,
};

/// The Ground Station stage without any synthetic corruption: no processing or link
/// delay, no noise, no drops, no clock offset, zero time-sync turnaround (the real link
/// and the real MoCap add their own). Sampling as the emulator (push at 10 Hz).
groundstation::GroundStationParams HardwareGroundStationParams();

/// Everything the relay is configured with.
///
/// Sequence rule: a record whose frame number is at most `sequence_reorder_frames`
/// behind the newest (or equal to it) is late and dropped; one further behind, or one
/// after more than `sequence_max_gap_frames` missing frames, means the MoCap bridge restarted its numbering
/// (or sent one wild number): the record is taken and the numbering restarts from it
/// (counted in RelayStats::sequence_restarts, never as lost frames). So no single
/// datagram can make the relay drop the stream for good.
/// Source-time rule (SampleTime::kSource): a record whose sample time from the current
/// offset is earlier than its arrival minus latency_s by more than `source_resync_s`
/// (the MoCap clock was set back, or one earlier record carried a wild time) restarts the
/// offset from this record (counted in RelayStats::source_resyncs); a sequence restart
/// restarts the offset too.
struct RelayParams {
  AxisMappingParams mapping;
  SampleTime sample_time = SampleTime::kReceive;
  double latency_s = 0.0;  ///< MoCap latency (exposure to datagram) subtracted from sample times [s]
  uint64_t sequence_reorder_frames = 100;   ///< how far behind the newest a record is late [frames]
  uint64_t sequence_max_gap_frames = 10000; ///< most missing frames counted as lost, not a restart [frames]
  double source_resync_s = 1.0;             ///< kSource: transit beyond the fastest that restarts the offset [s]
  groundstation::GroundStationParams ground_station = HardwareGroundStationParams();
};

/// The schema of hexgs's configuration file (bridge/schema/schema.h): the MoCap axis
/// mapping and sample-time rule, then the Ground Station stage (the keys of a
/// scenario's `ground_station:` section) and its seed.
template <class V>
void VisitParams(V& v, RelayParams& p) {
  v.Section("mocap", [&] {
    v.Section("world_axes", [&] {
      v.Str("north", p.mapping.world_north_east_down[0]);
      v.Str("east", p.mapping.world_north_east_down[1]);
      v.Str("down", p.mapping.world_north_east_down[2]);
    });
    v.Section("body_axes", [&] {
      v.Str("forward", p.mapping.body_forward_right_down[0]);
      v.Str("right", p.mapping.body_forward_right_down[1]);
      v.Str("down", p.mapping.body_forward_right_down[2]);
    });
    v.Nums("ned_origin_m", p.mapping.ned_origin_m, -1e300, 1e300);
    v.Choice("sample_time", p.sample_time,
             schema::Choices<SampleTime>{{"receive", SampleTime::kReceive},
                                         {"source", SampleTime::kSource}});
    v.Num("latency_s", p.latency_s, 0, 1);
    v.Int("reorder_window_frames", p.sequence_reorder_frames, 0, 1LL << 40);
    v.Int("max_gap_frames", p.sequence_max_gap_frames, 1, 1LL << 40);
    v.Num("source_resync_s", p.source_resync_s, 0.001, 3600);
  });
  v.Section("ground_station", [&] {
    groundstation::VisitParams(v, p.ground_station);
    v.Int("seed", p.ground_station.seed, 0, 1LL << 62);
  });
}

/// Counters of the relay's MoCap input.
struct RelayStats {
  uint64_t poses = 0;          ///< tracked poses passed to the Ground Station stage
  uint64_t untracked = 0;      ///< LOST records (body not seen)
  uint64_t sequence_gaps = 0;  ///< MoCap frames missing from the stream (sequence jumps)
  uint64_t out_of_order = 0;   ///< late records (sequence or sample time), discarded
  uint64_t sequence_restarts = 0;  ///< numbering restarts (see RelayParams), record taken
  uint64_t source_resyncs = 0;     ///< source-time offset restarts (see RelayParams), record taken
};

/// The relay. Not thread-safe; times must not decrease (except as described for OnPose).
class Relay {
 public:
  /// Throws hexsim::InputError naming the field for a bad mapping, a negative
  /// latency, a zero max gap, a non-positive resync time or bad Ground Station parameters.
  explicit Relay(const RelayParams& params = {});

  /// Takes a MoCap record that arrived at relay time `t_receive_s`. A tracked pose
  /// becomes a CortexSample at its sample time (see SampleTime) for the Ground Station
  /// stage; an untracked one only lets time pass. A late record (the sequence rule of
  /// RelayParams) or one whose sample time is not later than the previous one's is
  /// counted and discarded. Returns the sample fed to the stage, or nullptr.
  const groundstation::CortexSample* OnPose(const MocapPose& pose, double t_receive_s);

  /// Bytes the vehicle sent, read at relay time `t_s` (see GroundStation::OnVehicleBytes).
  void OnVehicleBytes(const uint8_t* data, size_t size, double t_s) {
    stage_.OnVehicleBytes(data, size, t_s);
  }

  /// From now on answers only vehicle packets signed with `key`, with a fresh replay
  /// state (GroundStation::RequireSignatures).
  void RequireSignatures(const wire::gs::SigningKey& key) { stage_.RequireSignatures(key); }

  /// Moves the next packet due by `t_s` into `*packet`; false if none is due.
  bool PopDue(double t_s, std::vector<uint8_t>* packet) { return stage_.PopDue(t_s, packet); }

  /// Earliest relay time at which PopDue has work; +infinity when nothing is pending.
  double NextEventTime() const { return stage_.NextEventTime(); }

  const RelayStats& stats() const { return stats_; }
  const groundstation::GroundStation& stage() const { return stage_; }
  const AxisMapping& mapping() const { return mapping_; }

 private:
  RelayParams params_;
  AxisMapping mapping_;
  groundstation::GroundStation stage_;
  RelayStats stats_;
  groundstation::CortexSample last_sample_;
  bool have_sample_ = false;
  bool have_sequence_ = false;
  uint64_t last_sequence_ = 0;
  bool have_offset_ = false;
  double source_offset_s_ = 0.0;
  double last_t_s_ = 0.0;
  bool have_time_ = false;
};

}  // namespace hexsim::hexgs
