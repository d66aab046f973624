#include "fsw/gs_client.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"
#include "bridge/wire/socket.h"

namespace hexsim::fsw {
namespace {

namespace gs = wire::gs;

// Poses remembered for duplicate detection, and triggers awaiting their pose.
constexpr size_t kRecentPoses = 64;
constexpr size_t kRecentTriggers = 64;

int64_t ToUs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

gs::TimeSyncParams SyncParams(const CameraConfig& camera) {
  gs::TimeSyncParams params;
  params.min_exchanges = static_cast<size_t>(camera.time_sync_min_exchanges);
  params.window_size = std::max(params.window_size, params.min_exchanges);
  params.step_cusum_threshold = camera.time_sync_step_threshold;
  return params;
}

// The counters a RejectReport line tells, with their names.
constexpr gs::DecodeStatus kReported[] = {gs::DecodeStatus::kUnsigned, gs::DecodeStatus::kBadMac,
                                          gs::DecodeStatus::kReplayed, gs::DecodeStatus::kStale,
                                          gs::DecodeStatus::kRateLimited};

}  // namespace

wire::gs::LinkGuardParams LinkGuardOf(const GsLinkConfig& link) {
  wire::gs::LinkGuardParams guard;
  guard.verifier.stale_window_s = link.stale_window_s;
  guard.max_packets_per_s = link.max_packets_per_s;
  guard.max_packets_burst = link.max_packets_burst;
  guard.max_bytes_per_drain = static_cast<size_t>(link.max_bytes_per_drain);
  guard.listen.max_pending = static_cast<size_t>(link.max_pending_connections);
  guard.listen.pending_timeout_s = link.pending_timeout_s;
  guard.listen.max_accepts_per_s = link.max_accepts_per_s;
  guard.listen.accept_burst = link.accept_burst;
  return guard;
}

GsClient::GsClient(const std::string& url, const CameraConfig& camera, const GsLinkConfig& link,
                   const std::optional<wire::gs::SigningKey>& key)
    : GsClient(std::make_unique<ChannelTransport>(url, key ? &*key : nullptr,
                                                  static_cast<uint8_t>(link.link_id), LinkGuardOf(link)),
               camera, link) {
  live_ = static_cast<ChannelTransport*>(transport_.get());
}

GsClient::GsClient(std::unique_ptr<GsTransport> transport, const CameraConfig& camera,
                   const GsLinkConfig& link)
    : camera_(camera), link_(link), transport_(std::move(transport)), time_sync_(SyncParams(camera)) {
  HEXSIM_CHECK(transport_ != nullptr);
}

void GsClient::UseLockstepByteCount(const wire::SimClockReader* clock) {
  HEXSIM_CHECK(live_ != nullptr);
  live_->UseLockstepByteCount(clock);
}

std::optional<std::string> GsClient::RejectReport(double t_s) {
  std::vector<uint64_t> now;
  std::vector<std::string> names;
  for (gs::DecodeStatus status : kReported) {
    now.push_back(decoder_stats().count(status));
    names.push_back(gs::ToString(status));
  }
  now.push_back(counters_.sync_unsolicited);
  names.push_back("sync_unsolicited");
  now.push_back(link_stats().newcomers_dropped);
  names.push_back("newcomers_dropped");
  now.push_back(link_stats().connections_refused);
  names.push_back("connections_refused");
  if (reported_.empty()) reported_.assign(now.size(), 0);
  if (now == reported_ || t_s - last_report_t_s_ < link_.report_period_s) return std::nullopt;
  std::string line = "rejected since the last report:";
  for (size_t i = 0; i < now.size(); ++i) {
    if (now[i] != reported_[i]) line += " " + names[i] + "=" + std::to_string(now[i] - reported_[i]);
  }
  reported_ = now;
  last_report_t_s_ = t_s;
  return line;
}

std::string GsClient::connect_url() const { return transport_->connect_url(); }

bool GsClient::has_clock_offset() const {
  return camera_.clock_offset == CameraConfig::ClockOffset::kFixed || time_sync_.valid();
}

double GsClient::offset_s(double t_s) const {
  if (camera_.clock_offset == CameraConfig::ClockOffset::kFixed) return camera_.fixed_offset_s;
  return time_sync_.OffsetAt(ToUs(t_s));
}

int64_t GsClient::VehicleToGsUs(int64_t t_vehicle_us) const {
  if (camera_.clock_offset == CameraConfig::ClockOffset::kFixed) {
    return t_vehicle_us + ToUs(camera_.fixed_offset_s);
  }
  return time_sync_.VehicleToGsUs(t_vehicle_us);
}

double GsClient::GsToVehicleS(int64_t stamp_gs_us) const {
  if (camera_.clock_offset == CameraConfig::ClockOffset::kFixed) {
    return (stamp_gs_us - ToUs(camera_.fixed_offset_s)) * 1e-6;
  }
  return time_sync_.GsToVehicleUs(stamp_gs_us) * 1e-6;
}

void GsClient::Drain(double t_s, std::vector<CameraMeasurement>* out) {
  scratch_.clear();
  transport_->Receive(t_s, &scratch_);
  for (const gs::Packet& packet : scratch_) {
    // Time-sync replies: t4 is the vehicle time at which they are processed.
    if (const auto* reply = std::get_if<gs::TimeSyncReplyMsg>(&packet.body)) {
      // Only the answer to a request still outstanding counts (its sequence and t1).
      const auto request = std::find_if(
          outstanding_sync_.begin(), outstanding_sync_.end(), [&](const auto& entry) {
            return entry.first == packet.sequence && entry.second == reply->t1_vehicle_us;
          });
      if (request == outstanding_sync_.end()) {
        ++counters_.sync_unsolicited;
        continue;
      }
      outstanding_sync_.erase(request);
      if (time_sync_.AddReply(*reply, ToUs(t_s))) {
        ++counters_.sync_replies;
      } else {
        ++counters_.sync_rejected;
      }
      continue;
    }
    const auto* pose = std::get_if<gs::PoseMsg>(&packet.body);
    if (!pose) {
      ++counters_.unexpected;
      continue;
    }
    ++counters_.poses;
    CameraMeasurement m;
    m.seq = packet.sequence;
    m.stamp_gs_us = pose->stamp_gs_us;
    m.p_ned_m = Eigen::Vector3d(pose->p_ned_m[0], pose->p_ned_m[1], pose->p_ned_m[2]);
    m.psi_rad = pose->euler_rad[2];
    // A sequence number seen before is a duplicate (the link repeated the packet).
    m.duplicate = std::find(recent_pose_seqs_.begin(), recent_pose_seqs_.end(), m.seq) !=
                  recent_pose_seqs_.end();
    if (m.duplicate) {
      ++counters_.duplicates;
    } else {
      recent_pose_seqs_.push_back(m.seq);
      if (recent_pose_seqs_.size() > kRecentPoses) recent_pose_seqs_.pop_front();
    }
    // The picture instant: a trigger's own vehicle time when the pose answers one of
    // ours, else the stamp mapped through the clock offset.
    const auto trigger = std::find_if(triggers_.begin(), triggers_.end(), [&](const auto& entry) {
      return pose->trigger_seq != 0 && entry.first == pose->trigger_seq;
    });
    if (trigger != triggers_.end()) {
      m.has_time = true;
      m.t_img_s = trigger->second * 1e-6;
    } else if (has_clock_offset()) {
      m.has_time = true;
      m.t_img_s = GsToVehicleS(pose->stamp_gs_us);
    } else {
      ++counters_.no_time;
    }
    out->push_back(m);
  }
}

bool GsClient::SendPacket(double t_s, const gs::Packet& packet) {
  if (!transport_->connected()) return false;
  if (!transport_->Send(t_s, packet)) {
    ++counters_.send_failures;
    return false;
  }
  return true;
}

int GsClient::SendDue(double t_s) {
  int sent = 0;
  const int64_t t_us = ToUs(t_s);
  // Time-sync requests (estimate mode only): one per call until the estimate is valid,
  // so that camera fixes become usable within a fraction of a second; then periodic.
  if (camera_.clock_offset == CameraConfig::ClockOffset::kEstimate &&
      (!sync_sent_ || !time_sync_.valid() || t_s - last_sync_t_s_ >= camera_.time_sync_period_s) &&
      transport_->connected()) {
    gs::Packet packet{next_sync_seq_, gs::TimeSyncRequestMsg{t_us}};
    if (SendPacket(t_s, packet)) {
      outstanding_sync_.emplace_back(next_sync_seq_, t_us);
      while (outstanding_sync_.size() > static_cast<size_t>(link_.time_sync_outstanding)) {
        outstanding_sync_.pop_front();
      }
      ++next_sync_seq_;
      ++counters_.sync_requests;
      ++sent;
      sync_sent_ = true;
      last_sync_t_s_ = t_s;
    }
  }
  // Camera triggers at the configured rate (trigger mode).
  if (camera_.mode == CameraConfig::Mode::kTrigger &&
      (!trigger_sent_ || t_s >= next_trigger_t_s_ - 1e-9) &&
      transport_->connected()) {
    gs::CameraTriggerMsg trigger;
    trigger.t_vehicle_us = t_us;
    trigger.t_gs_us = has_clock_offset() ? VehicleToGsUs(t_us) : gs::kUnknownTime;
    gs::Packet packet{next_trigger_seq_, trigger};
    if (SendPacket(t_s, packet)) {
      triggers_.emplace_back(next_trigger_seq_, t_us);
      if (triggers_.size() > kRecentTriggers) triggers_.pop_front();
      ++next_trigger_seq_;
      ++counters_.triggers;
      ++sent;
      // Keep the configured rate on average: the next trigger is due one period after
      // this one was due, unless the link was silent for longer than a period.
      const double period_s = 1.0 / camera_.rate_hz;
      next_trigger_t_s_ = trigger_sent_ ? next_trigger_t_s_ + period_s : t_s + period_s;
      if (next_trigger_t_s_ <= t_s) next_trigger_t_s_ = t_s + period_s;
      trigger_sent_ = true;
    }
  }
  return sent;
}

}  // namespace hexsim::fsw
