#include "bridge/hexgs/relay.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::hexgs {

groundstation::GroundStationParams HardwareGroundStationParams() {
  groundstation::GroundStationParams p;
  p.link.processing_delay_s = 0.0;
  p.link.downlink = {0.0, 0.0};
  p.link.uplink = {0.0, 0.0};
  p.link.turnaround_s = 0.0;
  p.link.drop_probability = 0.0;
  p.link.outage_rate_hz = 0.0;
  p.noise.position_std_m = 0.0;
  p.noise.heading_std_rad = 0.0;
  p.noise.attitude_std_rad = 0.0;
  p.clock = {};
  p.faults = {};
  return p;
}

// Validates before any member is built from the parameters.
static const RelayParams& Checked(const RelayParams& params) {
  RequireFiniteNonNegative(params.latency_s, "RelayParams.latency_s");
  if (params.sequence_max_gap_frames == 0) throw InputError("RelayParams.sequence_max_gap_frames must be at least 1");
  if (!(params.source_resync_s > 0.0) || !std::isfinite(params.source_resync_s)) {
    throw InputError("RelayParams.source_resync_s must be positive and finite");
  }
  return params;
}

Relay::Relay(const RelayParams& params)
    : params_(Checked(params)), mapping_(params.mapping), stage_(params.ground_station) {}

const groundstation::CortexSample* Relay::OnPose(const MocapPose& pose, double t_receive_s) {
  // Lost MoCap frames show as sequence jumps; a repeat or small step back is late; a
  // long step back or a wild jump ahead restarts the numbering (RelayParams).
  bool restart = false;
  if (have_sequence_) {
    if (pose.sequence <= last_sequence_) {
      if (last_sequence_ - pose.sequence <= params_.sequence_reorder_frames) {
        ++stats_.out_of_order;
        return nullptr;
      }
      restart = true;
    } else if (pose.sequence - last_sequence_ - 1 > params_.sequence_max_gap_frames) {
      restart = true;
    } else {
      stats_.sequence_gaps += pose.sequence - last_sequence_ - 1;
    }
  }
  if (restart) {
    ++stats_.sequence_restarts;
    have_offset_ = false;
  }
  have_sequence_ = true;
  last_sequence_ = pose.sequence;

  // The sample's instant in relay time.
  const double t_arrival_s = t_receive_s - params_.latency_s;
  double t_s = t_arrival_s;
  if (params_.sample_time == SampleTime::kSource) {
    const double offset_s = t_arrival_s - pose.t_source_s;
    source_offset_s_ = have_offset_ ? std::min(source_offset_s_, offset_s) : offset_s;
    // Never after its arrival (which the smallest offset means in exact arithmetic; a
    // huge source time rounds, and one sample in the future would hold back all others).
    t_s = std::min(pose.t_source_s + source_offset_s_, t_arrival_s);
    // Far earlier than its arrival: the MoCap clock went back or an earlier record's
    // time was wild; start the offset again from this record.
    if (have_offset_ && !(t_arrival_s - t_s <= params_.source_resync_s)) {
      ++stats_.source_resyncs;
      source_offset_s_ = offset_s;
      t_s = t_arrival_s;
    }
    have_offset_ = true;
  }
  if (have_time_ && t_s <= last_t_s_) {
    ++stats_.out_of_order;
    return nullptr;
  }
  have_time_ = true;
  last_t_s_ = t_s;

  if (!pose.tracked) {
    ++stats_.untracked;
    stage_.AdvanceTo(t_s);
    return nullptr;
  }
  ++stats_.poses;
  last_sample_ = mapping_.ToCortex(pose, t_s);
  stage_.OnCortexSample(last_sample_);
  return &last_sample_;
}

}  // namespace hexsim::hexgs
