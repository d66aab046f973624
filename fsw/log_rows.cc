#include "fsw/log_rows.h"

#include <sstream>
#include <tuple>

namespace hexsim::fsw {

EstimateRow MakeEstimateRow(double t_s, const EstimatorOutput& estimate) {
  static_assert(std::tuple_size<decltype(EstimateRow::x)>::value == kStateDim,
                "estimate.csv has one column per state");
  EstimateRow row;
  row.t_s = t_s;
  for (int i = 0; i < kStateDim; ++i) {
    row.x[i] = estimate.x[i];
    row.P_diag[i] = estimate.P_diag[i];
  }
  row.innov_acc_x = estimate.innov_acc_m_s2[0];
  row.innov_acc_y = estimate.innov_acc_m_s2[1];
  row.cam_age_s = estimate.cam_age_s;
  return row;
}

ControlRow MakeControlRow(double t_s, const TrajectorySample& reference,
                          const AttitudeCommand& command, const ExternControlFields& fields,
                          int frame, FlightMode mode) {
  ControlRow row;
  row.t_s = t_s;
  for (int i = 0; i < 3; ++i) {
    row.ref_p_ned_m[i] = reference.p_ned_m[i];
    row.ref_v_ned_m_s[i] = reference.v_ned_m_s[i];
  }
  row.ref_psi_rad = reference.psi_rad;
  row.thrust_N = command.thrust_N;
  row.phi_cmd_rad = command.phi_rad;
  row.theta_cmd_rad = command.theta_rad;
  row.r_cmd_rad_s = command.r_rad_s;
  row.nick = fields.nick;
  row.roll = fields.roll;
  row.yaw = fields.yaw;
  row.gas = fields.gas;
  row.frame = frame;
  row.mode = ToString(mode);
  return row;
}

CameraRow MakeCameraRow(double t_s, const CameraMeasurement& measurement,
                        const std::string& status) {
  CameraRow row;
  row.t_s = t_s;
  row.seq = measurement.seq;
  row.stamp_gs_s = measurement.stamp_gs_us * 1e-6;
  row.t_img_s = measurement.t_img_s;
  row.delay_s = measurement.has_time ? t_s - measurement.t_img_s : 0.0;
  row.n_m = measurement.p_ned_m[0];
  row.e_m = measurement.p_ned_m[1];
  row.d_m = measurement.p_ned_m[2];
  row.psi_rad = measurement.psi_rad;
  row.status = status;
  return row;
}

std::string FormatStatsLine(const StatsLine& stats) {
  const FcCounters& fc = stats.serial;
  const GsCounters& gs = stats.gs;
  const EstimatorCounters& est = stats.estimator;
  std::ostringstream out;
  out << "D=" << fc.debug_frames << " b=" << fc.extern_sent << " B=" << fc.confirms
      << " B_missing=" << fc.confirms_missing << " B_unexpected=" << fc.confirms_unexpected
      << " d_renewals=" << fc.renewals << " rx_rejected=" << stats.serial_rx_rejected
      << " rx_undecodable=" << stats.serial_rx_undecodable << " poses=" << gs.poses
      << " pose_duplicates=" << gs.duplicates << " pose_no_clock=" << gs.no_time
      << " gs_rejected=" << stats.gs_rejected << " sync_replies=" << gs.sync_replies
      << " gs_clock_steps=" << stats.gs_clock_steps << " triggers=" << gs.triggers
      << " cam_fused=" << est.camera_fused << " cam_gated=" << est.camera_gated
      << " cam_stale=" << est.camera_stale << " imu_hiccups=" << est.imu_hiccups
      << " acc_gated=" << est.acc_gated << " ground_anchors=" << stats.ground_anchors;
  // The Ground Station link's rejects by reason and its peer rules.
  using wire::gs::DecodeStatus;
  for (DecodeStatus status : {DecodeStatus::kUnsigned, DecodeStatus::kBadMac, DecodeStatus::kReplayed,
                              DecodeStatus::kStale, DecodeStatus::kRateLimited, DecodeStatus::kBadCrc}) {
    out << " gs_" << wire::gs::ToString(status) << "=" << stats.gs_decoder.count(status);
  }
  out << " gs_sync_unsolicited=" << gs.sync_unsolicited
      << " gs_newcomers_dropped=" << stats.gs_link.newcomers_dropped
      << " gs_connections_refused=" << stats.gs_link.connections_refused
      << " gs_peer_replacements=" << stats.gs_link.peer_replacements;
  // The offset with 6 decimals, as the other times of the logs.
  if (stats.gs_offset_s) {
    std::ostringstream offset;
    offset.precision(6);
    offset << std::fixed << *stats.gs_offset_s;
    out << " gs_offset_s=" << offset.str();
  }
  return out.str();
}

}  // namespace hexsim::fsw
