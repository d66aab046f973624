// The emulated MikroKopter FlightCtrl board: its serial protocol (stock V0.84a
// behaviour plus the debug layout of mk_debug_layout.h), its IMU, its inner attitude
// loop and mixer, and the pilot's RC transmitter, all in simulation time.
//
// The core is transport agnostic and lockstep ready. A runner drives it like this,
// once per physics step:
//
//   emulator.BeforePhysicsStep(world);   // PC frames due -> effect; inner loop -> motors
//   world.Step();
//   emulator.AfterPhysicsStep(world);    // IMU sample when due; `D`/`C` frames due -> TX line
//   while (emulator.PopDueTx(world.time_s(), &frame)) write frame.frame to the port;
//   read the port; emulator.OnRxBytes(bytes, n, world.time_s());
//
// and, in lockstep (docs/lockstep.md), does not step again while awaiting_answer().
// Bytes from the PC take their line time before the board acts on them; frames from
// the board are delivered when their last byte has crossed the line. FlightCtrlLink
// (flightctrl_link.h) does the port part for a pty or a serial device.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "bridge/flightctrl/flightctrl_params.h"
#include "bridge/flightctrl/imu_model.h"
#include "bridge/flightctrl/inner_loop.h"
#include "bridge/flightctrl/rc_transmitter.h"
#include "bridge/flightctrl/serial_line.h"
#include "bridge/wire/mk_frame.h"
#include "bridge/wire/mk_messages.h"
#include "sim/truth_state.h"
#include "sim/vehicle_params.h"

namespace hexsim::flightctrl {

/// One frame from the board, whole, as it leaves the line.
struct TxFrame {
  wire::mk::EncodedFrame frame;  ///< the bytes, '#' through '\r'
  char command = 0;              ///< its command letter ('V', 'A', 'D', 'B', 'T', 'C')
  double queued_s = 0.0;         ///< sim time the board produced it
  double delivery_s = 0.0;       ///< sim time its last byte arrives at the PC
  bool expects_answer = false;   ///< true for V, A and D (docs/lockstep.md)
};

/// What the board's ADC samples: the IMU's true rates and specific force in the board
/// axes (body FRD), and the battery voltage at its voltage divider.
struct ImuTruth {
  Eigen::Vector3d w_frd_rad_s = Eigen::Vector3d::Zero();  ///< body rates p, q, r
  Eigen::Vector3d f_frd_m_s2 = Eigen::Vector3d::Zero();   ///< specific force at the IMU
  sim::RotorArray omega_unit{};                           ///< motor speeds (vibration)
  double battery_V = 0.0;                                 ///< battery terminal voltage [V]
};

/// Converts the world's truth (body FLU) to the board axes, body FRD (sim/frames.h),
/// with the battery's terminal voltage.
ImuTruth ImuTruthFromWorld(const sim::TruthState& truth);

/// What the board did with the bytes the PC sent.
struct FlightCtrlRxCounters {
  wire::mk::FrameDecoderStats framing;  ///< accepted frames and framing rejects by reason
  uint64_t unknown_command = 0;     ///< well-framed frames with a command the board does not know
  uint64_t payload_too_short = 0;   ///< known command, payload shorter than the message
  uint64_t unexpected_command = 0;  ///< board-to-PC messages (V, D, ...) sent to the board
  uint64_t bad_label_index = 0;     ///< `a` for an index >= 32
  uint64_t motor_test_refused = 0;  ///< `t` while the motors run
  uint64_t extern_control = 0;      ///< `b` frames taken
  uint64_t debug_request = 0;       ///< `d` frames taken
  uint64_t version_request = 0;     ///< `v` frames taken
  uint64_t label_request = 0;       ///< `a` frames answered
  uint64_t motor_test = 0;          ///< `t` frames taken
  uint64_t data3d_request = 0;      ///< `c` frames taken

  /// Frames rejected for any reason (framing, unknown, too short, unexpected, bad index).
  uint64_t rejected() const {
    return framing.rejected() + unknown_command + payload_too_short + unexpected_command + bad_label_index;
  }
};

/// What the board sent.
struct FlightCtrlTxCounters {
  uint64_t debug_out = 0;  ///< `D` frames queued
  uint64_t data3d = 0;     ///< `C` frames queued
  uint64_t version = 0;    ///< `V` frames queued
  uint64_t label = 0;      ///< `A` frames queued
  uint64_t confirm = 0;    ///< `B` frames queued
  uint64_t motor_test_ack = 0;  ///< `T` frames queued
  uint64_t bytes = 0;      ///< bytes queued in total
};

/// The board. Not copyable (holds generator and line state); one per simulation.
///
/// Behaviour towards the PC (frames to address 'b'; answers carry address 'b'):
/// - `v` -> `V` (params.version); `a` idx -> `A` idx + label of mk_debug_layout.h or
///   of params.label_overrides (idx >= 32 is counted and not answered); `t` -> motor test values for motors 1-6
///   and `T`, only while the motors are off (else counted and not answered).
/// - `d` n: `D` every n x 10.24 ms as the firmware times it (its timer restarts when a
///   `D` goes out and ends one to two 1.024 ms ticks late, and a `D` waits for an idle
///   line: n = 2 gives about 45 Hz), the first at once when the interval changes, 0
///   stops; lapses params.debug_lapse_s after the last `d`. `c` n: the same for `C`
///   (board nick, roll and gyro-integrated heading). `D` Status bytes are 0;
///   Voltage is the battery voltage of the last sample; ImuSample counts the `D`
///   frames sent (0 for the first), mod 32768.
/// - Low battery, as the firmware's main loop does it every 20 ms (FlightCtrl V0.8x
///   main.c; fc.h FC_STATUS_LOWBAT): while the measured voltage (0.1 V counts) is below
///   the warning threshold (params.low_voltage_warning_0p1V, per cell times the cells
///   counted at the first measurement when < 50), the low-battery flag is set and, if
///   the beeper is idle, it beeps for 6 s (pattern 0x0300); the flag clears only once
///   the voltage is back above the threshold and the beeping has ended. The firmware
///   does nothing else (no automatic descent: that is the NaviCtrl's or the PC's), and
///   the flag goes to the NaviCtrl over SPI, not into the `D` frame, so the PC sees
///   only the voltage.
/// - `b`: taken at once; in force while Config bit 0 is set, the ExternalControl
///   setting is > 128 and less than params.external_timeout_s has passed since the
///   last accepted PC request of any kind; `B` [Frame] when Frame != 0.
/// - Frames with a bad CRC, bad characters, cut short, too long, for another address,
///   with an unknown command, a short payload, or of a board-to-PC type are counted
///   in rx_counters() and otherwise ignored.
class FlightCtrlEmulator {
 public:
  /// Validates every parameter struct and the script (std::invalid_argument naming
  /// the field) and seeds the IMU from `seed`. The board starts unsubscribed, with
  /// external control off and the motors off.
  FlightCtrlEmulator(const FlightCtrlParams& params, const ImuParams& imu_params, const RcScript& rc_script,
                     uint64_t seed);
  FlightCtrlEmulator(const FlightCtrlEmulator&) = delete;
  FlightCtrlEmulator& operator=(const FlightCtrlEmulator&) = delete;

  /// At world.time_s(): acts on PC frames whose last byte has arrived, updates arming
  /// from the RC script, runs the inner loop if its period is due and sends the motor
  /// setpoints (0 = off) to `world`. Call before every physics step. `PhysicsWorld` is
  /// sim::World; a template parameter so that the board does not link the physics.
  template <typename PhysicsWorld>
  void BeforePhysicsStep(PhysicsWorld& world) { world.SetMotorSetpoints(Control(world.time_s())); }

  /// At world.time_s() after a step: samples the IMU when the inner loop is due (see
  /// Sense; the world's truth is read only then), acts on PC frames that have arrived,
  /// and queues `D` and `C` frames that are due (a due frame waits until the TX line
  /// is idle, as the firmware waits for txd_complete). `PhysicsWorld` is sim::World.
  template <typename PhysicsWorld>
  void AfterPhysicsStep(const PhysicsWorld& world) {
    const double t_s = world.time_s();
    Sense(t_s, ImuSampleDue(t_s) ? ImuTruthFromWorld(world.Truth()) : ImuTruth{});
  }

  /// The physics-free half of BeforePhysicsStep: does the same at `t_s` and returns the
  /// motor setpoints [motor units, 0 = off]. Precondition (checked, aborts): t_s never
  /// decreases.
  const sim::RotorArray& Control(double t_s);

  /// The physics-free half of AfterPhysicsStep: the same at `t_s` with the IMU truth
  /// given. The IMU is sampled once per inner-loop period, right before the loop pass
  /// that uses it (ImuSampleDue), as the firmware's main loop takes its ADC values once
  /// per pass; a sample covers the time since the previous one (the first one period;
  /// a call at the same time samples nothing) and `truth` is ignored between samples.
  /// Precondition (checked, aborts): t_s never decreases.
  void Sense(double t_s, const ImuTruth& truth);

  /// True when Sense(t_s, ...) samples the IMU: the first call, and whenever the inner
  /// loop is due at t_s.
  bool ImuSampleDue(double t_s) const;

  /// Hands the emulator `size` bytes the PC sent, read at sim time `t_s`. The bytes are
  /// decoded now (so awaiting_answer() reflects them at once) but take effect when
  /// their line time has passed. Never throws on any content; every bad frame is
  /// counted in rx_counters(). Precondition: t_s is not earlier than the last call's.
  void OnRxBytes(const uint8_t* data, size_t size, double t_s);

  /// Removes and returns in `*out` the oldest queued frame whose last byte has arrived
  /// by `t_s`; returns false when there is none. Marks V, A and D as awaiting answer.
  bool PopDueTx(double t_s, TxFrame* out);

  /// Delivery time of the oldest queued frame, or +inf when nothing is queued.
  double NextTxDelivery_s() const;

  /// True while a delivered V, A or D has not been answered: for V and A by any
  /// accepted frame, for D by a `b` frame, decoded by OnRxBytes.
  bool awaiting_answer() const { return !awaited_.empty(); }
  /// The frame PopDueTx returned last never reached the PC (a fault dropped it): no
  /// answer to it is awaited. Frames popped before it are still awaited.
  void LoseLastPopped();

  /// True when the motors run (RC armed).
  bool armed() const { return armed_; }
  /// The firmware's FC_STATUS_LOWBAT: the battery voltage is (or was, while the beeper
  /// still sounds) below the warning threshold.
  bool low_battery() const { return low_battery_; }
  /// True while the board's beeper sounds its low-battery warning.
  bool beeping() const { return now_s_ < beep_end_s_; }
  /// The low-voltage warning threshold in force [V]; 0 before the first voltage sample.
  double low_voltage_threshold_V() const { return low_voltage_threshold_V_; }
  /// True when the last ExternControl is in force at the board's current time.
  bool external_control_active() const { return ExternalActive(now_s_); }
  /// The ExternalControl setting in effect: the fixed value, or for 248-255 the RC
  /// channel of Poti1..Poti8 (Poti1 is the external-control switch, 0 or 255; the
  /// other potis are not wired and read 0).
  int external_control_value() const;
  /// The last ExternControl taken, if any.
  const std::optional<wire::mk::ExternControl>& last_extern_control() const { return extern_; }
  /// The RC transmitter outputs at the board's current time.
  const RcState& rc_state() const { return rc_; }
  /// The stick setpoint of the last inner-loop cycle (RC plus ExternControl).
  const StickSetpoint& stick_setpoint() const { return setpoint_; }
  /// The `D` interval in force [s], 0 when not subscribed.
  double debug_interval_s() const { return debug_interval_s_; }
  /// The inner loop (attitude estimate, mixer outputs).
  const InnerLoop& inner_loop() const { return loop_; }
  /// The IMU model (latest reading, biases).
  const ImuModel& imu() const { return imu_; }
  /// The motor setpoints last sent to the world [motor units, 0 = off].
  const sim::RotorArray& motor_setpoints_unit() const { return motors_; }
  /// The `D` message that would be sent now (for tests and benchmarks).
  wire::mk::DebugOut MakeDebugOut() const;
  /// Receive-side counters.
  const FlightCtrlRxCounters& rx_counters() const { return rx_counts_; }
  /// Transmit-side counters.
  const FlightCtrlTxCounters& tx_counters() const { return tx_counts_; }
  /// Sim time the board last acted at [s].
  double now_s() const { return now_s_; }
  /// The parameters in use.
  const FlightCtrlParams& params() const { return params_; }

 private:
  // A decoded PC frame waiting for its last byte to cross the line.
  struct RxPending {
    wire::mk::Message msg;
    double effective_s;
  };

  // Acts on every pending PC frame with effective time <= t_s.
  void ProcessRx(double t_s);
  // Acts on one PC message at its effective time.
  void Handle(const wire::mk::Message& msg, double t_s);
  // Encodes `msg` and queues it on the TX line, not before t_s.
  void Queue(const wire::mk::Message& msg, double t_s);
  // Periodic `D` and `C` frames and the lapse of their subscriptions.
  void ServiceSubscriptions(double t_s);
  // The 20 ms low-battery check of the firmware's main loop.
  void CheckBattery(double t_s);
  // Whether the last ExternControl is in force at t_s.
  bool ExternalActive(double t_s) const;
  // Called by the decoder for every accepted frame; t_s is its last byte's arrival.
  void OnFrame(const wire::mk::Frame& frame, double t_s);

  FlightCtrlParams params_;
  RcTransmitter rc_tx_;
  ImuModel imu_;
  InnerLoop loop_;
  SerialLine tx_line_;
  SerialLine rx_line_;
  wire::mk::FrameDecoder decoder_;

  double now_s_ = 0.0;
  double last_imu_s_ = 0.0;
  bool imu_started_ = false;
  double next_loop_s_ = 0.0;
  double last_loop_s_ = 0.0;
  bool loop_ran_ = false;
  bool armed_ = false;
  RcState rc_;
  StickSetpoint setpoint_;
  sim::RotorArray motors_{};

  // Battery voltage (the last sample) and the low-voltage warning.
  double battery_V_ = 0.0;
  bool battery_measured_ = false;
  double low_voltage_threshold_V_ = 0.0;
  double next_battery_check_s_ = 0.0;
  bool low_battery_ = false;
  double beep_end_s_ = -1.0e300;

  // Subscriptions (interval 0 = off).
  double debug_interval_s_ = 0.0;
  double debug_next_s_ = 0.0;
  double debug_renewed_s_ = 0.0;
  double data3d_interval_s_ = 0.0;
  double data3d_next_s_ = 0.0;
  double data3d_renewed_s_ = 0.0;
  uint32_t imu_frame_counter_ = 0;

  // External control and motor test.
  std::optional<wire::mk::ExternControl> extern_;
  double last_pc_frame_s_ = -1.0e300;
  sim::RotorArray motor_test_unit_{};
  double motor_test_s_ = -1.0e300;

  std::deque<RxPending> rx_pending_;
  std::deque<TxFrame> tx_queue_;
  std::deque<char> awaited_;
  bool last_popped_awaited_ = false;  // the frame PopDueTx returned last is in awaited_
  FlightCtrlRxCounters rx_counts_;
  FlightCtrlTxCounters tx_counts_;
};

}  // namespace hexsim::flightctrl
