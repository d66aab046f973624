// Tests of fsw/logging.cc: the CSV columns of docs/run_outputs.md and the flush rule.
#include "fsw/logging.h"
#include "test/scratch_dir.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hexsim::fsw {
namespace {

// Reads the file's lines as they are on disk now.
std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

size_t Columns(const std::string& line) {
  size_t n = 1;
  for (char c : line) n += c == ',';
  return n;
}

TEST(LoggingTest, HeadersAreTheDocumentedColumns) {
  // The exact column lists of docs/run_outputs.md.
  EXPECT_STREQ(RunLog::EstimateHeader(),
               "t_s,n_m,e_m,d_m,u_m_s,v_m_s,w_m_s,phi_rad,theta_rad,psi_rad,bx_rad_s,by_rad_s,"
               "bz_rad_s,thrust_scale,acc_bias_x_m_s2,acc_bias_y_m_s2,P_n,P_e,P_d,P_u,P_v,P_w,P_phi,P_theta,P_psi,P_bx,P_by,P_bz,"
               "P_thrust_scale,P_acc_bias_x,P_acc_bias_y,innov_acc_x,innov_acc_y,cam_age_s");
  EXPECT_STREQ(RunLog::ControlHeader(),
               "t_s,ref_n_m,ref_e_m,ref_d_m,ref_vn_m_s,ref_ve_m_s,ref_vd_m_s,ref_psi_rad,"
               "thrust_N,phi_cmd_rad,theta_cmd_rad,r_cmd_rad_s,nick,roll,yaw,gas,frame,mode");
  EXPECT_STREQ(RunLog::CameraHeader(),
               "t_s,seq,stamp_gs_s,t_img_s,delay_s,n_m,e_m,d_m,psi_rad,status");
  // The documentation itself still lists the same names.
  std::ifstream doc(std::string(HEXSIM_SOURCE_DIR) + "/docs/run_outputs.md");
  std::stringstream text;
  text << doc.rdbuf();
  for (const char* name : {"innov_acc_x", "cam_age_s", "ref_vd_m_s", "r_cmd_rad_s", "stamp_gs_s",
                           "t_img_s", "delay_s", "frame, mode"}) {
    EXPECT_NE(text.str().find(name), std::string::npos) << name;
  }
}

TEST(LoggingTest, RowsHaveOneValuePerColumn) {
  const std::string dir = scratch::NewDir("hexfsw_logging_test") + "/nested/run";
  {
    RunLog log(dir, RunLogParams{});
    EstimateRow e;
    e.t_s = 1.25;
    e.x[0] = 1.5;
    e.P_diag[11] = 1e-7;
    e.cam_age_s = 0.3;
    log.Estimate(e);
    ControlRow c;
    c.t_s = 1.25;
    c.ref_p_ned_m = {1.5, -0.5, -0.5};
    c.gas = 139;
    c.frame = 7;
    c.mode = "hover";
    log.Control(c);
    CameraRow cam;
    cam.t_s = 1.25;
    cam.seq = 12;
    cam.t_img_s = 0.95;
    cam.delay_s = 0.3;
    cam.status = "fused";
    log.Camera(cam);
    log.Event(1.25, EventLevel::kWarn, "test", "a warning");
    log.Event(1.5, EventLevel::kError, "test", "what(): line one\nline two");
  }
  const auto estimate = Lines(dir + "/estimate.csv");
  ASSERT_EQ(estimate.size(), 2u);
  EXPECT_EQ(Columns(estimate[1]), Columns(estimate[0]));
  EXPECT_EQ(estimate[1].substr(0, 13), "1.250000,1.5,");
  const auto control = Lines(dir + "/control.csv");
  ASSERT_EQ(control.size(), 2u);
  EXPECT_EQ(Columns(control[1]), Columns(control[0]));
  EXPECT_NE(control[1].find(",139,7,hover"), std::string::npos) << control[1];
  const auto camera = Lines(dir + "/camera.csv");
  ASSERT_EQ(camera.size(), 2u);
  EXPECT_EQ(Columns(camera[1]), Columns(camera[0]));
  EXPECT_EQ(camera[1].substr(0, 12), "1.250000,12,");
  EXPECT_NE(camera[1].find(",fused"), std::string::npos);
  const auto events = Lines(dir + "/events.log");
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0], "1.250000 WARN test: a warning");
  // A message with a newline stays one line.
  EXPECT_EQ(events[1], "1.500000 ERROR test: what(): line one\\x0Aline two");
}

TEST(LoggingTest, FlushedWithinOnePeriodOfVehicleTime) {
  // GIVEN a log flushed every 0.5 s of vehicle time
  const std::string dir = scratch::NewDir("hexfsw_logging_test");
  RunLog log(dir, RunLogParams{});
  EstimateRow row;
  // WHEN rows arrive at 40 Hz for 0.4 s, the file may still lag
  for (int i = 0; i < 16; ++i) {
    row.t_s = 10.0 + i * 0.025;
    log.Estimate(row);
  }
  // THEN once 0.5 s have passed since the first row everything is on disk
  row.t_s = 10.5;
  log.Estimate(row);
  EXPECT_EQ(Lines(dir + "/estimate.csv").size(), 1u + 17u);
  // AND events.log is on disk after every line
  log.Event(10.5, EventLevel::kInfo, "test", "one");
  EXPECT_EQ(Lines(dir + "/events.log").size(), 1u);
  // AND Flush() writes everything at once
  row.t_s = 10.6;
  log.Estimate(row);
  log.Flush();
  EXPECT_EQ(Lines(dir + "/estimate.csv").size(), 1u + 18u);
}

TEST(LoggingTest, UnwritableDirectoryIsAClearError) {
  try {
    RunLog log("/proc/hexfsw_cannot_be_here", RunLogParams{});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/hexfsw_cannot_be_here"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hexsim::fsw
