// The timed faults of a scenario, typed, and their schedule over simulation time: which
// faults are active at an instant, and which start or end as the run passes it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "bridge/schema/schema.h"

namespace hexsim::app {

/// The kinds of fault a scenario can schedule (scenarios/README.md, `faults:`).
enum class FaultType {
  kMotorFailure,  ///< one motor stops for duration_s, forever when 0
  kMocapOutage,   ///< no MoCap samples reach the Ground Station for duration_s
  kImuHiccup,     ///< the board sends no `D` frame for duration_s
  kSerialStall,   ///< no bytes cross the serial line in either direction for duration_s
  kGsClockStep,   ///< the Ground Station clock jumps by value_s
};

/// The scenario name of `type`: motor_failure, mocap_outage, imu_hiccup, serial_stall or
/// gs_clock_step.
const char* FaultTypeName(FaultType type);

/// Every FaultType by its scenario name, for the scenario schema (bridge/schema/schema.h).
const schema::Choices<FaultType>& FaultTypeChoices();

/// True for the faults that are an interval and so need duration_s > 0: mocap_outage,
/// imu_hiccup and serial_stall.
bool FaultNeedsDuration(FaultType type);

/// A timed fault: active from t_s for duration_s (0: to the end of the run).
struct FaultSpec {
  FaultType type = FaultType::kMotorFailure;
  double t_s = 0.0;         ///< start [s sim time]
  double duration_s = 0.0;  ///< how long it lasts, 0 = to the end of the run
  int motor = 0;            ///< 1-6, motor_failure only
  double value_s = 0.0;     ///< the clock jump, gs_clock_step only
};

/// True when `fault` is in effect at `t_s`: t_s >= fault.t_s and, for a fault with a
/// duration, t_s < fault.t_s + fault.duration_s.
bool FaultActiveAt(const FaultSpec& fault, double t_s);

/// One fault starting or ending.
struct FaultTransition {
  const FaultSpec* fault = nullptr;  ///< the fault, owned by the schedule (valid while it lives)
  bool starts = true;                ///< true: it starts; false: it ends
};

/// The events.log text of `transition`: "fault TYPE starts", with " (motor N)" for a
/// motor failure and " (VALUE s)" for a clock step, or "fault TYPE ends".
/// Precondition: transition.fault is not null.
std::string DescribeTransition(const FaultTransition& transition);

/// The faults of one run and which of them have started and ended so far.
class FaultSchedule {
 public:
  /// Takes the scenario's faults, in their order (which is the order of transitions
  /// that fall on the same instant). Throws hexsim::InputError naming the fault (by its
  /// index and type) when t_s or duration_s is negative or not finite, when a motor
  /// failure's motor is outside 1-6, or when an interval fault has no duration.
  explicit FaultSchedule(std::vector<FaultSpec> faults);

  /// Moves the schedule to `t_s` and returns the transitions it passed, fault by fault
  /// in their order (a fault whose start and end are both passed gives its start, then
  /// its end). A fault starts at the first call with t_s >= its t_s and ends at the
  /// first with t_s >= t_s + duration_s (never when its duration is 0); each transition
  /// is returned once. Precondition: `t_s` not smaller than at the previous call.
  std::vector<FaultTransition> Advance(double t_s);

  /// True when a fault of `type` is in effect at `t_s` (FaultActiveAt), whatever
  /// Advance has passed.
  bool Active(FaultType type, double t_s) const;

  /// Names of the faults in effect at `t_s`, in their order, joined by "," ("" when none).
  std::string ActiveNames(double t_s) const;

  /// The faults, in the order given.
  const std::vector<FaultSpec>& faults() const { return faults_; }

 private:
  std::vector<FaultSpec> faults_;
  std::vector<bool> started_, ended_;
  double last_t_s_;
};

}  // namespace hexsim::app
