#include "bridge/hexgs/mocap_pose.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace hexsim::hexgs {
namespace {

constexpr const char* kMagic = "HXP1";
constexpr const char* kCsvHeader = "seq,t_s,x_m,y_m,z_m,qw,qx,qy,qz,tracked";
constexpr const char* kFieldNames[] = {"magic", "SEQ", "T_S", "X_M", "Y_M", "Z_M", "QW", "QX", "QY", "QZ"};
constexpr double kQuaternionNormTolerance = 1e-3;

// Splits `text` at every occurrence of `sep` (empty fields kept).
std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> fields;
  size_t start = 0;
  for (;;) {
    const size_t end = text.find(sep, start);
    fields.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return fields;
    start = end + 1;
  }
}

// A whole field as a finite double, or an error message.
bool ToDouble(const std::string& field, double* value, std::string* error) {
  if (field.empty()) {
    *error = "empty";
    return false;
  }
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(*value)) {
    *error = "not a finite number: '" + field + "'";
    return false;
  }
  return true;
}

// A whole field as an unsigned 64-bit integer, or an error message.
bool ToUint(const std::string& field, uint64_t* value, std::string* error) {
  if (field.empty() || field.find_first_not_of("0123456789") != std::string::npos) {
    *error = "not an unsigned integer: '" + field + "'";
    return false;
  }
  errno = 0;
  *value = std::strtoull(field.c_str(), nullptr, 10);
  if (errno == ERANGE) {
    *error = "out of range: '" + field + "'";
    return false;
  }
  return true;
}

// Fills `pose` from the fields of a datagram or CSV row; `name(i)` names field i.
template <typename NameFn>
bool FromFields(const std::vector<std::string>& f, size_t first, bool tracked, MocapPose* pose,
                std::string* error, NameFn name) {
  std::string why;
  if (!ToUint(f[first], &pose->sequence, &why)) {
    *error = name(first) + ": " + why;
    return false;
  }
  if (!ToDouble(f[first + 1], &pose->t_source_s, &why)) {
    *error = name(first + 1) + ": " + why;
    return false;
  }
  pose->tracked = tracked;
  if (!tracked) return true;
  double v[7];
  for (size_t i = 0; i < 7; ++i) {
    if (!ToDouble(f[first + 2 + i], &v[i], &why)) {
      *error = name(first + 2 + i) + ": " + why;
      return false;
    }
  }
  pose->p_mocap_m = {v[0], v[1], v[2]};
  pose->q_mocap_body = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
  const double norm = pose->q_mocap_body.norm();
  if (std::fabs(norm - 1.0) > kQuaternionNormTolerance) {
    *error = "quaternion norm " + std::to_string(norm) + " is not 1";
    return false;
  }
  return true;
}

}  // namespace

std::string FormatPoseDatagram(const MocapPose& pose) {
  char text[kMaxPoseDatagramSize];
  if (!pose.tracked) {
    std::snprintf(text, sizeof text, "%s %llu %.17g LOST\n", kMagic,
                  static_cast<unsigned long long>(pose.sequence), pose.t_source_s);
  } else {
    const Eigen::Quaterniond& q = pose.q_mocap_body;
    std::snprintf(text, sizeof text, "%s %llu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", kMagic,
                  static_cast<unsigned long long>(pose.sequence), pose.t_source_s, pose.p_mocap_m.x(),
                  pose.p_mocap_m.y(), pose.p_mocap_m.z(), q.w(), q.x(), q.y(), q.z());
  }
  return text;
}

bool ParsePoseDatagram(const char* data, size_t size, MocapPose* pose, std::string* error) {
  if (size == 0 || size > kMaxPoseDatagramSize) {
    *error = "datagram of " + std::to_string(size) + " bytes (1 to " + std::to_string(kMaxPoseDatagramSize) +
             " expected)";
    return false;
  }
  std::string text(data, size);
  if (text.back() == '\n') text.pop_back();
  if (text.find_first_of("\r\n\t", 0) != std::string::npos || text.find('\0') != std::string::npos) {
    *error = "control character inside the line";
    return false;
  }
  const std::vector<std::string> f = Split(text, ' ');
  if (f[0] != kMagic) {
    *error = "field 1 (magic): expected 'HXP1', got '" + f[0].substr(0, 16) + "'";
    return false;
  }
  const bool lost = f.size() == 4 && f[3] == "LOST";
  if (!lost && f.size() != 10) {
    *error = std::to_string(f.size()) + " fields (10 for a pose, 4 for LOST expected)";
    return false;
  }
  return FromFields(f, 1, !lost, pose, error, [](size_t i) {
    return "field " + std::to_string(i + 1) + " (" + kFieldNames[i] + ")";
  });
}

PoseCsvWriter::PoseCsvWriter(const std::string& path) : file_(path) { file_.Printf("%s\n", kCsvHeader); }

void PoseCsvWriter::Write(const MocapPose& pose) {
  const Eigen::Quaterniond& q = pose.q_mocap_body;
  file_.Printf("%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n",
               static_cast<unsigned long long>(pose.sequence), pose.t_source_s, pose.p_mocap_m.x(),
               pose.p_mocap_m.y(), pose.p_mocap_m.z(), q.w(), q.x(), q.y(), q.z(), pose.tracked ? 1 : 0);
}

std::vector<MocapPose> ReadPoseCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line) || (line != kCsvHeader && line != std::string(kCsvHeader) + "\r")) {
    throw std::runtime_error(path + ":1: header must be '" + kCsvHeader + "'");
  }
  const std::vector<std::string> columns = Split(kCsvHeader, ',');
  std::vector<MocapPose> poses;
  for (size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    const std::vector<std::string> f = Split(line, ',');
    if (f.size() != columns.size()) {
      throw std::runtime_error(where + std::to_string(f.size()) + " columns, " +
                               std::to_string(columns.size()) + " expected");
    }
    if (f[9] != "0" && f[9] != "1") throw std::runtime_error(where + "column 'tracked' must be 0 or 1");
    MocapPose pose;
    std::string error;
    if (!FromFields(f, 0, f[9] == "1", &pose, &error,
                    [&](size_t i) { return "column '" + columns[i] + "'"; })) {
      throw std::runtime_error(where + error);
    }
    if (!poses.empty() && pose.t_source_s < poses.back().t_source_s) {
      throw std::runtime_error(where + "t_s goes backwards");
    }
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace hexsim::hexgs
