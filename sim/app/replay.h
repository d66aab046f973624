// The offline estimator on a recorded flight (`hexsim replay`, docs/replay.md): the
// camera packets of a flight's inputs.log made again from its MoCap record (mocap.csv)
// through the Ground Station stage, at another rate, delay, noise or bug setting, and
// spliced into the recorded serial stream for `hexfsw --replay`.
//
// The splice keeps every record of the flight but the pose packets: the serial bytes,
// the clock readings, the connection states and the time-sync replies stay as they
// were, so hexfsw maps the new poses' Ground Station stamps to its clock with the
// offset estimate it made in flight. Each new pose goes into the first Ground Station
// receive at or after its delivery time, as the flight's lockstep delivered them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/groundstation/ground_station.h"

namespace hexsim::app {

/// How the camera packets are made again.
struct CameraResynthesisParams {
  groundstation::GroundStationParams stage;  ///< the Ground Station stage's settings (push mode)
  /// The stage's clock steps (a scenario's gs_clock_step faults): (time on the stage's
  /// time axis [s], step [s]), in time order.
  std::vector<std::pair<double, double>> clock_steps;
  /// The MoCap record's time minus hexfsw's clock [s]: 0 for a lockstep run (both are
  /// sim time); for a real flight hexgs's clock minus the vehicle's.
  double mocap_minus_fsw_s = 0.0;
};

/// What a splice did.
struct SpliceCounts {
  uint64_t receives = 0;        ///< Ground Station receives in the record
  uint64_t poses_dropped = 0;   ///< recorded pose packets taken out
  uint64_t poses_added = 0;     ///< poses made again and put in
  uint64_t poses_left_over = 0; ///< made but due after the record's last receive
  uint64_t other_kept = 0;      ///< other packets (time-sync replies) kept
};

/// Reads mocap.csv (bridge/groundstation/mocap_csv.h) into samples in file order.
/// Throws InputError naming the file (and the line) when it is missing, malformed or
/// not in time order.
std::vector<groundstation::CortexSample> ReadMocapCsv(const std::string& path);

/// Returns `inputs` (a whole inputs.log) with every pose packet replaced by those the
/// stage makes from `mocap` under `params` (see the file comment); fills `*counts` when
/// not null. Throws InputError naming the byte offset when `inputs` is not a valid
/// inputs.log (a record cut short at the end is dropped, as a replay drops it), and
/// when the stage's parameters are bad or not push mode.
std::vector<uint8_t> SpliceCameraPackets(const std::vector<uint8_t>& inputs,
                                         const std::vector<groundstation::CortexSample>& mocap,
                                         const CameraResynthesisParams& params, SpliceCounts* counts);

/// How a flight without a simulator's truth (a real one) gets its truth from the MoCap
/// record, as the report's did ("We utilize the information from our motion capture
/// system as truth", Section II-C).
struct MocapTruthParams {
  /// The body velocities u, v, w are the central difference of the MoCap position over
  /// this window centred on each sample, rotated into the body by the sample's attitude
  /// [s]. A sample whose window does not reach at least a quarter of it on both sides
  /// (the record's ends, a MoCap outage's edges) has no velocity and no truth row.
  double velocity_window_s = 0.05;
};

/// The truth rows of `mocap` (ReadMocapCsv) on hexfsw's clock: each sample's time less
/// `mocap_minus_fsw_s`, its position and attitude, and v_frd_m_s, u, v, w as
/// MocapTruthParams says (w_frd_rad_s is left zero). Throws InputError when the window
/// is not positive and finite.
std::vector<groundstation::CortexSample> TruthFromMocap(const std::vector<groundstation::CortexSample>& mocap,
                                                        double mocap_minus_fsw_s, const MocapTruthParams& params);

/// Writes `rows` (TruthFromMocap) as `path` with the truth.csv columns they hold:
/// t_s, n_m, e_m, d_m, phi_rad, theta_rad, psi_rad, u_m_s, v_m_s, w_m_s
/// (docs/run_outputs.md). Throws OutputError naming the file when it cannot be written.
void WriteMocapTruthCsv(const std::vector<groundstation::CortexSample>& rows, const std::string& path);

/// The Ground Station clock minus hexfsw's clock [s] from the time-sync replies of
/// `inputs` (the median of their NTP offsets ((t2 - t1) + (t3 - t4)) / 2, t4 the
/// receive's time); false when it holds none. Throws InputError as SpliceCameraPackets.
bool EstimateGsClockOffset(const std::vector<uint8_t>& inputs, double* offset_s);

}  // namespace hexsim::app
