#include "bridge/flightctrl/rc_transmitter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "bridge/wire/check.h"

namespace hexsim::flightctrl {
namespace {

// The valid range of a channel's value.
void ChannelRange(RcChannel c, double* lo, double* hi) {
  switch (c) {
    case RcChannel::kThrottle: *lo = 0.0; *hi = 255.0; return;
    case RcChannel::kExternalSwitch: *lo = 0.0; *hi = 255.0; return;
    default: *lo = -127.0; *hi = 127.0; return;
  }
}

}  // namespace

RcTransmitter::RcTransmitter(const RcScript& script) : script_(script) {
  // Arm/disarm times: >= 0, +inf allowed.
  if (std::isnan(script_.arm_time_s) || script_.arm_time_s < 0.0) {
    ThrowFieldError("RcScript.arm_time_s", ">= 0 (or +inf)", script_.arm_time_s);
  }
  if (std::isnan(script_.disarm_time_s) || script_.disarm_time_s < 0.0) {
    ThrowFieldError("RcScript.disarm_time_s", ">= 0 (or +inf)", script_.disarm_time_s);
  }
  RequireWithin(script_.throttle_unit, 0.0, 255.0, "RcScript.throttle_unit");
  for (size_t i = 0; i < script_.events.size(); ++i) {
    const RcEvent& e = script_.events[i];
    const std::string where = "RcScript.events[" + std::to_string(i) + "].";
    RequireFiniteNonNegative(e.t_s, where + "t_s");
    RequireFiniteNonNegative(e.ramp_s, where + "ramp_s");
    double lo, hi;
    ChannelRange(e.channel, &lo, &hi);
    RequireWithin(e.value, lo, hi, where + "value");
  }
  std::stable_sort(script_.events.begin(), script_.events.end(),
                   [](const RcEvent& a, const RcEvent& b) { return a.t_s < b.t_s; });
}

double RcTransmitter::ChannelAt(RcChannel c, double initial, double t_s) const {
  // Replay this channel's events in time order; a ramp interrupted by a later event
  // starts that event from the value reached.
  double value = initial;
  const RcEvent* active = nullptr;
  double active_from = initial;
  for (const RcEvent& e : script_.events) {
    if (e.channel != c) continue;
    if (e.t_s > t_s) break;
    if (active) {
      const double f = active->ramp_s > 0.0 ? std::min(1.0, (e.t_s - active->t_s) / active->ramp_s) : 1.0;
      value = active_from + f * (active->value - active_from);
    }
    active = &e;
    active_from = value;
  }
  if (active) {
    const double f = active->ramp_s > 0.0 ? std::min(1.0, (t_s - active->t_s) / active->ramp_s) : 1.0;
    value = active_from + f * (active->value - active_from);
  }
  return value;
}

RcState RcTransmitter::At(double t_s) const {
  RcState s;
  s.armed = t_s >= script_.arm_time_s && t_s < script_.disarm_time_s;
  s.throttle_unit = ChannelAt(RcChannel::kThrottle, script_.throttle_unit, t_s);
  s.nick_stick = ChannelAt(RcChannel::kNick, 0.0, t_s);
  s.roll_stick = ChannelAt(RcChannel::kRoll, 0.0, t_s);
  s.yaw_stick = ChannelAt(RcChannel::kYaw, 0.0, t_s);
  s.external_switch_on = ChannelAt(RcChannel::kExternalSwitch, script_.external_switch_on ? 255.0 : 0.0, t_s) != 0.0;
  return s;
}

}  // namespace hexsim::flightctrl
