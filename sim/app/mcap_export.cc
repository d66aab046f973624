#include "sim/app/mcap_export.h"

#include <mujoco/mujoco.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "bridge/wire/check.h"
#include "sim/app/csv_table.h"
#include "sim/app/metrics.h"
#include "sim/frames.h"
#include "sim/model_params.h"

namespace hexsim::app {
namespace {

namespace fs = std::filesystem;

// --- JSON text, written directly (the exporter's hot loop: a million messages) ---

class Json {
 public:
  void Open() { text_.push_back('{'); first_ = true; }
  void Close() { text_.push_back('}'); first_ = false; }
  void OpenArray(const char* key) { Key(key); text_.push_back('['); first_ = true; }
  void CloseArray() { text_.push_back(']'); first_ = false; }
  // An element of an array: the comma before all but the first.
  void Element() {
    if (!first_) text_.push_back(',');
    first_ = false;
  }
  void Key(const char* key) {
    if (!first_) text_.push_back(',');
    first_ = false;
    text_.push_back('"');
    text_.append(key);
    text_.append("\":");
  }
  void OpenObject(const char* key) { Key(key); Open(); }
  void Number(const char* key, double v) { Key(key); Value(v); }
  void Integer(const char* key, long long v) { Key(key); text_.append(std::to_string(v)); }
  void Bool(const char* key, bool v) { Key(key); text_.append(v ? "true" : "false"); }
  void String(const char* key, const std::string& v) { Key(key); Quoted(v); }
  // The shortest text that reads back to `v`; JSON has no NaN or infinity: null.
  void Value(double v) {
    if (!std::isfinite(v)) {
      text_.append("null");
      return;
    }
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
    text_.append(buffer, result.ptr);
  }
  void Quoted(const std::string& v) {
    text_.push_back('"');
    for (const char c : v) {
      if (c == '"' || c == '\\') {
        text_.push_back('\\');
        text_.push_back(c);
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
        text_.append(buffer);
      } else {
        text_.push_back(c);
      }
    }
    text_.push_back('"');
  }
  void Timestamp(uint64_t t_ns) {
    OpenObject("timestamp");
    Integer("sec", static_cast<long long>(t_ns / 1000000000u));
    Integer("nsec", static_cast<long long>(t_ns % 1000000000u));
    Close();
  }
  void Vector3(const char* key, const Eigen::Vector3d& v) {
    OpenObject(key);
    Xyz(v);
    Close();
  }
  // The next element of an open array: the point {x, y, z} (foxglove.Point3).
  void PointElement(const Eigen::Vector3d& v) {
    Element();
    Open();
    Xyz(v);
    Close();
  }
  // A computed unit quaternion, to 9 significant digits (1e-9 rad, far below what
  // the logs resolve): the full 17 would be most of a transform's bytes.
  void Quaternion(const char* key, const Eigen::Quaterniond& q) {
    OpenObject(key);
    Rounded("x", q.x());
    Rounded("y", q.y());
    Rounded("z", q.z());
    Rounded("w", q.w());
    Close();
  }
  void Rounded(const char* key, double v) {
    Key(key);
    if (!std::isfinite(v)) {
      text_.append("null");
      return;
    }
    char buffer[32];
    const auto result =
        std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, 9);
    text_.append(buffer, result.ptr);
  }
  void Pose(const char* key, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    OpenObject(key);
    Vector3("position", p);
    Quaternion("orientation", q);
    Close();
  }
  void Color(double r, double g, double b, double a) {
    OpenObject("color");
    Number("r", r);
    Number("g", g);
    Number("b", b);
    Number("a", a);
    Close();
  }
  std::string Take() { return std::move(text_); }
  void Clear() { text_.clear(); first_ = true; }

 private:
  void Xyz(const Eigen::Vector3d& v) {
    Number("x", v.x());
    Number("y", v.y());
    Number("z", v.z());
  }

  std::string text_;
  bool first_ = true;
};

// --- the JSON Schemas of Foxglove's well-known message types ---
// Field names, types and enum values from Foxglove's published schema reference
// (https://docs.foxglove.dev/docs/sdk/schemas: FrameTransform, PosesInFrame, Pose,
// SceneUpdate, SceneEntity, CubePrimitive, CylinderPrimitive, LinePrimitive,
// ArrowPrimitive, TextPrimitive, Log, LogLevel, Timestamp, Vector3, Quaternion, Color).

constexpr const char* kTimeSchema =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},)"
    R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";
constexpr const char* kVector3Schema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"}}})";
constexpr const char* kQuaternionSchema =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},)"
    R"("z":{"type":"number"},"w":{"type":"number"}}})";
constexpr const char* kColorSchema =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},)"
    R"("b":{"type":"number"},"a":{"type":"number"}}})";

std::string PoseSchema() {
  return std::string(R"({"type":"object","properties":{"position":)") + kVector3Schema +
         R"(,"orientation":)" + kQuaternionSchema + "}}";
}

std::string FrameTransformSchema() {
  return std::string(R"({"title":"foxglove.FrameTransform",)") +
         R"("description":"A transform between two reference frames in 3D space",)" +
         R"("type":"object","properties":{"timestamp":)" + kTimeSchema +
         R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},)" +
         R"("translation":)" + kVector3Schema + R"(,"rotation":)" + kQuaternionSchema + "}}";
}

std::string PosesInFrameSchema() {
  return std::string(R"({"title":"foxglove.PosesInFrame",)") +
         R"("description":"An array of timestamped poses for an object or reference frame in 3D space",)" +
         R"("type":"object","properties":{"timestamp":)" + kTimeSchema +
         R"(,"frame_id":{"type":"string"},"poses":{"type":"array","items":)" + PoseSchema() +
         "}}}";
}

std::string LogSchema() {
  return std::string(R"({"title":"foxglove.Log","description":"A log message",)") +
         R"("type":"object","properties":{"timestamp":)" + kTimeSchema +
         R"(,"level":{"title":"foxglove.LogLevel","oneOf":[)"
         R"({"title":"UNKNOWN","const":0},{"title":"DEBUG","const":1},)"
         R"({"title":"INFO","const":2},{"title":"WARNING","const":3},)"
         R"({"title":"ERROR","const":4},{"title":"FATAL","const":5}]},)"
         R"("message":{"type":"string"},"name":{"type":"string"},)"
         R"("file":{"type":"string"},"line":{"type":"integer","minimum":0}}})";
}

std::string SceneUpdateSchema() {
  const std::string pose = PoseSchema();
  const std::string color = kColorSchema;
  const std::string vector3 = kVector3Schema;
  const std::string time = kTimeSchema;
  const std::string cube = R"({"type":"object","properties":{"pose":)" + pose + R"(,"size":)" +
                           vector3 + R"(,"color":)" + color + "}}";
  const std::string cylinder = R"({"type":"object","properties":{"pose":)" + pose +
                               R"(,"size":)" + vector3 +
                               R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},)" +
                               R"("color":)" + color + "}}";
  const std::string line =
      R"({"type":"object","properties":{"type":{"title":"foxglove.LinePrimitive.Type",)"
      R"("oneOf":[{"title":"LINE_STRIP","const":0},{"title":"LINE_LOOP","const":1},)"
      R"({"title":"LINE_LIST","const":2}]},"pose":)" +
      pose + R"(,"thickness":{"type":"number","minimum":0},"scale_invariant":{"type":"boolean"},)" +
      R"("points":{"type":"array","items":)" + vector3 + R"(},"color":)" + color +
      R"(,"colors":{"type":"array","items":)" + color +
      R"(},"indices":{"type":"array","items":{"type":"integer","minimum":0}}}})";
  const std::string arrow = R"({"type":"object","properties":{"pose":)" + pose +
                            R"(,"shaft_length":{"type":"number"},"shaft_diameter":{"type":"number"},)"
                            R"("head_length":{"type":"number"},"head_diameter":{"type":"number"},)"
                            R"("color":)" + color + "}}";
  const std::string text = R"({"type":"object","properties":{"pose":)" + pose +
                           R"(,"billboard":{"type":"boolean"},"font_size":{"type":"number"},)"
                           R"("scale_invariant":{"type":"boolean"},"color":)" + color +
                           R"(,"text":{"type":"string"}}})";
  const std::string entity =
      R"({"type":"object","properties":{"timestamp":)" + time +
      R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + time +
      R"(,"frame_locked":{"type":"boolean"},)"
      R"("metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},)"
      R"("arrows":{"type":"array","items":)" + arrow + R"(},"cubes":{"type":"array","items":)" +
      cube + R"(},"spheres":{"type":"array","items":)" + cube +
      R"(},"cylinders":{"type":"array","items":)" + cylinder +
      R"(},"lines":{"type":"array","items":)" + line + R"(},"texts":{"type":"array","items":)" +
      text + "}}}";
  return std::string(R"({"title":"foxglove.SceneUpdate",)") +
         R"("description":"An update to the entities displayed in a 3D scene",)" +
         R"("type":"object","properties":{"deletions":{"type":"array","items":{"type":"object",)" +
         R"("properties":{"timestamp":)" + time +
         R"(,"type":{"oneOf":[{"title":"MATCHING_ID","const":0},{"title":"ALL","const":1}]},)" +
         R"("id":{"type":"string"}}}},"entities":{"type":"array","items":)" + entity + "}}}";
}

// --- the plain channels: groups of CSV columns ---

struct ColumnGroup {
  const char* topic;
  const char* file;
  const char* schema;       // schema name
  const char* description;  // what the group is
  std::vector<std::string> columns;
};

std::vector<std::string> Numbered(const std::string& prefix, int n) {
  std::vector<std::string> names;
  for (int i = 1; i <= n; ++i) names.push_back(prefix + std::to_string(i));
  return names;
}

std::vector<ColumnGroup> ColumnGroups() {
  std::vector<std::string> motors = Numbered("omega_", 6);
  for (const std::string& c : Numbered("omega_des_", 6)) motors.push_back(c);
  return {
      {"/truth/state", "truth.csv", "hexsim.TruthState",
       "True position (NED), attitude (ZYX Euler) and body velocity (FRD)",
       {"n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad", "u_m_s", "v_m_s", "w_m_s"}},
      {"/truth/imu", "truth.csv", "hexsim.TruthImu",
       "True body rates and specific force at the IMU (FRD)",
       {"p_rad_s", "q_rad_s", "r_rad_s", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2"}},
      {"/truth/motors", "truth.csv", "hexsim.TruthMotors",
       "Rotor speeds and their setpoints (motor units)", motors},
      {"/truth/battery", "truth.csv", "hexsim.TruthBattery",
       "Battery terminal voltage, current drawn and state of charge",
       {"battery_V", "battery_current_A", "battery_soc"}},
      {"/estimate/state", "estimate.csv", "hexsim.EstimateState",
       "hexfsw's estimate: position (NED), body velocity, attitude, gyro biases, thrust scale",
       {"n_m", "e_m", "d_m", "u_m_s", "v_m_s", "w_m_s", "phi_rad", "theta_rad", "psi_rad",
        "bx_rad_s", "by_rad_s", "bz_rad_s", "thrust_scale"}},
      {"/estimate/covariance", "estimate.csv", "hexsim.EstimateCovariance",
       "The estimate's covariance diagonal (SI squared)",
       {"P_n", "P_e", "P_d", "P_u", "P_v", "P_w", "P_phi", "P_theta", "P_psi", "P_bx", "P_by",
        "P_bz", "P_thrust_scale"}},
      {"/estimate/innovation", "estimate.csv", "hexsim.EstimateInnovation",
       "The last IMU update's innovation and the time since the last fused camera fix",
       {"innov_acc_x", "innov_acc_y", "cam_age_s"}},
      {"/control/reference", "control.csv", "hexsim.ControlReference",
       "The reference trajectory's position, velocity (NED) and heading",
       {"ref_n_m", "ref_e_m", "ref_d_m", "ref_vn_m_s", "ref_ve_m_s", "ref_vd_m_s",
        "ref_psi_rad"}},
      {"/control/command", "control.csv", "hexsim.ControlCommand",
       "The controller's thrust and attitude commands, the ExternControl frame and the mode",
       {"thrust_N", "phi_cmd_rad", "theta_cmd_rad", "r_cmd_rad_s", "nick", "roll", "yaw", "gas",
        "frame", "mode"}},
      {"/mocap", "mocap.csv", "hexsim.Mocap",
       "The MoCap poses of hexgs's ground log (mocap.csv), on hexfsw's clock",
       {"seq", "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad"}},
      {"/camera", "camera.csv", "hexsim.Camera",
       "Camera (MoCap) packets as received, and what became of each fix",
       {"seq", "stamp_gs_s", "t_img_s", "delay_s", "n_m", "e_m", "d_m", "psi_rad", "status"}},
  };
}

// --- reading the logs ---

// Sim time [s] as an MCAP log time [ns]; negative times (hexfsw's start-up lines of a
// real-time run) become 0.
uint64_t ToNs(double t_s) { return t_s <= 0.0 ? 0u : static_cast<uint64_t>(std::llround(t_s * 1e9)); }

// A CSV file read for the export, its times on sim time in ns.
struct Table {
  CsvTable csv;
  std::vector<double> t_s;    ///< each row's time on the export's clock [s]
  std::vector<uint64_t> t_ns; ///< the same as log times (negative ones at 0) [ns]
};

// Sets the times of `table`'s rows, `t_s` one per row; names the file and line of a
// non-finite one.
void SetTimes(Table* table, std::vector<double> t_s, McapExportResult* result) {
  size_t negative = 0;
  table->t_ns.clear();
  table->t_ns.reserve(t_s.size());
  for (size_t row = 0; row < t_s.size(); ++row) {
    if (!std::isfinite(t_s[row])) {
      throw InputError(table->csv.path() + ":" + std::to_string(row + 2) + ": t_s is not finite");
    }
    if (t_s[row] < 0.0) ++negative;
    table->t_ns.push_back(ToNs(t_s[row]));
  }
  if (negative > 0) {
    result->notices.push_back(table->csv.path() + ": " + std::to_string(negative) +
                              " rows before sim time 0 logged at 0");
  }
  table->t_s = std::move(t_s);
}

std::string CutShortMessage(const std::string& path, size_t line) {
  return path + ":" + std::to_string(line) +
         ": the last line is cut short (no newline; was the run killed?); "
         "--allow-truncated exports the complete lines";
}

// The cells of the text column `column` (none when the table has no rows, which reads
// every column as numeric). Throws InputError naming the file when it holds numbers.
const std::vector<std::string>& TextCells(const CsvTable& table, const std::string& column) {
  static const std::vector<std::string> kNone;
  if (table.rows() == 0) return kNone;
  return table.TextColumn(column);
}

// Throws unless `column` of `table` is numeric, naming the first cell that is not a number.
const std::vector<double>& NumericColumn(const CsvTable& table, const std::string& column) {
  const std::vector<std::string>* cells = nullptr;
  try {
    if (table.Has(column)) cells = &table.TextColumn(column);
  } catch (const InputError&) {
    // A numeric column.
  }
  for (size_t row = 0; cells != nullptr && row < cells->size(); ++row) {
    const std::string& cell = (*cells)[row];
    char* end = nullptr;
    std::strtod(cell.c_str(), &end);
    if (cell.empty() || end != cell.c_str() + cell.size()) {
      throw InputError(table.path() + ":" + std::to_string(row + 2) + ": column '" + column +
                       "': '" + cell + "' is not a number");
    }
  }
  return table.Column(column);
}

Table ReadTable(const std::string& path, double time_offset_s, const McapExportParams& params,
                McapExportResult* result) {
  Table table{CsvTable::Read(path), {}, {}};
  if (table.csv.truncated_last_line()) {
    if (!params.allow_truncated) throw InputError(CutShortMessage(path, table.csv.rows() + 2));
    result->notices.push_back(path + ": dropped the cut-short last line " +
                              std::to_string(table.csv.rows() + 2));
  }
  std::vector<double> t_s = NumericColumn(table.csv, "t_s");
  for (double& t : t_s) t -= time_offset_s;
  SetTimes(&table, std::move(t_s), result);
  result->sources.push_back(path);
  return table;
}

// One line of events.log or sim_events.log: "t_s LEVEL source: message".
struct LogLine {
  uint64_t t_ns = 0;
  double t_s = 0.0;
  int level = 0;  // foxglove.LogLevel
  std::string name;
  std::string message;
  size_t line = 0;
};

std::vector<LogLine> ReadLog(const std::string& path, double time_offset_s,
                             const McapExportParams& params, McapExportResult* result) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::vector<LogLine> lines;
  std::string text;
  size_t line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (in.eof()) {
      // The last line without its newline was cut mid-line.
      if (text.empty()) break;
      if (!params.allow_truncated) throw InputError(CutShortMessage(path, line_no));
      result->notices.push_back(path + ": dropped the cut-short last line " +
                                std::to_string(line_no));
      break;
    }
    if (text.empty()) continue;
    LogLine l;
    l.line = line_no;
    const size_t space1 = text.find(' ');
    const size_t space2 = space1 == std::string::npos ? space1 : text.find(' ', space1 + 1);
    const size_t colon = space2 == std::string::npos ? space2 : text.find(": ", space2 + 1);
    char* end = nullptr;
    const std::string time_text = text.substr(0, space1);
    l.t_s = std::strtod(time_text.c_str(), &end);
    if (colon == std::string::npos || time_text.empty() ||
        end != time_text.c_str() + time_text.size() || !std::isfinite(l.t_s)) {
      throw InputError(path + ":" + std::to_string(line_no) +
                       ": not a line 't_s LEVEL source: message'");
    }
    l.t_s -= time_offset_s;
    l.t_ns = ToNs(l.t_s);
    const std::string level = text.substr(space1 + 1, space2 - space1 - 1);
    l.level = level == "INFO" ? 2 : level == "WARN" ? 3 : level == "ERROR" ? 4 : 0;
    l.name = text.substr(space2 + 1, colon - space2 - 1);
    l.message = text.substr(colon + 2);
    lines.push_back(std::move(l));
  }
  result->sources.push_back(path);
  return lines;
}

// --- geometry ---

// The attitude of ZYX Euler angles (psi about z, theta about y, phi about x): body to NED.
Eigen::Quaterniond FromEuler(double phi_rad, double theta_rad, double psi_rad) {
  return Eigen::AngleAxisd(psi_rad, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(phi_rad, Eigen::Vector3d::UnitX());
}

// The rotation that turns +x onto the unit vector `d`.
Eigen::Quaterniond XTowards(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), d);
}

// What the scene needs of the room model, in NED (room_ned) and body FRD.
struct RoomGeometry {
  Eigen::Vector3d floor_half_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d volume_centre_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d volume_half_m = Eigen::Vector3d::Zero();
  struct Camera {
    std::string name;
    Eigen::Vector3d p_ned_m;
    Eigen::Quaterniond q_ned_cam;  // camera frame (MuJoCo: looks along -z) to NED
    Eigen::Vector3d view_ned;      // unit view direction
  };
  std::vector<Camera> cameras;
  std::vector<Eigen::Vector3d> rotors_frd_m;
  double rotor_radius_m = 0.0;
};

RoomGeometry ReadRoom(const std::string& path) {
  char error[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)),
                                                 mj_deleteModel);
  if (!m) throw InputError(path + ": cannot load the room model: " + error);
  RoomGeometry room;
  auto geom = [&](const char* name) {
    const int id = mj_name2id(m.get(), mjOBJ_GEOM, name);
    if (id < 0) throw InputError(path + ": the room model has no geom '" + name + "'");
    return id;
  };
  const int floor = geom("floor");
  room.floor_half_m = {m->geom_size[3 * floor], m->geom_size[3 * floor + 1], 0.0};
  const int volume = geom("flyable_volume");
  room.volume_centre_ned_m = sim::NedFromWorld(Eigen::Vector3d(m->geom_pos + 3 * volume));
  room.volume_half_m = Eigen::Vector3d(m->geom_size + 3 * volume);
  // The MoCap cameras: the model's cameras named mocap*.
  const Eigen::Quaterniond q_ned_world(0.0, 1.0, 0.0, 0.0);  // pi about x: diag(1, -1, -1)
  for (int i = 0; i < m->ncam; ++i) {
    const char* name = mj_id2name(m.get(), mjOBJ_CAMERA, i);
    if (name == nullptr || std::string(name).rfind("mocap", 0) != 0) continue;
    RoomGeometry::Camera c;
    c.name = name;
    c.p_ned_m = sim::NedFromWorld(Eigen::Vector3d(m->cam_pos + 3 * i));
    const Eigen::Quaterniond q_world_cam(m->cam_quat[4 * i], m->cam_quat[4 * i + 1],
                                         m->cam_quat[4 * i + 2], m->cam_quat[4 * i + 3]);
    c.q_ned_cam = q_ned_world * q_world_cam;
    c.view_ned = (c.q_ned_cam * Eigen::Vector3d(0.0, 0.0, -1.0)).normalized();
    room.cameras.push_back(c);
  }
  // The rotor hubs, in the vehicle body's frame (FLU in the model, FRD here).
  for (int i = 1; i <= 6; ++i) {
    const std::string name = "rotor" + std::to_string(i);
    const int id = mj_name2id(m.get(), mjOBJ_SITE, name.c_str());
    if (id < 0) throw InputError(path + ": the room model has no site '" + name + "'");
    room.rotors_frd_m.push_back(sim::FrdFromFlu(Eigen::Vector3d(m->site_pos + 3 * id)));
    room.rotor_radius_m = m->site_size[3 * id];
  }
  return room;
}

void AddCube(Json* j, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
             const Eigen::Vector3d& size, double r, double g, double b, double a) {
  j->Element();
  j->Open();
  j->Pose("pose", p, q);
  j->Vector3("size", size);
  j->Color(r, g, b, a);
  j->Close();
}

void BeginEntity(Json* j, uint64_t t_ns, const char* frame, const std::string& id, bool locked) {
  j->Element();
  j->Open();
  j->Timestamp(t_ns);
  j->String("frame_id", frame);
  j->String("id", id);
  j->OpenObject("lifetime");
  j->Integer("sec", 0);
  j->Integer("nsec", 0);
  j->Close();
  j->Bool("frame_locked", locked);
  j->OpenArray("metadata");
  j->CloseArray();
}

std::string RoomScene(uint64_t t_ns, const RoomGeometry& room) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  Json j;
  j.Open();
  j.OpenArray("deletions");
  j.CloseArray();
  j.OpenArray("entities");
  // The floor: a thin slab whose top is the floor (d = 0).
  BeginEntity(&j, t_ns, "room_ned", "floor", false);
  j.OpenArray("cubes");
  AddCube(&j, {0.0, 0.0, 0.005}, identity,
          {2.0 * room.floor_half_m.x(), 2.0 * room.floor_half_m.y(), 0.01}, 0.4, 0.4, 0.42, 1.0);
  j.CloseArray();
  j.Close();
  // The flyable volume: its twelve edges and a translucent box.
  BeginEntity(&j, t_ns, "room_ned", "flyable_volume", false);
  j.OpenArray("cubes");
  AddCube(&j, room.volume_centre_ned_m, identity, 2.0 * room.volume_half_m, 0.3, 0.6, 1.0, 0.06);
  j.CloseArray();
  j.OpenArray("lines");
  j.Element();
  j.Open();
  j.Integer("type", 2);  // LINE_LIST
  j.Pose("pose", room.volume_centre_ned_m, identity);
  j.Number("thickness", 0.01);
  j.Bool("scale_invariant", false);
  j.OpenArray("points");
  const Eigen::Vector3d& h = room.volume_half_m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int s1 : {-1, 1}) {
      for (int s2 : {-1, 1}) {
        for (int end : {-1, 1}) {
          Eigen::Vector3d p;
          p[axis] = end * h[axis];
          p[(axis + 1) % 3] = s1 * h[(axis + 1) % 3];
          p[(axis + 2) % 3] = s2 * h[(axis + 2) % 3];
          j.PointElement(p);
        }
      }
    }
  }
  j.CloseArray();
  j.Color(0.95, 0.85, 0.2, 1.0);
  j.OpenArray("colors");
  j.CloseArray();
  j.OpenArray("indices");
  j.CloseArray();
  j.Close();
  j.CloseArray();
  j.Close();
  // The MoCap cameras: a housing, an arrow along the view and the name.
  for (const RoomGeometry::Camera& c : room.cameras) {
    BeginEntity(&j, t_ns, "room_ned", c.name, false);
    j.OpenArray("cubes");
    AddCube(&j, c.p_ned_m, c.q_ned_cam, {0.12, 0.12, 0.1}, 0.1, 0.1, 0.12, 1.0);
    j.CloseArray();
    j.OpenArray("arrows");
    j.Element();
    j.Open();
    j.Pose("pose", c.p_ned_m, XTowards(c.view_ned));
    j.Number("shaft_length", 0.4);
    j.Number("shaft_diameter", 0.02);
    j.Number("head_length", 0.1);
    j.Number("head_diameter", 0.05);
    j.Color(0.9, 0.2, 0.2, 1.0);
    j.Close();
    j.CloseArray();
    j.OpenArray("texts");
    j.Element();
    j.Open();
    j.Pose("pose", c.p_ned_m + Eigen::Vector3d(0.0, 0.0, -0.15), identity);
    j.Bool("billboard", true);
    j.Number("font_size", 14.0);
    j.Bool("scale_invariant", true);
    j.Color(1.0, 1.0, 1.0, 1.0);
    j.String("text", c.name);
    j.Close();
    j.CloseArray();
    j.Close();
  }
  j.CloseArray();
  j.Close();
  return j.Take();
}

// The vehicle: arms, rotor discs and a nose arrow, solid in body_truth (a real flight:
// body_mocap) and as a translucent ghost in body_estimate.
std::string VehicleScene(uint64_t t_ns, const RoomGeometry& room, bool truth, bool estimate,
                         bool mocap) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  Json j;
  j.Open();
  j.OpenArray("deletions");
  j.CloseArray();
  j.OpenArray("entities");
  struct Look {
    const char* frame;
    const char* id;
    double r, g, b, a;
  };
  std::vector<Look> looks;
  if (truth) looks.push_back({"body_truth", "vehicle_truth", 0.2, 0.45, 0.9, 1.0});
  if (mocap) looks.push_back({"body_mocap", "vehicle_mocap", 0.2, 0.75, 0.35, 1.0});
  if (estimate) looks.push_back({"body_estimate", "vehicle_estimate", 1.0, 0.55, 0.1, 0.45});
  for (const Look& look : looks) {
    BeginEntity(&j, t_ns, look.frame, look.id, true);
    j.OpenArray("cubes");
    AddCube(&j, Eigen::Vector3d::Zero(), identity, {0.12, 0.12, 0.06}, look.r, look.g, look.b, look.a);
    j.CloseArray();
    j.OpenArray("cylinders");
    for (const Eigen::Vector3d& rotor : room.rotors_frd_m) {
      j.Element();
      j.Open();
      j.Pose("pose", rotor, identity);
      const double d = 2.0 * room.rotor_radius_m;
      j.Vector3("size", {d, d, 0.005});
      j.Number("bottom_scale", 1.0);
      j.Number("top_scale", 1.0);
      j.Color(look.r, look.g, look.b, 0.35 * look.a);
      j.Close();
    }
    j.CloseArray();
    j.OpenArray("lines");
    j.Element();
    j.Open();
    j.Integer("type", 2);  // LINE_LIST: centre to each hub
    j.Pose("pose", Eigen::Vector3d::Zero(), identity);
    j.Number("thickness", 0.015);
    j.Bool("scale_invariant", false);
    j.OpenArray("points");
    for (const Eigen::Vector3d& rotor : room.rotors_frd_m) {
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, rotor.z()), rotor}) {
        j.PointElement(p);
      }
    }
    j.CloseArray();
    j.Color(look.r, look.g, look.b, look.a);
    j.OpenArray("colors");
    j.CloseArray();
    j.OpenArray("indices");
    j.CloseArray();
    j.Close();
    j.CloseArray();
    j.OpenArray("arrows");
    j.Element();
    j.Open();
    j.Pose("pose", Eigen::Vector3d::Zero(), identity);  // along body x: the nose
    j.Number("shaft_length", 0.3);
    j.Number("shaft_diameter", 0.015);
    j.Number("head_length", 0.08);
    j.Number("head_diameter", 0.04);
    j.Color(0.9, 0.15, 0.15, look.a);
    j.Close();
    j.CloseArray();
    j.Close();
  }
  j.CloseArray();
  j.Close();
  return j.Take();
}

std::string FrameTransform(uint64_t t_ns, const char* parent, const char* child,
                           const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Json j;
  j.Open();
  j.Timestamp(t_ns);
  j.String("parent_frame_id", parent);
  j.String("child_frame_id", child);
  j.Vector3("translation", p);
  j.Quaternion("rotation", q);
  j.Close();
  return j.Take();
}

// Rows of `t_ns` at least `spacing_s` apart (the first of each step).
std::vector<size_t> Subsample(const std::vector<uint64_t>& t_ns, double spacing_s) {
  std::vector<size_t> rows;
  const auto step = static_cast<uint64_t>(std::llround(spacing_s * 1e9));
  for (size_t i = 0; i < t_ns.size(); ++i) {
    if (rows.empty() || t_ns[i] >= t_ns[rows.back()] + step) rows.push_back(i);
  }
  return rows;
}

// Publication times from `start` to `end` every `period_s`.
std::vector<uint64_t> Periodic(uint64_t start_ns, uint64_t end_ns, double period_s) {
  std::vector<uint64_t> times;
  const auto step = static_cast<uint64_t>(std::llround(period_s * 1e9));
  for (uint64_t t = start_ns; t <= end_ns; t += step) times.push_back(t);
  return times;
}

std::string Period(double period_s) {
  std::ostringstream text;
  text << period_s;
  return text.str();
}

// One channel's messages: their times and how to write the i-th.
struct Stream {
  uint16_t channel = 0;
  std::string topic;
  std::vector<uint64_t> t_ns;
  std::function<std::string(size_t)> message;
};

void RequirePositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw InputError(std::string(name) + " must be finite and > 0");
  }
}

void RequireNonNegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw InputError(std::string(name) + " must be finite and >= 0");
  }
}

}  // namespace

std::string DefaultMcapPath(const std::string& run_dir) { return run_dir + "/flight.mcap"; }

McapExportResult ExportRunToMcap(const std::string& run_dir, const std::string& out_path,
                                 const McapExportParams& params) {
  RequirePositive(params.static_period_s, "static_period_s");
  RequirePositive(params.reference_period_s, "reference_period_s");
  RequirePositive(params.reference_spacing_s, "reference_spacing_s");
  RequirePositive(params.trail_period_s, "trail_period_s");
  RequirePositive(params.trail_spacing_s, "trail_spacing_s");
  RequireNonNegative(params.reference_window_s, "reference_window_s");
  RequireNonNegative(params.trail_length_s, "trail_length_s");
  McapExportResult result;
  auto has = [&run_dir](const char* name) { return fs::exists(run_dir + "/" + name); };
  auto path = [&run_dir](const char* name) { return run_dir + "/" + std::string(name); };

  // Every input is read and checked before the output is opened. hexfsw's files go on
  // sim time through fsw_clock.json when the run has one.
  const double fsw_offset_s = FswTimeAtSimZero_s(run_dir);
  std::map<std::string, Table> tables;
  for (const char* file : {"truth.csv", "estimate.csv", "control.csv", "camera.csv"}) {
    if (!has(file)) continue;
    const double offset = std::string(file) == "truth.csv" ? 0.0 : fsw_offset_s;
    tables.emplace(file, ReadTable(path(file), offset, params, &result));
  }
  // hexgs's mocap.csv (a real flight's ground log, copied beside hexfsw's): Ground
  // Station time, put on hexfsw's clock by the offset hexfsw had estimated at the
  // nearest camera fix (stamp_gs_s -> t_img_s), then on sim time like hexfsw's files.
  // A simulated run's mocap.csv (the Ground Station stage's input, for `hexsim replay`)
  // is the truth.csv stream as the Cortex stage passed it on: not exported again.
  if (has("mocap.csv") && !has("truth.csv")) {
    Table mocap = ReadTable(path("mocap.csv"), 0.0, params, &result);
    std::vector<std::pair<double, double>> offsets;  // (stamp_gs_s, t_img_s - stamp_gs_s)
    if (tables.count("camera.csv")) {
      const CsvTable& camera = tables.at("camera.csv").csv;
      const std::vector<double>& stamp = NumericColumn(camera, "stamp_gs_s");
      const std::vector<double>& t_img = NumericColumn(camera, "t_img_s");
      const std::vector<std::string>& status = TextCells(camera, "status");
      for (size_t i = 0; i < stamp.size(); ++i) {
        if (status[i] != "no_clock") offsets.emplace_back(stamp[i], t_img[i] - stamp[i]);
      }
      std::sort(offsets.begin(), offsets.end());
    }
    if (offsets.empty()) {
      result.notices.push_back(path("mocap.csv") +
                               ": no camera fix with a clock offset: left on the Ground Station clock");
    } else {
      std::vector<double> t_s = mocap.t_s;
      for (double& t : t_s) {
        auto it = std::lower_bound(offsets.begin(), offsets.end(), std::make_pair(t, -HUGE_VAL));
        if (it == offsets.end() || (it != offsets.begin() && t - std::prev(it)->first < it->first - t)) --it;
        t += it->second - fsw_offset_s;
      }
      SetTimes(&mocap, std::move(t_s), &result);
    }
    tables.emplace("mocap.csv", std::move(mocap));
  }
  std::vector<LogLine> fsw_log, sim_log;
  if (has("events.log")) fsw_log = ReadLog(path("events.log"), fsw_offset_s, params, &result);
  if (has("sim_events.log")) sim_log = ReadLog(path("sim_events.log"), 0.0, params, &result);
  if (tables.empty() && !has("events.log") && !has("sim_events.log")) {
    throw InputError(run_dir + ": no logs to export (truth.csv, estimate.csv, control.csv, "
                     "camera.csv, mocap.csv, events.log, sim_events.log)");
  }
  const std::string room_path =
      params.room_model_path.empty() ? sim::DefaultRoomModelPath() : params.room_model_path;
  const RoomGeometry room = ReadRoom(room_path);
  // The plain channels' columns, checked now: a missing one names its file.
  const std::vector<ColumnGroup> groups = ColumnGroups();
  std::vector<std::vector<const std::vector<double>*>> numeric(groups.size());
  std::vector<std::vector<const std::vector<std::string>*>> text(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    const auto it = tables.find(groups[g].file);
    if (it == tables.end()) continue;
    for (const std::string& c : groups[g].columns) {
      const CsvTable& csv = it->second.csv;
      if (!csv.Has(c)) csv.Column(c);  // throws, naming the file and the column
      // The text columns stay text; every other column must be numbers.
      if (c == "mode" || c == "status") {
        text[g].push_back(&TextCells(csv, c));
        numeric[g].push_back(nullptr);
      } else {
        numeric[g].push_back(&NumericColumn(csv, c));
        text[g].push_back(nullptr);
      }
    }
  }
  // The run's name and seed, from its effective scenario.
  std::map<std::string, std::string> run_info;
  run_info["fsw_clock"] = has("fsw_clock.json") ? "monotonic, mapped to sim time by fsw_clock.json"
                          : has("truth.csv")     ? "sim"
                                                 : "hexfsw's own (no sim time)";
  if (has("scenario.yaml")) {
    try {
      const YAML::Node scenario = YAML::LoadFile(path("scenario.yaml"));
      if (scenario["name"]) run_info["scenario"] = scenario["name"].as<std::string>();
      if (scenario["seed"]) run_info["seed"] = scenario["seed"].as<std::string>();
    } catch (const YAML::Exception& e) {
      throw InputError(path("scenario.yaml") + ": " + e.what());
    }
  }

  // The output: a temporary file beside it, renamed once complete.
  const fs::path out_dir = fs::path(out_path).parent_path();
  if (!out_dir.empty() && !fs::is_directory(out_dir)) {
    throw InputError("cannot write " + out_path + ": no folder " + out_dir.string());
  }
  if (fs::is_directory(out_path)) {
    throw InputError("cannot write " + out_path + ": it is a folder (--out names the file)");
  }
  // The output never replaces a file it was made from (--out RUN_DIR/truth.csv).
  if (fs::exists(out_path)) {
    std::vector<std::string> inputs = result.sources;
    inputs.push_back(room_path);
    for (const char* file : {"fsw_clock.json", "scenario.yaml"}) {
      if (has(file)) inputs.push_back(path(file));
    }
    for (const std::string& input : inputs) {
      if (fs::equivalent(out_path, input)) {
        throw InputError("cannot write " + out_path + ": it is " + input + ", a file the export reads");
      }
    }
  }
  std::string tmp = out_path + ".tmpXXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file beside " + out_path);
  std::FILE* out = ::fdopen(fd, "wb");
  if (out == nullptr) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp);
  }
  try {
    McapWriter writer(out, params.writer);
    std::deque<Stream> streams;
    auto add = [&](uint16_t schema, const std::string& topic,
                   const std::map<std::string, std::string>& metadata) {
      Stream s;
      s.channel = writer.AddChannel(schema, topic, "json", metadata);
      s.topic = topic;
      streams.push_back(std::move(s));
      return &streams.back();
    };
    const uint16_t tf_schema = writer.AddSchema("foxglove.FrameTransform", "jsonschema",
                                                FrameTransformSchema());
    const uint16_t poses_schema =
        writer.AddSchema("foxglove.PosesInFrame", "jsonschema", PosesInFrameSchema());
    const uint16_t scene_schema =
        writer.AddSchema("foxglove.SceneUpdate", "jsonschema", SceneUpdateSchema());
    const uint16_t log_schema = writer.AddSchema("foxglove.Log", "jsonschema", LogSchema());

    // The transforms of truth, estimate and reference, one per row.
    const Table* truth = tables.count("truth.csv") ? &tables.at("truth.csv") : nullptr;
    const Table* estimate = tables.count("estimate.csv") ? &tables.at("estimate.csv") : nullptr;
    const Table* control = tables.count("control.csv") ? &tables.at("control.csv") : nullptr;
    struct PoseColumns {
      const std::vector<double>*n, *e, *d, *phi, *theta, *psi;
    };
    auto pose_columns = [](const CsvTable& csv, const char* n, const char* e, const char* d,
                           const char* phi, const char* theta, const char* psi) {
      return PoseColumns{&NumericColumn(csv, n),   &NumericColumn(csv, e),
                         &NumericColumn(csv, d),   phi ? &NumericColumn(csv, phi) : nullptr,
                         theta ? &NumericColumn(csv, theta) : nullptr, &NumericColumn(csv, psi)};
    };
    auto add_transform = [&](const Table* table, const char* topic, const char* file,
                             const char* child, PoseColumns c) {
      Stream* s = add(tf_schema, topic, {{"source", file}});
      s->t_ns = table->t_ns;
      s->message = [t = &table->t_ns, c, child](size_t i) {
        const double phi = c.phi ? (*c.phi)[i] : 0.0;
        const double theta = c.theta ? (*c.theta)[i] : 0.0;
        return FrameTransform((*t)[i], "room_ned", child, {(*c.n)[i], (*c.e)[i], (*c.d)[i]},
                              FromEuler(phi, theta, (*c.psi)[i]));
      };
    };
    if (truth) {
      add_transform(truth, "/tf/truth", "truth.csv", "body_truth",
                    pose_columns(truth->csv, "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad"));
    }
    if (estimate) {
      add_transform(estimate, "/tf/estimate", "estimate.csv", "body_estimate",
                    pose_columns(estimate->csv, "n_m", "e_m", "d_m", "phi_rad", "theta_rad",
                                 "psi_rad"));
    }
    if (tables.count("mocap.csv")) {
      const Table* mocap = &tables.at("mocap.csv");
      add_transform(mocap, "/tf/mocap", "mocap.csv", "body_mocap",
                    pose_columns(mocap->csv, "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad"));
    }
    if (control) {
      add_transform(control, "/tf/reference", "control.csv", "reference",
                    pose_columns(control->csv, "ref_n_m", "ref_e_m", "ref_d_m", nullptr, nullptr,
                                 "ref_psi_rad"));
    }

    // The plain channels, one per column group of a file that exists.
    for (size_t g = 0; g < groups.size(); ++g) {
      const auto it = tables.find(groups[g].file);
      if (it == tables.end()) continue;
      const ColumnGroup& group = groups[g];
      Json schema;
      schema.Open();
      schema.String("title", group.schema);
      schema.String("description", group.description);
      schema.String("type", "object");
      schema.OpenObject("properties");
      schema.OpenObject("t_s");
      schema.String("type", "number");
      schema.String("description", "sim time [s]");
      schema.Close();
      for (size_t c = 0; c < group.columns.size(); ++c) {
        schema.OpenObject(group.columns[c].c_str());
        if (text[g][c] != nullptr) {
          schema.String("type", "string");
        } else {
          schema.OpenArray("type");
          schema.Element();
          schema.Quoted("number");
          schema.Element();
          schema.Quoted("null");
          schema.CloseArray();
        }
        schema.Close();
      }
      schema.Close();
      schema.Close();
      const uint16_t id = writer.AddSchema(group.schema, "jsonschema", schema.Take());
      Stream* s = add(id, group.topic, {{"source", group.file}});
      s->t_ns = it->second.t_ns;
      const std::vector<double>* t_s = &it->second.t_s;
      s->message = [group = &groups[g], num = &numeric[g], txt = &text[g], t_s](size_t i) {
        Json j;
        j.Open();
        j.Number("t_s", (*t_s)[i]);
        for (size_t c = 0; c < group->columns.size(); ++c) {
          if ((*txt)[c] != nullptr) {
            j.String(group->columns[c].c_str(), (*(*txt)[c])[i]);
          } else {
            j.Number(group->columns[c].c_str(), (*(*num)[c])[i]);
          }
        }
        j.Close();
        return j.Take();
      };
    }

    // The event logs.
    auto add_log = [&](const std::vector<LogLine>* lines, const char* topic, const char* file) {
      Stream* s = add(log_schema, topic, {{"source", file}});
      for (const LogLine& l : *lines) s->t_ns.push_back(l.t_ns);
      s->message = [lines, file](size_t i) {
        const LogLine& l = (*lines)[i];
        Json j;
        j.Open();
        j.Timestamp(l.t_ns);
        j.Integer("level", l.level);
        j.String("message", l.message);
        j.String("name", l.name);
        j.String("file", file);
        j.Integer("line", static_cast<long long>(l.line));
        j.Close();
        return j.Take();
      };
    };
    if (has("events.log")) add_log(&fsw_log, "/log/fsw", "events.log");
    if (has("sim_events.log")) add_log(&sim_log, "/log/sim", "sim_events.log");

    // The span of the logged messages, over which the periodic channels repeat.
    uint64_t start_ns = UINT64_MAX, end_ns = 0;
    for (const Stream& s : streams) {
      for (const uint64_t t : s.t_ns) {
        start_ns = std::min(start_ns, t);
        end_ns = std::max(end_ns, t);
      }
    }
    if (start_ns > end_ns) start_ns = end_ns = 0;

    Stream* room_tf = add(tf_schema, "/tf/room", {{"period_s", Period(params.static_period_s)}});
    room_tf->t_ns = Periodic(start_ns, end_ns, params.static_period_s);
    room_tf->message = [t = &room_tf->t_ns](size_t i) {
      return FrameTransform((*t)[i], "room", "room_ned", Eigen::Vector3d::Zero(),
                            Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0));
    };
    Stream* room_scene =
        add(scene_schema, "/scene/room", {{"period_s", Period(params.static_period_s)}});
    room_scene->t_ns = Periodic(start_ns, end_ns, params.static_period_s);
    room_scene->message = [t = &room_scene->t_ns, &room](size_t i) { return RoomScene((*t)[i], room); };
    const bool mocap = tables.count("mocap.csv") != 0;
    if (truth || estimate || mocap) {
      Stream* vehicle =
          add(scene_schema, "/scene/vehicle", {{"period_s", Period(params.static_period_s)}});
      vehicle->t_ns = Periodic(start_ns, end_ns, params.static_period_s);
      vehicle->message = [t = &vehicle->t_ns, &room, truth, estimate, mocap](size_t i) {
        return VehicleScene((*t)[i], room, truth != nullptr, estimate != nullptr, mocap);
      };
    }

    // The reference path around each publication time, and the true trail behind it.
    auto add_path = [&](const Table* table, const char* topic, const char* n, const char* e,
                        const char* d, const char* psi, double period_s, double before_s,
                        double after_s, double spacing_s) {
      Stream* s = add(poses_schema, topic, {{"period_s", Period(period_s)}});
      s->t_ns = Periodic(start_ns, end_ns, period_s);
      auto rows = std::make_shared<std::vector<size_t>>(Subsample(table->t_ns, spacing_s));
      const PoseColumns c = pose_columns(table->csv, n, e, d, nullptr, nullptr, psi);
      const auto before_ns = static_cast<uint64_t>(std::llround(before_s * 1e9));
      const auto after_ns = static_cast<uint64_t>(std::llround(after_s * 1e9));
      s->message = [t = &s->t_ns, rows, c, table, before_ns, after_ns](size_t i) {
        const uint64_t now = (*t)[i];
        const uint64_t from = now > before_ns ? now - before_ns : 0;
        auto first = std::lower_bound(rows->begin(), rows->end(), from,
                                      [table](size_t r, uint64_t v) { return table->t_ns[r] < v; });
        Json j;
        j.Open();
        j.Timestamp(now);
        j.String("frame_id", "room_ned");
        j.OpenArray("poses");
        for (auto it = first; it != rows->end() && table->t_ns[*it] <= now + after_ns; ++it) {
          const size_t r = *it;
          j.Element();
          j.Open();
          j.Vector3("position", {(*c.n)[r], (*c.e)[r], (*c.d)[r]});
          j.Quaternion("orientation", FromEuler(0.0, 0.0, (*c.psi)[r]));
          j.Close();
        }
        j.CloseArray();
        j.Close();
        return j.Take();
      };
    };
    if (control) {
      add_path(control, "/reference/path", "ref_n_m", "ref_e_m", "ref_d_m", "ref_psi_rad",
               params.reference_period_s, params.reference_window_s, params.reference_window_s,
               params.reference_spacing_s);
    }
    if (truth) {
      add_path(truth, "/trail", "n_m", "e_m", "d_m", "psi_rad", params.trail_period_s,
               params.trail_length_s, 0.0, params.trail_spacing_s);
    }

    // The run's metadata.
    std::string files;
    for (const std::string& source : result.sources) {
      files += (files.empty() ? "" : " ") + fs::path(source).filename().string();
    }
    run_info["sources"] = files;
    run_info["room_model"] = fs::path(room_path).filename().string();
    writer.AddMetadata("hexsim.run", run_info);

    // Every message in log-time order (ties: channel order, then row order).
    struct Item {
      uint64_t t_ns;
      uint32_t stream;
      uint32_t row;
    };
    std::vector<Item> items;
    size_t total = 0;
    for (const Stream& s : streams) total += s.t_ns.size();
    items.reserve(total);
    for (size_t k = 0; k < streams.size(); ++k) {
      for (size_t i = 0; i < streams[k].t_ns.size(); ++i) {
        items.push_back({streams[k].t_ns[i], static_cast<uint32_t>(k), static_cast<uint32_t>(i)});
      }
    }
    std::stable_sort(items.begin(), items.end(),
                     [](const Item& a, const Item& b) { return a.t_ns < b.t_ns; });
    for (const Item& item : items) {
      const Stream& s = streams[item.stream];
      writer.WriteMessage(s.channel, item.t_ns, item.t_ns, s.message(item.row));
    }
    for (const Stream& s : streams) result.messages_by_topic[s.topic] = s.t_ns.size();
    result.written = writer.Close();
    if (std::fclose(out) != 0) {
      out = nullptr;
      throw std::runtime_error(std::string("cannot close the MCAP file: ") + std::strerror(errno));
    }
    out = nullptr;
    ::chmod(tmp.c_str(), 0644);
    fs::rename(tmp, out_path);
  } catch (const InputError&) {
    if (out != nullptr) std::fclose(out);
    ::unlink(tmp.c_str());
    throw;
  } catch (const std::exception& e) {
    // A write that failed (a full disk, a file size limit): the message names the file
    // and the system's reason; the temporary is gone.
    if (out != nullptr) std::fclose(out);
    ::unlink(tmp.c_str());
    throw std::runtime_error(out_path + ": " + e.what() + " (nothing written)");
  } catch (...) {
    if (out != nullptr) std::fclose(out);
    ::unlink(tmp.c_str());
    throw;
  }
  return result;
}

}  // namespace hexsim::app
