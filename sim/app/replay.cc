#include "sim/app/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <variant>

#include "bridge/wire/check.h"
#include "bridge/wire/gs_packet.h"
#include "bridge/wire/inputs_log.h"
#include "bridge/wire/line_file.h"
#include "sim/app/csv_table.h"

namespace hexsim::app {
namespace {

namespace gs = wire::gs;

// A valid reader of `inputs`, or InputError.
wire::InputLogReader OpenRecord(const std::vector<uint8_t>& inputs) {
  wire::InputLogReader reader(inputs);
  HEXSIM_REQUIRE(reader.ok(), "inputs.log " + reader.error());
  return reader;
}

// The payload of a kGsReceive record, or InputError naming its offset.
wire::GsReceiveRecord DecodeReceive(const wire::InputRecord& record) {
  wire::GsReceiveRecord out;
  std::string why;
  HEXSIM_REQUIRE(wire::DecodeGsReceivePayload(record.payload, record.size, &out, &why),
                 "inputs.log byte " + std::to_string(record.offset) + ": gs_receive: " + why);
  return out;
}

// The packet `bytes` decoded, or InputError naming the record's offset.
gs::Packet DecodePacket(const std::vector<uint8_t>& bytes, const wire::InputRecord& record) {
  gs::Packet packet;
  size_t consumed = 0;
  const gs::DecodeStatus status = gs::Decode(bytes.data(), bytes.size(), gs::PacketLimits{}, &packet, &consumed);
  HEXSIM_REQUIRE(status == gs::DecodeStatus::kOk && consumed == bytes.size(),
                 "inputs.log byte " + std::to_string(record.offset) + ": a packet that does not decode (" +
                     gs::ToString(status) + ")");
  return packet;
}

}  // namespace

std::vector<groundstation::CortexSample> ReadMocapCsv(const std::string& path) {
  const CsvTable table = CsvTable::Read(path);
  const std::vector<double>& t = table.Column("t_s");
  const std::vector<double>& n = table.Column("n_m");
  const std::vector<double>& e = table.Column("e_m");
  const std::vector<double>& d = table.Column("d_m");
  const std::vector<double>& phi = table.Column("phi_rad");
  const std::vector<double>& theta = table.Column("theta_rad");
  const std::vector<double>& psi = table.Column("psi_rad");
  std::vector<groundstation::CortexSample> samples(table.rows());
  for (size_t i = 0; i < table.rows(); ++i) {
    // Line i + 2: the header is line 1.
    HEXSIM_REQUIRE(i == 0 || t[i] >= t[i - 1],
                   path + ":" + std::to_string(i + 2) + ": t_s " + std::to_string(t[i]) +
                       " is before the previous row's");
    samples[i].t_s = t[i];
    samples[i].p_ned_m = {n[i], e[i], d[i]};
    samples[i].euler_rad = {phi[i], theta[i], psi[i]};
  }
  return samples;
}

std::vector<groundstation::CortexSample> TruthFromMocap(const std::vector<groundstation::CortexSample>& mocap,
                                                        double mocap_minus_fsw_s, const MocapTruthParams& params) {
  const double window_s = params.velocity_window_s;
  HEXSIM_REQUIRE(std::isfinite(window_s) && window_s > 0.0,
                 "MocapTruthParams.velocity_window_s must be positive, not " + std::to_string(window_s));
  std::vector<groundstation::CortexSample> rows;
  rows.reserve(mocap.size());
  size_t first = 0, last = 0;  // the window's samples: [first, last]
  for (size_t i = 0; i < mocap.size(); ++i) {
    const double t = mocap[i].t_s;
    while (mocap[first].t_s < t - 0.5 * window_s) ++first;
    if (last < i) last = i;
    while (last + 1 < mocap.size() && mocap[last + 1].t_s <= t + 0.5 * window_s) ++last;
    const double before_s = t - mocap[first].t_s, after_s = mocap[last].t_s - t;
    if (before_s < 0.25 * window_s || after_s < 0.25 * window_s) continue;
    groundstation::CortexSample row = mocap[i];
    row.t_s = t - mocap_minus_fsw_s;
    const Eigen::Vector3d v_ned = (mocap[last].p_ned_m - mocap[first].p_ned_m) / (before_s + after_s);
    row.v_frd_m_s = groundstation::RotationNedFromBody(row.euler_rad).transpose() * v_ned;
    row.w_frd_rad_s.setZero();
    rows.push_back(row);
  }
  return rows;
}

void WriteMocapTruthCsv(const std::vector<groundstation::CortexSample>& rows, const std::string& path) {
  wire::LineFile out(path);
  out.Printf("t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s\n");
  for (const groundstation::CortexSample& r : rows) {
    out.Printf("%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r.t_s, r.p_ned_m.x(), r.p_ned_m.y(),
               r.p_ned_m.z(), r.euler_rad.x(), r.euler_rad.y(), r.euler_rad.z(), r.v_frd_m_s.x(), r.v_frd_m_s.y(),
               r.v_frd_m_s.z());
  }
  out.Close();
  if (!out.error().empty()) throw OutputError(out.error());
}

std::vector<uint8_t> SpliceCameraPackets(const std::vector<uint8_t>& inputs,
                                         const std::vector<groundstation::CortexSample>& mocap,
                                         const CameraResynthesisParams& params, SpliceCounts* counts) {
  HEXSIM_REQUIRE(params.stage.mode == groundstation::GroundStationMode::kPush,
                 "a replay makes camera packets in push mode only (ground_station.mode: push)");
  groundstation::GroundStation stage(params.stage);
  wire::InputLogReader reader = OpenRecord(inputs);
  SpliceCounts local;
  SpliceCounts& c = counts ? *counts : local;
  c = SpliceCounts{};
  std::vector<uint8_t> out = wire::EncodeInputsHeader(reader.header());
  std::vector<uint8_t> payload;
  std::vector<uint8_t> packet;
  size_t next_sample = 0;
  size_t next_step = 0;
  // Feeds the stage its samples up to `t_stage_s`, with the clock steps due before each.
  auto feed_until = [&](double t_stage_s) {
    while (next_sample < mocap.size() && mocap[next_sample].t_s <= t_stage_s) {
      const groundstation::CortexSample& sample = mocap[next_sample++];
      while (next_step < params.clock_steps.size() && params.clock_steps[next_step].first <= sample.t_s) {
        stage.StepClock(params.clock_steps[next_step].first, params.clock_steps[next_step].second);
        ++next_step;
      }
      stage.OnCortexSample(sample);
    }
  };
  wire::InputRecord record;
  while (reader.Peek(&record)) {
    reader.Consume();
    if (record.type != wire::InputRecordType::kGsReceive) {
      wire::AppendInputRecord(record.type, record.t_us, record.payload, record.size, &out);
      continue;
    }
    ++c.receives;
    wire::GsReceiveRecord receive = DecodeReceive(record);
    // The recorded poses out, the rest kept.
    std::vector<std::vector<uint8_t>> kept;
    for (std::vector<uint8_t>& bytes : receive.packets) {
      if (std::holds_alternative<gs::PoseMsg>(DecodePacket(bytes, record).body)) {
        ++c.poses_dropped;
      } else {
        ++c.other_kept;
        kept.push_back(std::move(bytes));
      }
    }
    receive.packets = std::move(kept);
    // The new poses delivered by this receive's time.
    const double t_stage_s = record.t_us * 1e-6 + params.mocap_minus_fsw_s;
    feed_until(t_stage_s);
    while (stage.PopDue(t_stage_s, &packet)) {
      receive.packets.push_back(packet);
      ++c.poses_added;
    }
    payload.clear();
    wire::AppendGsReceivePayload(receive, &payload);
    wire::AppendInputRecord(wire::InputRecordType::kGsReceive, record.t_us, payload.data(), payload.size(), &out);
  }
  HEXSIM_REQUIRE(reader.ok(), "inputs.log " + reader.error());
  feed_until(std::numeric_limits<double>::infinity());
  while (stage.PopDue(std::numeric_limits<double>::max(), &packet)) ++c.poses_left_over;
  return out;
}

bool EstimateGsClockOffset(const std::vector<uint8_t>& inputs, double* offset_s) {
  wire::InputLogReader reader = OpenRecord(inputs);
  std::vector<double> offsets_s;
  wire::InputRecord record;
  while (reader.Peek(&record)) {
    reader.Consume();
    if (record.type != wire::InputRecordType::kGsReceive) continue;
    for (const std::vector<uint8_t>& bytes : DecodeReceive(record).packets) {
      const gs::Packet packet = DecodePacket(bytes, record);
      if (const auto* reply = std::get_if<gs::TimeSyncReplyMsg>(&packet.body)) {
        const double t4_us = static_cast<double>(record.t_us);
        offsets_s.push_back(((reply->t2_gs_us - reply->t1_vehicle_us) + (reply->t3_gs_us - t4_us)) * 0.5e-6);
      }
    }
  }
  HEXSIM_REQUIRE(reader.ok(), "inputs.log " + reader.error());
  if (offsets_s.empty()) return false;
  std::nth_element(offsets_s.begin(), offsets_s.begin() + offsets_s.size() / 2, offsets_s.end());
  *offset_s = offsets_s[offsets_s.size() / 2];
  return true;
}

}  // namespace hexsim::app
