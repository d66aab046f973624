#include "sim/app/fault_schedule.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

FaultSpec Fault(FaultType type, double t_s, double duration_s) {
  FaultSpec f;
  f.type = type;
  f.t_s = t_s;
  f.duration_s = duration_s;
  if (type == FaultType::kMotorFailure) f.motor = 3;
  return f;
}

// The transitions of one Advance as their events.log texts.
std::vector<std::string> Texts(const std::vector<FaultTransition>& transitions) {
  std::vector<std::string> texts;
  for (const FaultTransition& t : transitions) texts.push_back(DescribeTransition(t));
  return texts;
}

TEST(FaultTypeTest, EveryTypeIsAChoiceUnderItsName) {
  const auto& choices = FaultTypeChoices();
  ASSERT_EQ(choices.size(), 5u);
  for (const auto& [name, type] : choices) EXPECT_STREQ(name, FaultTypeName(type));
  EXPECT_STREQ(FaultTypeName(FaultType::kGsClockStep), "gs_clock_step");
  EXPECT_EQ(choices.back().second, FaultType::kGsClockStep);
}

TEST(FaultTypeTest, OnlyTheIntervalFaultsNeedADuration) {
  EXPECT_TRUE(FaultNeedsDuration(FaultType::kMocapOutage));
  EXPECT_TRUE(FaultNeedsDuration(FaultType::kImuHiccup));
  EXPECT_TRUE(FaultNeedsDuration(FaultType::kSerialStall));
  EXPECT_FALSE(FaultNeedsDuration(FaultType::kMotorFailure));
  EXPECT_FALSE(FaultNeedsDuration(FaultType::kGsClockStep));
}

TEST(FaultActiveAtTest, StartIsInsideEndIsOutsideAndNoDurationLastsForever) {
  const FaultSpec stall = Fault(FaultType::kSerialStall, 2.0, 0.5);
  EXPECT_FALSE(FaultActiveAt(stall, 1.999));
  EXPECT_TRUE(FaultActiveAt(stall, 2.0));
  EXPECT_TRUE(FaultActiveAt(stall, 2.499));
  EXPECT_FALSE(FaultActiveAt(stall, 2.5));
  const FaultSpec motor = Fault(FaultType::kMotorFailure, 1.0, 0.0);
  EXPECT_FALSE(FaultActiveAt(motor, 0.5));
  EXPECT_TRUE(FaultActiveAt(motor, 1e6));
}

TEST(DescribeTransitionTest, MotorAndClockStepCarryTheirValueAtTheStartOnly) {
  FaultSpec motor = Fault(FaultType::kMotorFailure, 1.0, 2.0);
  motor.motor = 5;
  FaultSpec step = Fault(FaultType::kGsClockStep, 1.0, 0.0);
  step.value_s = -0.25;
  EXPECT_EQ(DescribeTransition({&motor, true}), "fault motor_failure starts (motor 5)");
  EXPECT_EQ(DescribeTransition({&motor, false}), "fault motor_failure ends");
  EXPECT_EQ(DescribeTransition({&step, true}), "fault gs_clock_step starts (-0.25 s)");
  const FaultSpec outage = Fault(FaultType::kMocapOutage, 1.0, 1.0);
  EXPECT_EQ(DescribeTransition({&outage, true}), "fault mocap_outage starts");
}

TEST(FaultScheduleTest, EachTransitionComesOnceAtTheFirstStepAtOrPastIt) {
  // GIVEN a motor failure at 1 s for 0.5 s and a serial stall at 1.25 s for 0.1 s
  FaultSchedule schedule({Fault(FaultType::kMotorFailure, 1.0, 0.5),
                          Fault(FaultType::kSerialStall, 1.25, 0.1)});
  // WHEN the schedule is advanced in steps of 0.125 s (exact in binary)
  std::vector<std::pair<double, std::vector<std::string>>> seen;
  for (int i = 1; i <= 20; ++i) {
    const double t_s = i * 0.125;
    const std::vector<FaultTransition> changes = schedule.Advance(t_s);
    if (!changes.empty()) seen.push_back({t_s, Texts(changes)});
  }
  // THEN the motor failure starts at 1 s and ends at 1.5 s; the stall starts at
  // 1.25 s and ends at 1.375 s, the first step past its end at 1.35 s; each once
  using Texts_ = std::vector<std::string>;
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0].first, 1.0);
  EXPECT_EQ(seen[0].second, Texts_{"fault motor_failure starts (motor 3)"});
  EXPECT_EQ(seen[1].first, 1.25);
  EXPECT_EQ(seen[1].second, Texts_{"fault serial_stall starts"});
  EXPECT_EQ(seen[2].first, 1.375);
  EXPECT_EQ(seen[2].second, Texts_{"fault serial_stall ends"});
  EXPECT_EQ(seen[3].first, 1.5);
  EXPECT_EQ(seen[3].second, Texts_{"fault motor_failure ends"});
}

TEST(FaultScheduleTest, AStepPastAWholeFaultGivesItsStartThenItsEndInFaultOrder) {
  // GIVEN two faults that both lie inside one long step
  FaultSchedule schedule({Fault(FaultType::kImuHiccup, 0.5, 0.2),
                          Fault(FaultType::kMotorFailure, 0.1, 0.3)});
  // WHEN the schedule jumps from 0 to 1 s
  EXPECT_TRUE(schedule.Advance(0.0).empty());
  const std::vector<std::string> texts = Texts(schedule.Advance(1.0));
  // THEN each fault gives start then end, in the order the scenario lists them
  EXPECT_EQ(texts, (std::vector<std::string>{"fault imu_hiccup starts", "fault imu_hiccup ends",
                                             "fault motor_failure starts (motor 3)",
                                             "fault motor_failure ends"}));
  // AND nothing more afterwards
  EXPECT_TRUE(schedule.Advance(5.0).empty());
}

TEST(FaultScheduleTest, AFaultWithoutDurationNeverEnds) {
  FaultSchedule schedule({Fault(FaultType::kMotorFailure, 0.0, 0.0)});
  EXPECT_EQ(Texts(schedule.Advance(0.001)),
            std::vector<std::string>{"fault motor_failure starts (motor 3)"});
  EXPECT_TRUE(schedule.Advance(1e9).empty());
  EXPECT_TRUE(schedule.Active(FaultType::kMotorFailure, 1e9));
}

TEST(FaultScheduleTest, ActiveLooksAtTheTypeAndTheInstantOnly) {
  // GIVEN two serial stalls and a hiccup
  const FaultSchedule schedule({Fault(FaultType::kSerialStall, 1.0, 0.5),
                                Fault(FaultType::kSerialStall, 3.0, 0.5),
                                Fault(FaultType::kImuHiccup, 1.2, 0.1)});
  // THEN a stall is active inside either window, not between them, whatever was
  // advanced (nothing was)
  EXPECT_TRUE(schedule.Active(FaultType::kSerialStall, 1.0));
  EXPECT_FALSE(schedule.Active(FaultType::kSerialStall, 2.0));
  EXPECT_TRUE(schedule.Active(FaultType::kSerialStall, 3.4));
  EXPECT_FALSE(schedule.Active(FaultType::kSerialStall, 3.5));
  // AND the hiccup only inside its own window
  EXPECT_TRUE(schedule.Active(FaultType::kImuHiccup, 1.25));
  EXPECT_FALSE(schedule.Active(FaultType::kImuHiccup, 1.0));
  EXPECT_FALSE(schedule.Active(FaultType::kMotorFailure, 1.25));
  // AND the names of what is active are joined in fault order
  EXPECT_EQ(schedule.ActiveNames(1.25), "serial_stall,imu_hiccup");
  EXPECT_EQ(schedule.ActiveNames(2.0), "");
}

TEST(FaultScheduleTest, BadFaultsAreInputErrorsNamingTheFault) {
  FaultSpec no_motor = Fault(FaultType::kMotorFailure, 1.0, 0.0);
  no_motor.motor = 7;
  try {
    FaultSchedule schedule({Fault(FaultType::kMocapOutage, 0.0, 1.0), no_motor});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "fault 2 (motor_failure): motor must be 1-6");
  }
  EXPECT_THROW(FaultSchedule({Fault(FaultType::kSerialStall, 1.0, 0.0)}), InputError);
  EXPECT_THROW(FaultSchedule({Fault(FaultType::kGsClockStep, -1.0, 0.0)}), InputError);
  EXPECT_THROW(FaultSchedule({Fault(FaultType::kImuHiccup, 1.0, -0.5)}), InputError);
}

TEST(FaultScheduleDeathTest, GoingBackInTimeIsABug) {
  FaultSchedule schedule({Fault(FaultType::kMotorFailure, 1.0, 0.0)});
  schedule.Advance(2.0);
  EXPECT_DEATH(schedule.Advance(1.0), "check failed: t_s >= last_t_s_");
}

}  // namespace
}  // namespace hexsim::app
