// Estimator cost per IMU sample and per delayed camera update, against the goals printed
// with the figures: prediction with 10 sub-steps plus the accelerometer update < 20 us; a
// delayed camera update that replays 0.5 s of 40 Hz IMU < 500 us. Prints Google
// Benchmark figures.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "fsw/estimation/estimator.h"

namespace {

using hexsim::fsw::CameraFix;
using hexsim::fsw::CameraStatus;
using hexsim::fsw::Estimator;
using hexsim::fsw::EstimatorParams;
using hexsim::fsw::ImuSample;
using hexsim::fsw::StateVec;

constexpr double kImuPeriod = 0.025;  // 40 Hz, the report's IMU rate

// A deterministic hover-like IMU stream with seeded noise.
std::vector<ImuSample> MakeImuStream(int n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<ImuSample> out(n);
  for (int k = 0; k < n; ++k) {
    const double t = kImuPeriod * k;
    ImuSample& s = out[k];
    s.t_s = t;
    s.w_body_rad_s << 0.2 * std::cos(2.5 * t) + 0.02 * N(rng),
        0.15 * std::cos(1.7 * t) + 0.02 * N(rng), 0.1 * std::sin(1.2 * t) + 0.02 * N(rng);
    for (int i = 0; i < 6; ++i) s.motors[i] = 138.7 + 2.0 * std::sin(1.9 * t) + N(rng);
    s.f_body_m_s2 << 0.02 * N(rng), 0.02 * N(rng), -9.81 + 0.2 * N(rng);
  }
  return out;
}

Estimator StartedFilter(const EstimatorParams& params, const ImuSample& first) {
  Estimator est(params);
  StateVec x = hexsim::fsw::ConfiguredVehicleAtRest();
  x.head<3>() << 1.5, -0.5, -0.5;
  est.InitializeAt(first, x, params.P0_diag.asDiagonal());
  return est;
}

// One IMU sample: prediction over 25 ms in 10 sub-steps (eq. (17)) + accelerometer update.
void BM_ImuPredictAndAccelUpdate(benchmark::State& state) {
  EstimatorParams params;
  params.substeps = 10;
  const std::vector<ImuSample> stream = MakeImuStream(4096);
  Estimator est = StartedFilter(params, stream[0]);
  std::size_t k = 1;
  double t_offset = 0.0;
  for (auto _ : state) {
    if (k == stream.size()) {  // wrap the stream, keeping time increasing
      k = 1;
      t_offset += kImuPeriod * stream.size();
    }
    ImuSample s = stream[k++];
    s.t_s += t_offset;
    benchmark::DoNotOptimize(est.AddImu(s));
  }
}
BENCHMARK(BM_ImuPredictAndAccelUpdate)->Unit(benchmark::kMicrosecond);

// A camera fix 0.5 s old: rewind, fuse, replay 20 IMU intervals with their updates.
void BM_DelayedCameraReplay05s(benchmark::State& state) {
  EstimatorParams params;
  params.substeps = 10;
  params.max_delay_s = 0.6;
  const std::vector<ImuSample> stream = MakeImuStream(64);
  Estimator base = StartedFilter(params, stream[0]);
  for (int k = 1; k < 41; ++k) base.AddImu(stream[k]);
  CameraFix fix;
  fix.t_img_s = base.time_s() - 0.5;
  fix.p_ned_m << 1.5, -0.5, -0.5;
  std::size_t replayed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Estimator est = base;  // the same starting point for every iteration
    state.ResumeTiming();
    const CameraStatus st = est.AddCamera(fix);
    benchmark::DoNotOptimize(st);
    replayed = est.history_size();
  }
  state.counters["imu_records_in_buffer"] = static_cast<double>(replayed);
}
BENCHMARK(BM_DelayedCameraReplay05s)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("ekf_bench goals: BM_ImuPredictAndAccelUpdate < 20 us, "
              "BM_DelayedCameraReplay05s < 500 us (40 Hz IMU, 10 sub-steps)\n");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
