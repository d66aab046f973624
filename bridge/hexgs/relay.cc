#include "bridge/hexgs/relay.h"

#include <algorithm>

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
  return params;
}

Relay::Relay(const RelayParams& params)
    : params_(Checked(params)), mapping_(params.mapping), stage_(params.ground_station) {}

const groundstation::CortexSample* Relay::OnPose(const MocapPose& pose, double t_receive_s) {
  // Lost MoCap frames show as sequence jumps; a repeat or step back is out of order.
  if (have_sequence_ && pose.sequence <= last_sequence_) {
    ++stats_.out_of_order;
    return nullptr;
  }
  if (have_sequence_ && pose.sequence > last_sequence_ + 1) stats_.sequence_gaps += pose.sequence - last_sequence_ - 1;
  have_sequence_ = true;
  last_sequence_ = pose.sequence;

  // The sample's instant in relay time.
  double t_s = t_receive_s - params_.latency_s;
  if (params_.sample_time == SampleTime::kSource) {
    const double offset_s = t_receive_s - pose.t_source_s - params_.latency_s;
    source_offset_s_ = have_offset_ ? std::min(source_offset_s_, offset_s) : offset_s;
    have_offset_ = true;
    t_s = pose.t_source_s + source_offset_s_;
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
