// truth.csv: the Cortex stage's noise-free NED truth at the MoCap rate, with
// the motor speeds, the IMU's specific force and the battery, for metrics and plots.
//
// Formatting a row (31 numbers) on the closed loop's thread cost about 5 % of a
// lockstep run, so the loop only copies each row's values; a writer thread of the
// lowest priority (SCHED_IDLE) formats and writes them. Flush() hands the rows so far
// to that thread without waiting (the loop calls it every simulated second, so a run
// that fails keeps its truth up to then); Close() and the destructor write everything
// before they return. The file is the same, byte for byte, as if each row were
// written when it was taken. A write, flush or close that fails (a full disk, an I/O
// error) ends the file there: Error() names it, the rows before stay, no later row is
// written.
#pragma once

#include <array>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bridge/groundstation/cortex_sample.h"
#include "sim/truth_state.h"

namespace hexsim::app {

class TruthLog {
 public:
  /// Creates `path` and writes the header. Throws OutputError (bridge/wire/check.h)
  /// naming the path when it cannot be created.
  explicit TruthLog(const std::string& path);
  /// Close().
  ~TruthLog();
  TruthLog(const TruthLog&) = delete;
  TruthLog& operator=(const TruthLog&) = delete;

  /// Takes one row: sim truth (time, motors, specific force in body FLU, battery voltage,
  /// current and state of charge) and the same state in NED (position, ZYX Euler
  /// angles, body FRD velocities and rates).
  void Write(const sim::TruthState& truth, const groundstation::CortexSample& ned);
  /// Hands the rows taken so far to the writer thread, which writes and flushes them
  /// soon after; does not wait for it.
  void Flush();
  /// Writes every row taken, flushes and closes the file; later Write/Flush calls are
  /// ignored. Idempotent.
  void Close();
  /// Empty while every row handed to the writer so far has reached the file (after
  /// Close(): every row); else "cannot write PATH: REASON" for the first write, flush or
  /// close that failed, with the system error as REASON.
  std::string Error() const;

  /// Columns of a row, in file order (t_s first).
  static constexpr int kColumns = 31;

 private:
  using Row = std::array<double, kColumns>;
  void WriterLoop();
  // Keeps the first failure, with errno's text.
  void Fail(int error);

  std::string path_;
  std::FILE* out_ = nullptr;
  std::vector<Row> taken_;    // rows taken since the last Flush (loop thread only)
  mutable std::mutex mutex_;  // guards handed_, closing_, error_
  std::condition_variable wake_;
  std::vector<Row> handed_;   // rows handed to the writer, not yet written
  bool closing_ = false;
  std::string error_;
  std::thread writer_;
};

}  // namespace hexsim::app
