// The pilot's RC transmitter, driven by a script: when the motors are started and
// stopped (the throttle/yaw stick gestures), the throttle stick level (the report's
// pilot keeps it above what the computer commands, since the board takes the lower),
// the external-control switch, and optional timed stick inputs (a pilot takeover).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace hexsim::flightctrl {

/// The transmitter controls a script can move.
enum class RcChannel {
  kThrottle,        ///< throttle stick [motor units, 0-255]
  kNick,            ///< nick stick [stick units, -127..127], positive = nose up
  kRoll,            ///< roll stick [stick units, -127..127], positive = right side down
  kYaw,             ///< yaw stick [stick units, -127..127], positive = clockwise from above
  kExternalSwitch,  ///< external-control switch: value 0 = off, anything else = on
};

/// One timed change: from `t_s` the channel moves linearly to `value` over `ramp_s`
/// (0 = a step), starting from whatever it showed at `t_s`.
struct RcEvent {
  double t_s = 0.0;
  RcChannel channel = RcChannel::kThrottle;
  double value = 0.0;
  double ramp_s = 0.0;
};

/// The script; the scenario loader fills it. Times are simulation seconds.
struct RcScript {
  double arm_time_s = 0.0;  ///< motors start (arming gesture) at this time; +inf = never
  double disarm_time_s = std::numeric_limits<double>::infinity();  ///< motors stop at this time
  double throttle_unit = 200.0;     ///< initial throttle stick [motor units]
  bool external_switch_on = true;   ///< initial position of the external-control switch
  std::vector<RcEvent> events;      ///< timed changes, any order (sorted by time, stable)
};

/// The transmitter's outputs at one instant.
struct RcState {
  bool armed = false;               ///< motors running (between arm and disarm time)
  double throttle_unit = 0.0;       ///< throttle stick [motor units]
  double nick_stick = 0.0;          ///< [stick units]
  double roll_stick = 0.0;          ///< [stick units]
  double yaw_stick = 0.0;           ///< [stick units]
  bool external_switch_on = false;  ///< external-control switch
  /// The switch as an RC channel value (0 or 255), what a Poti assigned to it reads.
  uint8_t external_switch_channel() const { return external_switch_on ? 255 : 0; }
};

/// Evaluates an RcScript at any time; stateless after construction.
class RcTransmitter {
 public:
  /// Throws hexsim::InputError naming the event index and field when a time is
  /// negative or not finite (the arm and disarm times may be +inf), a ramp is negative,
  /// the throttle is outside 0-255 or a stick outside -127..127.
  explicit RcTransmitter(const RcScript& script);

  /// The transmitter state at `t_s`; events at exactly `t_s` have started.
  RcState At(double t_s) const;

  /// The script in use (events sorted by time).
  const RcScript& script() const { return script_; }

 private:
  // The value channel `c` shows at `t_s`, given its initial value.
  double ChannelAt(RcChannel c, double initial, double t_s) const;

  RcScript script_;
};

}  // namespace hexsim::flightctrl
