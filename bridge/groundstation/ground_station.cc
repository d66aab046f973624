#include "bridge/groundstation/ground_station.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bridge/groundstation/random.h"
#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::groundstation {
namespace {

// Tolerance when comparing sample times with push instants.
constexpr double kTimeEps = 1e-9;
// Independent random streams of this stage.
constexpr uint64_t kNoiseStream = 11;
constexpr uint64_t kDelayStream = 12;
constexpr uint64_t kUplinkStream = 13;
constexpr uint64_t kDropStream = 14;
constexpr uint64_t kOutageStream = 15;
// A trigger instant this far after its arrival is nonsense (a wrong vehicle clock).
constexpr double kMaxTriggerLead = 1.0;

void ValidateDelay(const LinkDelayParams& d, const std::string& name) {
  RequireFiniteNonNegative(d.mean_s, name + ".mean_s");
  RequireFiniteNonNegative(d.std_s, name + ".std_s");
}

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void Validate(const GroundStationParams& p) {
  const GsSamplingParams& s = p.sampling;
  const std::string name = "GroundStationParams.";
  RequireFinitePositive(s.rate_hz, name + "sampling.rate_hz");
  RequireFiniteNonNegative(s.phase_s, name + "sampling.phase_s");
  RequireFinitePositive(s.velocity_cutoff_hz, name + "sampling.velocity_cutoff_hz");
  RequireFinitePositive(s.trigger_buffer_s, name + "sampling.trigger_buffer_s");
  RequireFinitePositive(s.trigger_max_mismatch_s, name + "sampling.trigger_max_mismatch_s");
  const GsLinkParams& l = p.link;
  RequireFiniteNonNegative(l.processing_delay_s, name + "link.processing_delay_s");
  ValidateDelay(l.downlink, name + "link.downlink");
  ValidateDelay(l.uplink, name + "link.uplink");
  RequireFiniteNonNegative(l.turnaround_s, name + "link.turnaround_s");
  RequireWithin(l.drop_probability, 0.0, 1.0, name + "link.drop_probability");
  RequireFiniteNonNegative(l.outage_rate_hz, name + "link.outage_rate_hz");
  RequireFinitePositive(l.outage_mean_s, name + "link.outage_mean_s");
  RequireFiniteNonNegative(p.noise.position_std_m, name + "noise.position_std_m");
  RequireFiniteNonNegative(p.noise.heading_std_rad, name + "noise.heading_std_rad");
  RequireFiniteNonNegative(p.noise.attitude_std_rad, name + "noise.attitude_std_rad");
  RequireFinite(p.clock.offset_s, name + "clock.offset_s");
  if (!std::isfinite(p.clock.drift_ppm) || std::fabs(p.clock.drift_ppm) >= 1e5) {
    ThrowFieldError(name + "clock.drift_ppm", "finite and below 1e5 in magnitude", p.clock.drift_ppm);
  }
  if (p.faults.keep_one_in_n < 1) {
    ThrowFieldError(name + "faults.keep_one_in_n", ">= 1 (1 = off)", p.faults.keep_one_in_n);
  }
  RequireFinite(p.vehicle_clock_offset_s, name + "vehicle_clock_offset_s");
}

bool GroundStation::LaterSend::operator()(const PacketInFlight& a, const PacketInFlight& b) const {
  return a.send_s != b.send_s ? a.send_s > b.send_s : a.order > b.order;
}

bool GroundStation::LaterDelivery::operator()(const PacketInFlight& a,
                                              const PacketInFlight& b) const {
  return a.deliver_s != b.deliver_s ? a.deliver_s > b.deliver_s : a.order > b.order;
}

// Validates before any member is built from the parameters.
static const GroundStationParams& Checked(const GroundStationParams& params) {
  Validate(params);
  return params;
}

GroundStation::GroundStation(const GroundStationParams& params)
    : params_(Checked(params)),
      noise_rng_(StreamSeed(params.seed, kNoiseStream)),
      delay_rng_(StreamSeed(params.seed, kDelayStream)),
      uplink_rng_(StreamSeed(params.seed, kUplinkStream)),
      drop_rng_(StreamSeed(params.seed, kDropStream)),
      outage_rng_(StreamSeed(params.seed, kOutageStream)),
      position_rate_(params.sampling.velocity_cutoff_hz),
      euler_rate_(params.sampling.velocity_cutoff_hz),
      uplink_(params.limits) {}

int64_t GroundStation::GsClockUs(double t_s) const {
  const double gs_s =
      t_s + params_.clock.offset_s + params_.clock.drift_ppm * 1e-6 * t_s + ClockSteps(t_s);
  return static_cast<int64_t>(std::llround(gs_s * 1e6));
}

double GroundStation::ClockSteps(double t_s) const {
  double sum = 0.0;
  for (const auto& [from_s, delta_s] : clock_steps_) {
    if (t_s >= from_s) sum += delta_s;
  }
  return sum;
}

void GroundStation::StepClock(double t_s, double delta_s) { clock_steps_.emplace_back(t_s, delta_s); }

void GroundStation::ScheduleOutage(double start_s, double duration_s) {
  outages_.emplace_back(start_s, start_s + duration_s);
}

// Velocities by dirty derivative of the MoCap position (NED, rotated into the body)
// and of the Euler angles (mapped to body rates by the inverse of eq. (13)).
GroundStation::Buffered GroundStation::Derive(const CortexSample& sample) {
  Buffered b;
  b.sample = sample;
  const Eigen::Vector3d v_ned = position_rate_.Update(sample.t_s, sample.p_ned_m);
  Eigen::Vector3d d_euler = Eigen::Vector3d::Zero();
  if (have_last_euler_) {
    d_euler = sample.euler_rad - last_euler_rad_;
    d_euler[0] = WrapPi(d_euler[0]);
    d_euler[2] = WrapPi(d_euler[2]);
  }
  have_last_euler_ = true;
  last_euler_rad_ = sample.euler_rad;
  const Eigen::Vector3d euler_dot = euler_rate_.Update(sample.t_s, sample.euler_rad, &d_euler);

  b.v_frd_m_s = RotationNedFromBody(sample.euler_rad).transpose() * v_ned;
  const double sf = std::sin(sample.euler_rad[0]), cf = std::cos(sample.euler_rad[0]);
  const double st = std::sin(sample.euler_rad[1]), ct = std::cos(sample.euler_rad[1]);
  b.w_frd_rad_s = {euler_dot[0] - st * euler_dot[2],
                    cf * euler_dot[1] + sf * ct * euler_dot[2],
                    -sf * euler_dot[1] + cf * ct * euler_dot[2]};
  return b;
}

// A pose packet: the 1-of-N fault, camera noise, GS clock stamp, sequence number.
void GroundStation::MakePose(const Buffered& b, uint32_t trigger_seq, double created_s,
                             double send_s) {
  ++stats_.poses_created;
  const int n = params_.faults.keep_one_in_n;
  if (n > 1) {
    // The report's c_counter: only when the zero-based counter exceeds N - 2 does a
    // pose get through; the counter then restarts.
    if (counter_ < n - 1) {
      ++counter_;
      ++stats_.poses_suppressed;
      return;
    }
    counter_ = 0;
  }

  // Six unit normals per pose, always drawn in the same order.
  std::normal_distribution<double> unit(0.0, 1.0);
  double z[6];
  for (double& zi : z) zi = unit(noise_rng_);
  const bool variance_bug = params_.faults.noise_std_as_variance;
  const auto scale = [&](double std) { return variance_bug ? std * std : std; };
  const double sp = scale(params_.noise.position_std_m);
  const double sa = scale(params_.noise.attitude_std_rad);
  const double sh = scale(params_.noise.heading_std_rad);

  wire::gs::PoseMsg m;
  m.stamp_gs_us = GsClockUs(b.sample.t_s);
  m.trigger_seq = trigger_seq;
  m.p_ned_m = {b.sample.p_ned_m[0] + sp * z[0], b.sample.p_ned_m[1] + sp * z[1],
               b.sample.p_ned_m[2] + sp * z[2]};
  m.euler_rad = {WrapPi(b.sample.euler_rad[0] + sa * z[3]),
                 std::max(-kPi / 2, std::min(kPi / 2, b.sample.euler_rad[1] + sa * z[4])),
                 WrapPi(b.sample.euler_rad[2] + sh * z[5])};
  m.v_frd_m_s = ToArray(b.v_frd_m_s);
  m.w_frd_rad_s = ToArray(b.w_frd_rad_s);
  wire::gs::Packet packet;
  packet.sequence = ++pose_sequence_;
  packet.body = m;
  Enqueue(created_s, send_s, packet, true);
}

void GroundStation::Enqueue(double created_s, double send_s, const wire::gs::Packet& packet,
                            bool ordered) {
  PacketInFlight p;
  p.ordered = ordered;
  p.created_s = created_s;
  p.send_s = std::max(send_s, created_s);
  p.order = order_++;
  p.bytes = wire::gs::Encode(packet);
  to_send_.push(std::move(p));
}

void GroundStation::OnCortexSample(const CortexSample& sample) {
  const double period_s = 1.0 / params_.sampling.rate_hz;
  const auto instant = [&](uint64_t k) {
    return params_.sampling.phase_s + static_cast<double>(k) * period_s;
  };
  if (params_.mode == GroundStationMode::kPush) {
    // Push: the first fresh sample at or after each instant is taken; instants that
    // passed without any sample are counted as missed.
    if (sample.t_s + kTimeEps >= instant(next_instant_)) {
      ++stats_.samples;
      uint64_t k = next_instant_;
      while (sample.t_s + kTimeEps >= instant(k + 1)) {
        ++k;
        ++stats_.missed_samples;
      }
      next_instant_ = k + 1;
      const Buffered b = Derive(sample);
      MakePose(b, 0, sample.t_s, sample.t_s + params_.link.processing_delay_s);
    }
  } else {
    // Trigger: every sample is derived and buffered; old ones leave the buffer.
    ++stats_.samples;
    buffer_.push_back(Derive(sample));
    while (buffer_.size() > 1 &&
           buffer_.front().sample.t_s < sample.t_s - params_.sampling.trigger_buffer_s) {
      buffer_.pop_front();
    }
    AnswerTriggers();
  }
  SendDue(sample.t_s);
}

// A trigger is decided once a sample at or after its instant exists: the nearest
// buffered sample answers it, sent when the processing delay after the instant (and
// the trigger's own arrival) has passed.
void GroundStation::AnswerTriggers() {
  if (buffer_.empty()) return;
  const double latest_s = buffer_.back().sample.t_s;
  size_t kept = 0;
  for (const PendingTrigger& trig : triggers_) {
    if (latest_s < trig.instant_s) {
      triggers_[kept++] = trig;
      continue;
    }
    const auto after = std::lower_bound(
        buffer_.begin(), buffer_.end(), trig.instant_s,
        [](const Buffered& b, double t) { return b.sample.t_s < t; });
    auto nearest = after;
    if (after == buffer_.end() ||
        (after != buffer_.begin() &&
         trig.instant_s - std::prev(after)->sample.t_s <= after->sample.t_s - trig.instant_s)) {
      nearest = std::prev(after);
    }
    if (std::fabs(nearest->sample.t_s - trig.instant_s) > params_.sampling.trigger_max_mismatch_s) {
      ++stats_.triggers_unanswerable;
      continue;
    }
    const double send_s =
        std::max(trig.arrival_s, trig.instant_s + params_.link.processing_delay_s);
    MakePose(*nearest, trig.sequence, latest_s, send_s);
  }
  triggers_.resize(kept);
}

void GroundStation::OnVehicleBytes(const uint8_t* data, size_t size, double t_s) {
  uplink_packets_.clear();
  uplink_.SetTime(t_s);
  uplink_.Feed(data, size, &uplink_packets_);
  for (const wire::gs::Packet& packet : uplink_packets_) {
    if (const auto* req = std::get_if<wire::gs::TimeSyncRequestMsg>(&packet.body)) {
      // Time-sync service: stamp arrival and departure in the GS clock.
      ++stats_.time_sync_requests;
      const double arrival_s = t_s + TruncatedNormal(uplink_rng_, params_.link.uplink.mean_s,
                                                     params_.link.uplink.std_s);
      const double depart_s = arrival_s + params_.link.turnaround_s;
      wire::gs::Packet reply;
      reply.sequence = packet.sequence;
      reply.body = wire::gs::TimeSyncReplyMsg{req->t1_vehicle_us, GsClockUs(arrival_s),
                                              GsClockUs(depart_s)};
      Enqueue(t_s, depart_s, reply, false);
    } else if (const auto* trig = std::get_if<wire::gs::CameraTriggerMsg>(&packet.body)) {
      ++stats_.triggers;
      const double arrival_s = t_s + TruncatedNormal(uplink_rng_, params_.link.uplink.mean_s,
                                                     params_.link.uplink.std_s);
      const double instant_s =
          static_cast<double>(trig->t_vehicle_us) * 1e-6 - params_.vehicle_clock_offset_s;
      if (params_.mode != GroundStationMode::kTrigger || instant_s > arrival_s + kMaxTriggerLead) {
        ++stats_.triggers_unanswerable;
        continue;
      }
      triggers_.push_back({packet.sequence, instant_s, arrival_s});
    } else {
      ++stats_.unexpected_packets;
    }
  }
  AnswerTriggers();
  SendDue(t_s);
}

// Random outages form a renewal process queried in non-decreasing send time.
bool GroundStation::InOutage(double t_s) {
  for (const auto& [start, end] : outages_) {
    if (t_s >= start && t_s < end) return true;
  }
  const GsLinkParams& l = params_.link;
  if (l.outage_rate_hz <= 0.0) return false;
  if (!outages_started_) {
    next_outage_start_s_ = t_s + Exponential(outage_rng_, 1.0 / l.outage_rate_hz);
    outages_started_ = true;
  }
  while (t_s >= next_outage_start_s_) {
    outage_end_s_ = next_outage_start_s_ + Exponential(outage_rng_, l.outage_mean_s);
    next_outage_start_s_ = outage_end_s_ + Exponential(outage_rng_, 1.0 / l.outage_rate_hz);
  }
  return t_s < outage_end_s_;
}

// Packets whose send time has come get their fate: lost, or a delivery time.
void GroundStation::SendDue(double t_s) {
  while (!to_send_.empty() && to_send_.top().send_s <= t_s) {
    PacketInFlight p = to_send_.top();
    to_send_.pop();
    ++stats_.packets_sent;
    // One drop draw and one delay draw per packet, whatever happens to it.
    const bool lost = std::uniform_real_distribution<double>()(drop_rng_) <
                      params_.link.drop_probability;
    const double delay_s =
        TruncatedNormal(delay_rng_, params_.link.downlink.mean_s, params_.link.downlink.std_s);
    if (InOutage(p.send_s)) {
      ++stats_.dropped_outage;
      continue;
    }
    if (lost) {
      ++stats_.dropped_random;
      continue;
    }
    p.deliver_s = p.send_s + delay_s;
    if (!params_.link.allow_reordering && p.ordered) {
      p.deliver_s = std::max(p.deliver_s, last_delivery_s_);
      last_delivery_s_ = p.deliver_s;
    }
    p.order = order_++;
    in_flight_.push(std::move(p));
  }
}

bool GroundStation::PopDueWithTimeline(double t_s, PacketInFlight* packet) {
  SendDue(t_s);
  if (in_flight_.empty() || in_flight_.top().deliver_s > t_s) return false;
  *packet = in_flight_.top();
  in_flight_.pop();
  ++stats_.delivered;
  return true;
}

bool GroundStation::PopDue(double t_s, std::vector<uint8_t>* packet) {
  PacketInFlight p;
  if (!PopDueWithTimeline(t_s, &p)) return false;
  *packet = std::move(p.bytes);
  return true;
}

double GroundStation::NextEventTime() const {
  double t = std::numeric_limits<double>::infinity();
  if (!to_send_.empty()) t = std::min(t, to_send_.top().send_s);
  if (!in_flight_.empty()) t = std::min(t, in_flight_.top().deliver_s);
  return t;
}

}  // namespace hexsim::groundstation
