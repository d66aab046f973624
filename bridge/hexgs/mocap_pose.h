// The MoCap pose stream that hexgs reads: one rigid body's pose per UDP datagram in a
// small text format that a Cortex, Motive or VRPN bridge script can produce, and the
// same records as a CSV file for recording and replay. Both carry the pose in the
// MoCap system's native frame; the axis mapping (axis_mapping.h) makes it NED.
//
// Datagram, version 1: one line of ASCII fields separated by single spaces, numbers in
// C-locale decimal (any strtod syntax; write 17 significant digits to keep doubles
// exact), an optional final '\n':
//   HXP1 SEQ T_S X_M Y_M Z_M QW QX QY QZ     a tracked pose
//   HXP1 SEQ T_S LOST                        the body is not tracked at T_S
// SEQ: u64 frame number of the MoCap system (gaps count lost datagrams);
// T_S: the MoCap system's time of the frame [s] (its own clock, any epoch);
// X Y Z: position of the body origin in the MoCap world frame [m];
// QW QX QY QZ: unit quaternion rotating body axes into MoCap world axes.
//
// CSV: header `seq,t_s,x_m,y_m,z_m,qw,qx,qy,qz,tracked`, one record per row, the same
// fields (tracked 1 or 0; an untracked row's pose columns are ignored).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bridge/wire/line_file.h"

namespace hexsim::hexgs {

/// One MoCap frame of the tracked body, in the MoCap system's native frame.
struct MocapPose {
  uint64_t sequence = 0;                                   ///< frame number of the MoCap system
  double t_source_s = 0.0;                                 ///< MoCap system's time of the frame [s]
  bool tracked = true;                                     ///< false: the body was not seen
  Eigen::Vector3d p_mocap_m = Eigen::Vector3d::Zero();     ///< body origin, MoCap world axes [m]
  Eigen::Quaterniond q_mocap_body = Eigen::Quaterniond::Identity();  ///< body -> MoCap world
};

/// The largest datagram hexgs accepts [bytes].
inline constexpr size_t kMaxPoseDatagramSize = 512;

/// Formats `pose` as one datagram line (with '\n'), doubles with 17 significant digits
/// so that ParsePoseDatagram returns them bit for bit.
std::string FormatPoseDatagram(const MocapPose& pose);

/// Parses one datagram of `size` bytes. Returns true and fills `*pose` when it is well
/// formed: the magic, a field count of 10 (tracked) or 4 (LOST), every number finite
/// and the quaternion's norm within 1e-3 of 1. Otherwise returns false and sets
/// `*error` to a message naming the field (e.g. "field 5 (Y_M): not a number: 'abc'").
/// Never throws, never reads past data + size.
bool ParsePoseDatagram(const char* data, size_t size, MocapPose* pose, std::string* error);

/// Writes MoCap records to a CSV file in the format above (full double precision).
class PoseCsvWriter {
 public:
  /// Creates `path` and writes the header. Throws OutputError (bridge/wire/check.h)
  /// naming the path and the system error when the file cannot be created.
  explicit PoseCsvWriter(const std::string& path);
  PoseCsvWriter(const PoseCsvWriter&) = delete;
  PoseCsvWriter& operator=(const PoseCsvWriter&) = delete;

  /// Appends one record; nothing after the first failure.
  void Write(const MocapPose& pose);
  /// Flushes buffered rows to the file.
  void Flush() { file_.Flush(); }
  /// Flushes and closes the file. Idempotent.
  void Close() { file_.Close(); }
  /// Empty while every record so far has been taken (after Flush or Close: has reached
  /// the file); else "cannot write PATH: REASON" for the first failure.
  const std::string& error() const { return file_.error(); }

 private:
  wire::LineFile file_;
};

/// Reads a pose CSV file written by PoseCsvWriter (or by hand in that format). Throws
/// std::runtime_error "FILE:LINE: problem" for a missing file, a wrong header, a short
/// row, a bad number, a non-unit quaternion or times that go backwards.
std::vector<MocapPose> ReadPoseCsv(const std::string& path);

}  // namespace hexsim::hexgs
