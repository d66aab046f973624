// The report's Section IV findings and the closed-loop hover requirement, reproduced by
// flying the scenarios in scenarios/paper/ with the built hexsim and hexfsw binaries and
// reading each run's metrics.json (and, for the noise bug, camera.csv against
// truth.csv). Every figure compared is printed so that a failing bound shows the values.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bridge/wire/constants.h"
#include "sim/app/csv_table.h"

namespace hexsim::app {
namespace {

namespace fs = std::filesystem;

// One finished flight: its run directory and metrics.json.
struct Flight {
  std::string dir;
  nlohmann::json metrics;
};

// Runs scenarios/paper/<name>.yaml into a fresh directory under the test's build
// directory (HEXSIM_PAPER_RUNS_DIR, so two checkouts' suites never share one), one per
// test (ctest runs the tests in parallel), and returns its metrics;
// fails the test when hexsim does not exit 0.
Flight Fly(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path out = fs::path(HEXSIM_PAPER_RUNS_DIR) /
                       (test != nullptr ? test->name() : "none") / name;
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const std::string scenario = std::string(HEXSIM_SOURCE_DIR) + "/scenarios/paper/" + name + ".yaml";
  const std::string command = std::string("'") + HEXSIM_BIN_DIR + "/hexsim' run '" + scenario +
                              "' --out '" + out.string() + "' > '" + out.string() + ".log' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << name << ": hexsim run failed (status " << status << "), see " << out.string() << ".log";
  Flight flight;
  flight.dir = out.string();
  std::ifstream in(out / "metrics.json");
  if (!in) {
    ADD_FAILURE() << name << ": no metrics.json in " << out.string();
    return flight;
  }
  in >> flight.metrics;
  return flight;
}

// Flies several scenarios at once (each run is a hexsim/hexfsw pair in lockstep).
std::map<std::string, Flight> FlyAll(const std::vector<std::string>& names) {
  std::map<std::string, std::future<Flight>> pending;
  for (const std::string& n : names) pending[n] = std::async(std::launch::async, Fly, n);
  std::map<std::string, Flight> flights;
  for (auto& [n, f] : pending) flights[n] = f.get();
  return flights;
}

// A metric such as ("estimation", "n", "std"); NaN when absent.
double Metric(const Flight& f, const char* group, const char* state, const char* stat) {
  const nlohmann::json& m = f.metrics;
  if (!m.contains(group) || !m[group].contains(state) || !m[group][state].contains(stat) ||
      !m[group][state][stat].is_number()) {
    return std::nan("");
  }
  return m[group][state][stat].get<double>();
}

double EstStd(const Flight& f, const char* s) { return Metric(f, "estimation", s, "std"); }

// A counter from metrics.json "counts"; NaN when absent.
double Count(const Flight& f, const char* name) {
  const nlohmann::json& m = f.metrics;
  if (!m.contains("counts") || !m["counts"].contains(name) || !m["counts"][name].is_number()) {
    return std::nan("");
  }
  return m["counts"][name].get<double>();
}

// Measured camera noise: standard deviation of (camera.csv pose - truth.csv pose) at the
// Ground Station stamp, which is simulation time because the scenarios give the Ground
// Station clock no offset or drift. Index 0-2: n, e, d [m]; 3: psi [rad].
std::vector<double> MeasuredCameraNoiseStd(const std::string& dir) {
  const CsvTable camera = CsvTable::Read(dir + "/camera.csv");
  const CsvTable truth = CsvTable::Read(dir + "/truth.csv");
  const std::vector<double>& t_truth = truth.Column("t_s");
  const std::vector<double>& stamp = camera.Column("stamp_gs_s");
  const char* cam_cols[] = {"n_m", "e_m", "d_m", "psi_rad"};
  const char* truth_cols[] = {"n_m", "e_m", "d_m", "psi_rad"};
  std::vector<double> result;
  for (int k = 0; k < 4; ++k) {
    const std::vector<double>& c = camera.Column(cam_cols[k]);
    const std::vector<double>& t = truth.Column(truth_cols[k]);
    double sum = 0.0, sum_sq = 0.0;
    size_t n = 0, hint = 0;
    for (size_t i = 0; i < stamp.size(); ++i) {
      if (stamp[i] < t_truth.front() || stamp[i] > t_truth.back()) continue;
      double e = c[i] - Interpolate(t_truth, t, stamp[i], &hint);
      if (k == 3) e = std::remainder(e, 2.0 * kPi);
      sum += e;
      sum_sq += e * e;
      ++n;
    }
    const double mean = n ? sum / n : 0.0;
    result.push_back(n ? std::sqrt(std::max(0.0, sum_sq / n - mean * mean)) : std::nan(""));
  }
  return result;
}

constexpr const char* kPosition[] = {"n", "e", "d"};

// Fig. 3-5: handled delay close to no delay, clearly better than the unhandled delay.
// "Close": each of n, e, d std at most 2x the no-delay value (the report: "visibly
// worse than when there is no delay"). "Clearly better": the unhandled delay's std at
// least 3x the handled one on every axis (unhandled, the estimate diverges).
TEST(PaperFindings, DelayHandledIsCloseToNoDelayAndBeatsUnhandled) {
  auto f = FlyAll({"fig3_no_delay", "fig4_delay_unhandled", "fig5_delay_handled"});
  for (const char* s : kPosition) {
    const double none = EstStd(f["fig3_no_delay"], s);
    const double unhandled = EstStd(f["fig4_delay_unhandled"], s);
    const double handled = EstStd(f["fig5_delay_handled"], s);
    std::printf("delay %s std: no delay %.4f  handled %.4f  unhandled %.4f m\n", s, none,
                handled, unhandled);
    EXPECT_LT(handled, 2.0 * none) << s;
    EXPECT_GT(unhandled, 3.0 * handled) << s;
  }
}

// Tables I and III: the 10 Hz camera gives a smaller n, e, d error std than 2 Hz.
TEST(PaperFindings, TenHertzCameraBeatsTwoHertz) {
  auto f = FlyAll({"table1_hover_2hz", "table3_hover_10hz"});
  for (const char* s : kPosition) {
    const double two = EstStd(f["table1_hover_2hz"], s);
    const double ten = EstStd(f["table3_hover_10hz"], s);
    std::printf("camera rate %s std: 2 Hz %.4f  10 Hz %.4f m\n", s, two, ten);
    EXPECT_LT(ten, 0.9 * two) << s;
  }
}

// Section II-C2: the rotor-drag IMU update estimates u and v better than the
// traditional rotated-gravity one, by at least a factor 1.5 in RMS, on the same flight.
TEST(PaperFindings, RotorDragAccelModelBeatsTraditionalInUV) {
  auto f = FlyAll({"rotor_drag_vs_traditional_rotor_drag", "rotor_drag_vs_traditional_traditional"});
  for (const char* s : {"u", "v"}) {
    const double drag = Metric(f["rotor_drag_vs_traditional_rotor_drag"], "estimation", s, "rms");
    const double trad = Metric(f["rotor_drag_vs_traditional_traditional"], "estimation", s, "rms");
    std::printf("accel model %s rms: rotor drag %.4f  traditional %.4f m/s\n", s, drag, trad);
    EXPECT_LT(1.5 * drag, trad) << s;
  }
}

// The c_counter bug (1 of 5 packets kept at 10 Hz) behaves like the 2 Hz camera: every
// n, e, d std within a factor 1.6 of Table I's flight, and the fused camera count close
// to one fifth of the 10 Hz flight's.
TEST(PaperFindings, OneInFiveBugBehavesLikeTwoHertz) {
  auto f = FlyAll({"bug_counter_1of5", "table1_hover_2hz", "table3_hover_10hz"});
  for (const char* s : kPosition) {
    const double bug = EstStd(f["bug_counter_1of5"], s);
    const double two = EstStd(f["table1_hover_2hz"], s);
    const double ten = EstStd(f["table3_hover_10hz"], s);
    std::printf("1-of-5 bug %s std: bug %.4f  2 Hz %.4f  10 Hz %.4f m\n", s, bug, two, ten);
    EXPECT_LT(bug, 1.6 * two) << s;
    EXPECT_GT(bug, two / 1.6) << s;
  }
  const double fused_bug = Count(f["bug_counter_1of5"], "camera_fused");
  const double fused_two = Count(f["table1_hover_2hz"], "camera_fused");
  const double fused_ten = Count(f["table3_hover_10hz"], "camera_fused");
  std::printf("camera fixes fused: bug %.0f  2 Hz %.0f  10 Hz %.0f\n", fused_bug, fused_two,
              fused_ten);
  EXPECT_NEAR(fused_bug / fused_two, 1.0, 0.1);
  EXPECT_NEAR(fused_bug / fused_ten, 0.2, 0.03);
}

// Section IV's noise bug: the unit noise scaled by the variance gives 0.0004 m and
// 0.000289 rad instead of 0.02 m and 0.017 rad (measured from camera.csv against
// truth.csv), and the estimation error of n, e, d shrinks.
TEST(PaperFindings, VarianceBugShrinksInjectedNoise) {
  auto f = FlyAll({"bug_variance_noise", "table3_hover_10hz"});
  const std::vector<double> bug = MeasuredCameraNoiseStd(f["bug_variance_noise"].dir);
  const std::vector<double> good = MeasuredCameraNoiseStd(f["table3_hover_10hz"].dir);
  for (int k = 0; k < 3; ++k) {
    std::printf("camera noise %s std: correct %.5f  variance bug %.6f m\n", kPosition[k],
                good[k], bug[k]);
    EXPECT_NEAR(good[k], 0.02, 0.004) << kPosition[k];
    EXPECT_NEAR(bug[k], 0.0004, 0.0001) << kPosition[k];
  }
  std::printf("camera noise psi std: correct %.5f  variance bug %.6f rad\n", good[3], bug[3]);
  EXPECT_NEAR(good[3], 0.017, 0.003);
  EXPECT_NEAR(bug[3], 0.000289, 0.0001);
  for (const char* s : kPosition) {
    const double e_bug = EstStd(f["bug_variance_noise"], s);
    const double e_good = EstStd(f["table3_hover_10hz"], s);
    std::printf("estimation %s std: correct noise %.4f  variance bug %.4f m\n", s, e_good, e_bug);
    EXPECT_LT(e_bug, 0.7 * e_good) << s;
  }
}

// Closed-loop control: hovering with the 10 Hz camera and realistic noise, the tracking
// error has |mean| < 5 cm and std < 5 cm on every axis.
TEST(PaperFindings, TenHertzHoverHoldsWithinFiveCentimetres) {
  const Flight f = Fly("table3_hover_10hz");
  for (const char* s : kPosition) {
    const double mean = Metric(f, "tracking", s, "mean");
    const double std = Metric(f, "tracking", s, "std");
    std::printf("hover tracking %s: mean %+.4f std %.4f m\n", s, mean, std);
    EXPECT_LT(std::fabs(mean), 0.05) << s;
    EXPECT_LT(std, 0.05) << s;
  }
}

}  // namespace
}  // namespace hexsim::app
