#include "bridge/flightctrl/flightctrl_emulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "bridge/wire/mk_debug_layout.h"
#include "sim/frames.h"

namespace hexsim::flightctrl {
namespace {

namespace mk = wire::mk;
namespace layout = wire::mk::layout;

// Tolerance when comparing sim times that come from sums of steps.
constexpr double kTimeEps_s = 1e-9;

// The firmware's millisecond counter (timer0.c: CountMilliseconds) ticks every
// 1.024 ms; the `d`/`c` intervals count 10 of its ticks.
constexpr double kFirmwareTick_s = mk::kIntervalUnitS / 10.0;

// When a firmware delay started at `t_s` for `delay_s` expires: SetDelay(n) returns
// CountMilliseconds + n + 1 and CheckDelay is true once CountMilliseconds has passed
// it (timer0.c), so the delay ends n + 1 to n + 2 ticks later, on a tick.
double FirmwareDelayEnd_s(double t_s, double delay_s) {
  const double ticks_now = std::floor(t_s / kFirmwareTick_s + kTimeEps_s);
  const double ticks = std::round(delay_s / kFirmwareTick_s);
  return (ticks_now + ticks + 2.0) * kFirmwareTick_s;
}
// At most this many delivered frames are remembered as awaiting an answer.
constexpr size_t kMaxAwaited = 16;

// Rounds `v` to the nearest count, saturated to the s16 range.
int16_t ToS16(double v) {
  const double r = std::nearbyint(v);
  if (!(r > -32768.0)) return -32768;  // also NaN
  if (r > 32767.0) return 32767;
  return static_cast<int16_t>(r);
}

constexpr double kRadToDeg = 180.0 / kPi;

// The firmware's low-battery check (main.c): every 20 ms; below the threshold it beeps
// for 6000 ms. Cell counting (LipoDetection): at most 4.3 V per cell, 2 to 6 cells.
constexpr double kBatteryCheckPeriod_s = 0.020;
constexpr double kLowBatteryBeep_s = 6.0;
constexpr int kMaxCellVoltage_0p1V = 43;
constexpr int kPerCellWarningBelow_0p1V = 50;

// The threshold the firmware derives from UnterspannungsWarnung and the first voltage
// it measures (counts of 0.1 V), in volts.
double LowVoltageThreshold_V(int warning_0p1V, int first_voltage_0p1V) {
  if (warning_0p1V >= kPerCellWarningBelow_0p1V) return warning_0p1V * layout::kVoltageVPerCount;
  int cells = 2;
  while (cells < 7 && first_voltage_0p1V >= cells * kMaxCellVoltage_0p1V) ++cells;
  return cells * warning_0p1V * layout::kVoltageVPerCount;
}

}  // namespace

ImuTruth ImuTruthFromWorld(const sim::TruthState& truth) {
  ImuTruth t;
  t.w_frd_rad_s = sim::FrdFromFlu(truth.w_flu_rad_s);
  t.f_frd_m_s2 = sim::FrdFromFlu(truth.f_imu_flu_m_s2);
  t.omega_unit = truth.omega;
  t.battery_V = truth.battery_V;
  return t;
}

FlightCtrlEmulator::FlightCtrlEmulator(const FlightCtrlParams& params, const ImuParams& imu_params,
                                       const RcScript& rc_script, uint64_t seed)
    : params_(params),
      rc_tx_(rc_script),
      imu_(imu_params, seed),
      loop_(params),
      tx_line_(params.baud),
      rx_line_(params.baud),
      decoder_(mk::FrameDecoderParams{mk::kFcAddress}) {
  // The InnerLoop constructor has validated params_ already.
  rc_ = rc_tx_.At(0.0);
}

int FlightCtrlEmulator::external_control_value() const {
  if (params_.external_control < 248) return params_.external_control;
  const int poti = params_.external_control - 248;  // 0 = Poti1
  return poti == 0 ? rc_.external_switch_channel() : 0;
}

bool FlightCtrlEmulator::ExternalActive(double t_s) const {
  return extern_.has_value() && (extern_->config & 0x01) != 0 && external_control_value() > 128 &&
         t_s - last_pc_frame_s_ < params_.external_timeout_s;
}

const sim::RotorArray& FlightCtrlEmulator::Control(double t_s) {
  HEXSIM_CHECK(t_s + kTimeEps_s >= now_s_);
  now_s_ = std::max(now_s_, t_s);
  ProcessRx(t_s);
  rc_ = rc_tx_.At(t_s);
  armed_ = rc_.armed;

  // Inner loop when its period is due (and once the IMU has a sample).
  if (imu_.samples() > 0 && t_s + kTimeEps_s >= next_loop_s_) {
    const double dt_s = loop_ran_ ? t_s - last_loop_s_ : params_.loop_period_s;
    // Stick sums: RC plus ExternControl x Stick_P; throttle = min(RC, Gas).
    setpoint_.nick_stick = rc_.nick_stick;
    setpoint_.roll_stick = rc_.roll_stick;
    setpoint_.yaw_stick = rc_.yaw_stick;
    setpoint_.gas_unit = rc_.throttle_unit;
    if (ExternalActive(t_s)) {
      setpoint_.nick_stick += params_.stick_p * extern_->nick;
      setpoint_.roll_stick += params_.stick_p * extern_->roll;
      setpoint_.yaw_stick += extern_->yaw;
      setpoint_.gas_unit = std::min(rc_.throttle_unit, static_cast<double>(extern_->gas));
    }
    loop_.Step(imu_.reading(), setpoint_, armed_, dt_s > 0.0 ? dt_s : params_.loop_period_s);
    loop_ran_ = true;
    last_loop_s_ = t_s;
    next_loop_s_ += params_.loop_period_s;
    if (next_loop_s_ <= t_s) next_loop_s_ = t_s + params_.loop_period_s;
  }

  // Motors: the mixer when armed, else the motor test while it is fresh, else off.
  if (armed_) {
    motors_ = loop_.motor_unit();
  } else if (t_s - motor_test_s_ < params_.motor_test_timeout_s) {
    motors_ = motor_test_unit_;
  } else {
    motors_.fill(0.0);
  }
  return motors_;
}

bool FlightCtrlEmulator::ImuSampleDue(double t_s) const {
  return !imu_started_ || t_s + kTimeEps_s >= next_loop_s_;
}

void FlightCtrlEmulator::Sense(double t_s, const ImuTruth& truth) {
  HEXSIM_CHECK(t_s + kTimeEps_s >= now_s_);
  now_s_ = std::max(now_s_, t_s);
  // IMU sample over the time since the previous one, for the loop pass due now.
  const double dt_s = imu_started_ ? t_s - last_imu_s_ : params_.loop_period_s;
  if (ImuSampleDue(t_s) && dt_s > 0.0) {
    imu_.Update(truth.w_frd_rad_s, truth.f_frd_m_s2, truth.omega_unit, dt_s);
    last_imu_s_ = t_s;
    imu_started_ = true;
    battery_V_ = truth.battery_V;
    if (!battery_measured_) {
      low_voltage_threshold_V_ = LowVoltageThreshold_V(params_.low_voltage_warning_0p1V,
                                                       ToS16(battery_V_ / layout::kVoltageVPerCount));
      battery_measured_ = true;
      next_battery_check_s_ = t_s;
    }
  }
  CheckBattery(t_s);
  ProcessRx(t_s);
  ServiceSubscriptions(t_s);
}

void FlightCtrlEmulator::CheckBattery(double t_s) {
  if (!battery_measured_ || t_s + kTimeEps_s < next_battery_check_s_) return;
  next_battery_check_s_ += kBatteryCheckPeriod_s;
  if (next_battery_check_s_ <= t_s) next_battery_check_s_ = t_s + kBatteryCheckPeriod_s;
  // As main.c: compared in 0.1 V counts; the beeper starts only when idle, the flag
  // clears only once the voltage is back and the beeping is over.
  const int voltage_0p1V = ToS16(battery_V_ / layout::kVoltageVPerCount);
  const int threshold_0p1V = ToS16(low_voltage_threshold_V_ / layout::kVoltageVPerCount);
  if (voltage_0p1V < threshold_0p1V) {
    low_battery_ = true;
    if (t_s >= beep_end_s_) beep_end_s_ = t_s + kLowBatteryBeep_s;
  } else if (t_s >= beep_end_s_) {
    low_battery_ = false;
  }
}

void FlightCtrlEmulator::OnRxBytes(const uint8_t* data, size_t size, double t_s) {
  // Each byte arrives one byte time after the previous (line time, 8N1).
  for (size_t i = 0; i < size; ++i) {
    const double arrival_s = rx_line_.Transmit(t_s, 1);
    decoder_.Push(data + i, 1);
    if (decoder_.has_frame()) OnFrame(decoder_.frame(), arrival_s);
  }
  rx_counts_.framing = decoder_.stats();
}

void FlightCtrlEmulator::OnFrame(const mk::Frame& frame, double t_s) {
  mk::Message msg;
  switch (mk::Decode(frame, &msg)) {
    case mk::DecodeStatus::kOk: break;
    case mk::DecodeStatus::kUnknownCommand: ++rx_counts_.unknown_command; return;
    case mk::DecodeStatus::kPayloadTooShort: ++rx_counts_.payload_too_short; return;
  }
  // Only PC-to-board requests are taken; the board's own answer types are not.
  const bool request = std::holds_alternative<mk::VersionRequest>(msg) ||
                       std::holds_alternative<mk::LabelRequest>(msg) ||
                       std::holds_alternative<mk::DebugRequest>(msg) ||
                       std::holds_alternative<mk::ExternControl>(msg) ||
                       std::holds_alternative<mk::MotorTest>(msg) ||
                       std::holds_alternative<mk::Data3dRequest>(msg);
  if (!request) {
    ++rx_counts_.unexpected_command;
    return;
  }
  // Lockstep bookkeeping: V/A are answered by any request, D by a `b`.
  if (!awaited_.empty()) {
    if (awaited_.front() != mk::cmd::kDebugOut || std::holds_alternative<mk::ExternControl>(msg)) {
      awaited_.pop_front();
    }
  }
  rx_pending_.push_back(RxPending{msg, t_s});
}

void FlightCtrlEmulator::ProcessRx(double t_s) {
  while (!rx_pending_.empty() && rx_pending_.front().effective_s <= t_s + kTimeEps_s) {
    const RxPending pending = rx_pending_.front();
    rx_pending_.pop_front();
    Handle(pending.msg, pending.effective_s);
  }
}

void FlightCtrlEmulator::Handle(const mk::Message& msg, double t_s) {
  last_pc_frame_s_ = t_s;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, mk::VersionRequest>) {
          ++rx_counts_.version_request;
          Queue(params_.version, t_s);
        } else if constexpr (std::is_same_v<T, mk::LabelRequest>) {
          if (m.index >= mk::kAnalogCount) {
            ++rx_counts_.bad_label_index;
            return;
          }
          ++rx_counts_.label_request;
          const auto override_it = params_.label_overrides.find(m.index);
          Queue(override_it == params_.label_overrides.end() ? layout::BoardLabel(m.index)
                                                               : mk::MakeLabel(m.index, override_it->second),
                t_s);
        } else if constexpr (std::is_same_v<T, mk::DebugRequest>) {
          // A new or changed subscription sends its first `D` at once; a renewal with
          // the same interval keeps the phase.
          ++rx_counts_.debug_request;
          const double interval_s = m.interval_10ms * mk::kIntervalUnitS;
          if (interval_s != debug_interval_s_) debug_next_s_ = t_s;
          debug_interval_s_ = interval_s;
          debug_renewed_s_ = t_s;
        } else if constexpr (std::is_same_v<T, mk::Data3dRequest>) {
          ++rx_counts_.data3d_request;
          const double interval_s = m.interval_10ms * mk::kIntervalUnitS;
          if (interval_s != data3d_interval_s_) data3d_next_s_ = t_s;
          data3d_interval_s_ = interval_s;
          data3d_renewed_s_ = t_s;
        } else if constexpr (std::is_same_v<T, mk::ExternControl>) {
          ++rx_counts_.extern_control;
          extern_ = m;
          if (m.frame != 0) Queue(mk::Confirm{m.frame}, t_s);
        } else if constexpr (std::is_same_v<T, mk::MotorTest>) {
          // Motor test only with the motors off.
          if (armed_) {
            ++rx_counts_.motor_test_refused;
            return;
          }
          ++rx_counts_.motor_test;
          for (int i = 0; i < sim::kNumRotors; ++i) motor_test_unit_[i] = m.motor[i];
          motor_test_s_ = t_s;
          Queue(mk::MotorTestAck{}, t_s);
        }
      },
      msg);
}

void FlightCtrlEmulator::Queue(const mk::Message& msg, double t_s) {
  TxFrame f;
  f.frame = mk::Encode(msg, mk::kFcAddress);
  f.command = mk::CommandOf(msg);
  f.queued_s = t_s;
  f.delivery_s = tx_line_.Transmit(t_s, f.frame.size);
  f.expects_answer = f.command == mk::cmd::kVersion || f.command == mk::cmd::kLabel ||
                     f.command == mk::cmd::kDebugOut;
  switch (f.command) {
    case mk::cmd::kDebugOut: ++tx_counts_.debug_out; break;
    case mk::cmd::kData3d: ++tx_counts_.data3d; break;
    case mk::cmd::kVersion: ++tx_counts_.version; break;
    case mk::cmd::kLabel: ++tx_counts_.label; break;
    case mk::cmd::kConfirm: ++tx_counts_.confirm; break;
    case mk::cmd::kMotorTestAck: ++tx_counts_.motor_test_ack; break;
    default: break;
  }
  tx_counts_.bytes += f.frame.size;
  tx_queue_.push_back(f);
}

void FlightCtrlEmulator::ServiceSubscriptions(double t_s) {
  // Subscriptions lapse without renewal.
  if (debug_interval_s_ > 0.0 && t_s - debug_renewed_s_ > params_.debug_lapse_s) debug_interval_s_ = 0.0;
  if (data3d_interval_s_ > 0.0 && t_s - data3d_renewed_s_ > params_.debug_lapse_s) data3d_interval_s_ = 0.0;

  // As the firmware's DatenUebertragung (uart.c): a frame whose timer has expired goes
  // out once the TX line is idle, and its timer restarts from that moment, so the
  // period is the interval plus one to two firmware ticks plus any wait for the line.
  if (debug_interval_s_ > 0.0 && t_s + kTimeEps_s >= debug_next_s_ && tx_line_.IdleAt(t_s + kTimeEps_s)) {
    Queue(MakeDebugOut(), t_s);
    imu_frame_counter_ = (imu_frame_counter_ + 1) % layout::kImuSampleModulo;
    debug_next_s_ = FirmwareDelayEnd_s(t_s, debug_interval_s_);
  }
  if (data3d_interval_s_ > 0.0 && t_s + kTimeEps_s >= data3d_next_s_ && tx_line_.IdleAt(t_s + kTimeEps_s)) {
    mk::Data3d c;
    const AttitudeFilter& a = loop_.attitude();
    c.angle_0p1deg = {ToS16(a.nick_rad() * kRadToDeg * 10.0), ToS16(a.roll_rad() * kRadToDeg * 10.0),
                      ToS16(a.heading_rad() * kRadToDeg * 10.0)};
    Queue(c, t_s);
    data3d_next_s_ = FirmwareDelayEnd_s(t_s, data3d_interval_s_);
  }
}

mk::DebugOut FlightCtrlEmulator::MakeDebugOut() const {
  // The layout of mk_debug_layout.h, scaled to its counts.
  mk::DebugOut d;
  const ImuReading& imu = imu_.reading();
  const AttitudeFilter& att = loop_.attitude();
  const double deg_count = 1.0 / layout::kAngleDegPerCount;
  const double acc_count = 1.0 / layout::kAccMPerS2PerCount;
  const double rate_count = 1.0 / layout::kRateRadPerSPerCount;
  d.analog[layout::kAngleNick] = ToS16(att.nick_rad() * kRadToDeg * deg_count);
  d.analog[layout::kAngleRoll] = ToS16(att.roll_rad() * kRadToDeg * deg_count);
  d.analog[layout::kAccNick] = ToS16(imu.f_frd_m_s2.x() * acc_count);
  d.analog[layout::kAccRoll] = ToS16(imu.f_frd_m_s2.y() * acc_count);
  d.analog[layout::kYawGyro] = ToS16(imu.w_frd_rad_s.z() * rate_count);
  d.analog[layout::kHeight] = 0;
  d.analog[layout::kAccZ] = ToS16(imu.f_frd_m_s2.z() * acc_count);
  d.analog[layout::kGas] = ToS16(armed_ ? loop_.gas_in_use_unit() : 0.0);
  d.analog[layout::kVoltage] = ToS16(battery_V_ / layout::kVoltageVPerCount);
  for (int i = 0; i < sim::kNumRotors; ++i) d.analog[layout::kMotorIndex[i]] = ToS16(motors_[i]);
  d.analog[layout::kGyroNick] = ToS16(imu.w_frd_rad_s.y() * rate_count);
  d.analog[layout::kGyroRoll] = ToS16(imu.w_frd_rad_s.x() * rate_count);
  d.analog[layout::kImuSample] = static_cast<int16_t>(imu_frame_counter_);
  return d;
}

bool FlightCtrlEmulator::PopDueTx(double t_s, TxFrame* out) {
  if (tx_queue_.empty() || tx_queue_.front().delivery_s > t_s + kTimeEps_s) return false;
  *out = tx_queue_.front();
  tx_queue_.pop_front();
  last_popped_awaited_ = out->expects_answer;
  if (out->expects_answer) {
    if (awaited_.size() >= kMaxAwaited) awaited_.pop_front();
    awaited_.push_back(out->command);
  }
  return true;
}

void FlightCtrlEmulator::LoseLastPopped() {
  if (last_popped_awaited_ && !awaited_.empty()) awaited_.pop_back();
  last_popped_awaited_ = false;
}

double FlightCtrlEmulator::NextTxDelivery_s() const {
  return tx_queue_.empty() ? std::numeric_limits<double>::infinity() : tx_queue_.front().delivery_s;
}

}  // namespace hexsim::flightctrl
