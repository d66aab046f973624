// Tests of fsw/log_rows.cc: rows and the stats line built from plain values.
#include "fsw/log_rows.h"

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

TEST(LogRowsTest, EstimateRowTakesStateCovarianceInnovationsAndCameraAge) {
  // GIVEN an estimate with every entry distinct
  EstimatorOutput estimate;
  estimate.initialized = true;
  for (int i = 0; i < 12; ++i) {
    estimate.x[i] = 1.0 + i;
    estimate.P_diag[i] = 0.01 * (i + 1);
  }
  estimate.innov_acc_m_s2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  estimate.cam_age_s = 0.125;
  // WHEN its row is built for the frame at 4.5 s
  const EstimateRow row = MakeEstimateRow(4.5, estimate);
  // THEN it has the frame time, the state and diagonal in order, the body x and y
  // innovations (z is not logged) and the camera age
  EXPECT_EQ(row.t_s, 4.5);
  EXPECT_EQ(row.x[0], 1.0);
  EXPECT_EQ(row.x[11], 12.0);
  EXPECT_EQ(row.P_diag[0], 0.01);
  EXPECT_EQ(row.P_diag[11], 0.12);
  EXPECT_EQ(row.innov_acc_x, 0.1);
  EXPECT_EQ(row.innov_acc_y, -0.2);
  EXPECT_EQ(row.cam_age_s, 0.125);
}

TEST(LogRowsTest, ControlRowTakesReferenceCommandFieldsFrameAndMode) {
  // GIVEN a tracked reference, the SI command and the ExternControl fields sent
  TrajectorySample reference;
  reference.p_ned_m = Eigen::Vector3d(1.0, 2.0, -1.5);
  reference.v_ned_m_s = Eigen::Vector3d(0.1, 0.2, 0.3);
  reference.a_ned_m_s2 = Eigen::Vector3d(9.0, 9.0, 9.0);  // not logged
  reference.psi_rad = 0.7;
  AttitudeCommand command;
  command.thrust_N = 19.6;
  command.phi_rad = 0.02;
  command.theta_rad = -0.03;
  command.r_rad_s = 0.05;
  const ExternControlFields fields{4, -6, 2, 139};
  // WHEN the row is built
  const ControlRow row = MakeControlRow(7.25, reference, command, fields, 42, FlightMode::kTrack);
  // THEN every column has its value, and the mode is named as in control.csv
  EXPECT_EQ(row.t_s, 7.25);
  EXPECT_EQ(row.ref_p_ned_m, (std::array<double, 3>{1.0, 2.0, -1.5}));
  EXPECT_EQ(row.ref_v_ned_m_s, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(row.ref_psi_rad, 0.7);
  EXPECT_EQ(row.thrust_N, 19.6);
  EXPECT_EQ(row.phi_cmd_rad, 0.02);
  EXPECT_EQ(row.theta_cmd_rad, -0.03);
  EXPECT_EQ(row.r_cmd_rad_s, 0.05);
  EXPECT_EQ(row.nick, 4);
  EXPECT_EQ(row.roll, -6);
  EXPECT_EQ(row.yaw, 2);
  EXPECT_EQ(row.gas, 139);
  EXPECT_EQ(row.frame, 42);
  EXPECT_EQ(row.mode, "track");
}

TEST(LogRowsTest, CameraRowHasTheDelayOnlyWithAVehicleTime) {
  // GIVEN a pose stamped 12.5 s in the Ground Station clock, taken at 10.0 s vehicle time
  CameraMeasurement m;
  m.seq = 17;
  m.stamp_gs_us = 12500000;
  m.has_time = true;
  m.t_img_s = 10.0;
  m.p_ned_m = Eigen::Vector3d(0.5, -0.25, -1.0);
  m.psi_rad = 0.3;
  // WHEN it is processed at 10.25 s
  const CameraRow row = MakeCameraRow(10.25, m, "fused");
  // THEN the row has its stamp in seconds, its delay and the measurement
  EXPECT_EQ(row.t_s, 10.25);
  EXPECT_EQ(row.seq, 17u);
  EXPECT_EQ(row.stamp_gs_s, 12.5);
  EXPECT_EQ(row.t_img_s, 10.0);
  EXPECT_EQ(row.delay_s, 0.25);
  EXPECT_EQ(row.n_m, 0.5);
  EXPECT_EQ(row.e_m, -0.25);
  EXPECT_EQ(row.d_m, -1.0);
  EXPECT_EQ(row.psi_rad, 0.3);
  EXPECT_EQ(row.status, "fused");
  // AND without a vehicle time (no clock offset yet) the delay is 0
  m.has_time = false;
  EXPECT_EQ(MakeCameraRow(10.25, m, "no_clock").delay_s, 0.0);
}

TEST(LogRowsTest, StatsLineListsEveryCounterAndTheOffsetWhenKnown) {
  // GIVEN counters with distinct values
  StatsLine stats;
  stats.serial.debug_frames = 400;
  stats.serial.extern_sent = 399;
  stats.serial.confirms = 398;
  stats.serial.confirms_missing = 1;
  stats.serial.confirms_unexpected = 2;
  stats.serial.renewals = 9;
  stats.serial_rx_rejected = 3;
  stats.serial_rx_undecodable = 4;
  stats.gs.poses = 100;
  stats.gs.duplicates = 5;
  stats.gs.no_time = 6;
  stats.gs_rejected = 7;
  stats.gs.sync_replies = 30;
  stats.gs_clock_steps = 8;
  stats.gs.triggers = 11;
  stats.estimator.camera_fused = 90;
  stats.estimator.camera_gated = 12;
  stats.estimator.camera_stale = 13;
  stats.estimator.imu_hiccups = 14;
  stats.estimator.acc_gated = 15;
  stats.ground_anchors = 16;
  using wire::gs::DecodeStatus;
  const auto reject = [&](DecodeStatus status, uint64_t n) {
    stats.gs_decoder.rejected[static_cast<size_t>(status)] = n;
  };
  reject(DecodeStatus::kUnsigned, 17);
  reject(DecodeStatus::kBadMac, 18);
  reject(DecodeStatus::kReplayed, 19);
  reject(DecodeStatus::kStale, 20);
  reject(DecodeStatus::kRateLimited, 21);
  reject(DecodeStatus::kBadCrc, 22);
  stats.gs.sync_unsolicited = 23;
  stats.gs_link.newcomers_dropped = 24;
  stats.gs_link.connections_refused = 25;
  stats.gs_link.peer_replacements = 26;
  // WHEN the line is formatted without and with a known clock offset
  const std::string without = FormatStatsLine(stats);
  stats.gs_offset_s = -0.0113154;
  const std::string with = FormatStatsLine(stats);
  // THEN every counter is there by name, in the documented order
  const std::string expected =
      "D=400 b=399 B=398 B_missing=1 B_unexpected=2 d_renewals=9 rx_rejected=3 "
      "rx_undecodable=4 poses=100 pose_duplicates=5 pose_no_clock=6 gs_rejected=7 "
      "sync_replies=30 gs_clock_steps=8 triggers=11 cam_fused=90 cam_gated=12 cam_stale=13 "
      "imu_hiccups=14 acc_gated=15 ground_anchors=16 gs_unsigned=17 gs_bad_mac=18 "
      "gs_replayed=19 gs_stale=20 gs_rate_limited=21 gs_bad_crc=22 gs_sync_unsolicited=23 "
      "gs_newcomers_dropped=24 gs_connections_refused=25 gs_peer_replacements=26";
  EXPECT_EQ(without, expected);
  // AND the offset follows with six decimals
  EXPECT_EQ(with, expected + " gs_offset_s=-0.011315");
}

}  // namespace
}  // namespace hexsim::fsw
