#include "sim/app/fault_schedule.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

constexpr FaultType kAllFaultTypes[] = {FaultType::kMotorFailure, FaultType::kMocapOutage,
                                        FaultType::kImuHiccup, FaultType::kSerialStall,
                                        FaultType::kGsClockStep};

}  // namespace

const char* FaultTypeName(FaultType type) {
  switch (type) {
    case FaultType::kMotorFailure: return "motor_failure";
    case FaultType::kMocapOutage: return "mocap_outage";
    case FaultType::kImuHiccup: return "imu_hiccup";
    case FaultType::kSerialStall: return "serial_stall";
    case FaultType::kGsClockStep: return "gs_clock_step";
  }
  HEXSIM_CHECK(false);
}

const schema::Choices<FaultType>& FaultTypeChoices() {
  static const schema::Choices<FaultType> kChoices = [] {
    schema::Choices<FaultType> choices;
    for (FaultType type : kAllFaultTypes) choices.emplace_back(FaultTypeName(type), type);
    return choices;
  }();
  return kChoices;
}

bool FaultNeedsDuration(FaultType type) {
  return type == FaultType::kMocapOutage || type == FaultType::kImuHiccup ||
         type == FaultType::kSerialStall;
}

bool FaultActiveAt(const FaultSpec& fault, double t_s) {
  if (t_s < fault.t_s) return false;
  return fault.duration_s <= 0.0 || t_s < fault.t_s + fault.duration_s;
}

std::string DescribeTransition(const FaultTransition& transition) {
  HEXSIM_CHECK(transition.fault != nullptr);
  const FaultSpec& f = *transition.fault;
  std::ostringstream text;
  text << "fault " << FaultTypeName(f.type) << (transition.starts ? " starts" : " ends");
  if (transition.starts && f.type == FaultType::kMotorFailure) {
    text << " (motor " << f.motor << ")";
  } else if (transition.starts && f.type == FaultType::kGsClockStep) {
    text << " (" << f.value_s << " s)";
  }
  return text.str();
}

FaultSchedule::FaultSchedule(std::vector<FaultSpec> faults)
    : faults_(std::move(faults)),
      started_(faults_.size(), false),
      ended_(faults_.size(), false),
      last_t_s_(-std::numeric_limits<double>::infinity()) {
  // Each fault as the scenario loader leaves it.
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const std::string which =
        "fault " + std::to_string(i + 1) + " (" + FaultTypeName(f.type) + "): ";
    HEXSIM_REQUIRE(std::isfinite(f.t_s) && f.t_s >= 0.0, which + "t_s must be finite and >= 0");
    HEXSIM_REQUIRE(std::isfinite(f.duration_s) && f.duration_s >= 0.0,
                   which + "duration_s must be finite and >= 0");
    HEXSIM_REQUIRE(f.type != FaultType::kMotorFailure || (f.motor >= 1 && f.motor <= 6),
                   which + "motor must be 1-6");
    HEXSIM_REQUIRE(!FaultNeedsDuration(f.type) || f.duration_s > 0.0,
                   which + "duration_s must be > 0");
  }
}

std::vector<FaultTransition> FaultSchedule::Advance(double t_s) {
  HEXSIM_CHECK(t_s >= last_t_s_);
  last_t_s_ = t_s;
  // Fault by fault: its start, then (when also passed) its end.
  std::vector<FaultTransition> transitions;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!started_[i] && t_s >= f.t_s) {
      started_[i] = true;
      transitions.push_back({&f, true});
    }
    if (started_[i] && !ended_[i] && f.duration_s > 0.0 && t_s >= f.t_s + f.duration_s) {
      ended_[i] = true;
      transitions.push_back({&f, false});
    }
  }
  return transitions;
}

bool FaultSchedule::Active(FaultType type, double t_s) const {
  for (const FaultSpec& f : faults_) {
    if (f.type == type && FaultActiveAt(f, t_s)) return true;
  }
  return false;
}

std::string FaultSchedule::ActiveNames(double t_s) const {
  std::string names;
  for (const FaultSpec& f : faults_) {
    if (!FaultActiveAt(f, t_s)) continue;
    if (!names.empty()) names += ",";
    names += FaultTypeName(f.type);
  }
  return names;
}

}  // namespace hexsim::app
