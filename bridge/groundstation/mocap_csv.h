// mocap.csv: the raw MoCap stream a Ground Station stage was fed, every Cortex sample
// at its full rate with its time, so that the stage can be run again on it later
// (`hexsim replay`). Written by hexsim (the samples the emulated stage reads) and by
// hexgs (the samples its relay makes from the MoCap system's poses); columns
//   t_s,seq,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad
// (sample time on the stage's clock, the sample's number, NED position, ZYX Euler
// angles), see docs/run_outputs.md.
#pragma once

#include <cstdint>
#include <string>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/wire/line_file.h"

namespace hexsim::groundstation {

/// Writes mocap.csv. A write, flush or close that fails (a full disk, an I/O error)
/// ends the file there: error() names it, the rows before stay, no later row is
/// written. Not copyable.
class MocapCsvWriter {
 public:
  /// Creates `path` and writes the header. Throws OutputError (bridge/wire/check.h)
  /// naming the path and the system error when it cannot.
  explicit MocapCsvWriter(const std::string& path);
  MocapCsvWriter(const MocapCsvWriter&) = delete;
  MocapCsvWriter& operator=(const MocapCsvWriter&) = delete;

  /// Appends one sample, numbered `seq`.
  void Write(const CortexSample& sample, uint64_t seq);
  /// Hands the rows written so far to the operating system.
  void Flush() { file_.Flush(); }
  /// Flushes and closes the file; later Write/Flush calls are ignored. Idempotent.
  void Close() { file_.Close(); }
  /// Empty while every row so far has been taken (after Flush or Close: has reached the
  /// file); else "cannot write PATH: REASON" for the first failure, with the system
  /// error as REASON.
  const std::string& error() const { return file_.error(); }

  /// The header line, without newline.
  static const char* Header();

 private:
  wire::LineFile file_;
};

}  // namespace hexsim::groundstation
