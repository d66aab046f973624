#include "bridge/wire/mk_debug_layout.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace hexsim::wire::mk::layout {
namespace {

std::vector<Label> FullBoardTable() {
  std::vector<Label> labels;
  for (uint8_t i = 0; i < kAnalogCount; ++i) labels.push_back(BoardLabel(i));
  return labels;
}

TEST(MkDebugLayoutTest, NamedIndicesHaveTheDocumentedLabels) {
  EXPECT_EQ(LabelName(kAngleNick), "AngleNick");
  EXPECT_EQ(LabelName(kAngleRoll), "AngleRoll");
  EXPECT_EQ(LabelName(kAccNick), "AccNick");
  EXPECT_EQ(LabelName(kAccRoll), "AccRoll");
  EXPECT_EQ(LabelName(kYawGyro), "YawGyro");
  EXPECT_EQ(LabelName(kHeight), "Height");
  EXPECT_EQ(LabelName(kAccZ), "AccZ");
  EXPECT_EQ(LabelName(kGas), "Gas");
  EXPECT_EQ(LabelName(kVoltage), "Voltage");
  EXPECT_EQ(LabelName(kMotor1), "Motor1");
  EXPECT_EQ(LabelName(kMotor4), "Motor4");
  EXPECT_EQ(LabelName(kGyroNick), "GyroNick");
  EXPECT_EQ(LabelName(kGyroRoll), "GyroRoll");
  EXPECT_EQ(LabelName(kMotor5), "Motor5");
  EXPECT_EQ(LabelName(kMotor6), "Motor6");
  EXPECT_EQ(LabelName(kImuSample), "ImuSample");
  EXPECT_EQ(LabelName(8), "Analog8");
  EXPECT_EQ(LabelName(31), "Analog31");
  EXPECT_DEATH(LabelName(32), "out of range");
}

TEST(MkDebugLayoutTest, IndicesMatchTheDocumentedSlots) {
  EXPECT_EQ(kAngleNick, 0);
  EXPECT_EQ(kAccZ, 6);
  EXPECT_EQ(kVoltage, 9);
  EXPECT_EQ(kGyroNick, 16);
  EXPECT_EQ(kGyroRoll, 17);
  EXPECT_EQ(kMotor5, 18);
  EXPECT_EQ(kMotor6, 25);
  EXPECT_EQ(kImuSample, 26);
  const std::vector<int> motors(kMotorIndex.begin(), kMotorIndex.end());
  EXPECT_EQ(motors, (std::vector<int>{12, 13, 14, 15, 18, 25}));
  // Checked indices are distinct and each has a non-"Analog" name.
  std::set<uint8_t> seen(kCheckedIndices.begin(), kCheckedIndices.end());
  EXPECT_EQ(seen.size(), kCheckedIndices.size());
  for (uint8_t i : kCheckedIndices) EXPECT_NE(LabelName(i).substr(0, 6), "Analog") << int(i);
}

TEST(MkDebugLayoutTest, ScalesAreTheDocumentedUnits) {
  EXPECT_DOUBLE_EQ(kAngleDegPerCount, 0.1);
  EXPECT_DOUBLE_EQ(kAccMPerS2PerCount, 0.01);
  EXPECT_DOUBLE_EQ(kRateRadPerSPerCount, 0.001);
  EXPECT_DOUBLE_EQ(kVoltageVPerCount, 0.1);
  EXPECT_EQ(kImuSampleModulo, 32768);
  // Hover AccZ is about -981 counts of 0.01 m/s^2.
  EXPECT_NEAR(-981 * kAccMPerS2PerCount, -9.81, 1e-12);
}

TEST(MkDebugLayoutTest, BoardLabelIsSpacePadded) {
  const Label l = BoardLabel(kGyroRoll);
  EXPECT_EQ(l.index, kGyroRoll);
  EXPECT_EQ(std::string(l.text.data(), l.text.size()), "GyroRoll        ");
}

TEST(MkDebugLayoutTest, FullBoardTablePasses) {
  const LayoutCheck check = CheckLayout(FullBoardTable());
  EXPECT_TRUE(check.ok) << check.error;
  EXPECT_TRUE(check.error.empty());
}

TEST(MkDebugLayoutTest, OnlyCheckedIndicesAreRequired) {
  std::vector<Label> labels;
  for (uint8_t i : kCheckedIndices) labels.push_back(BoardLabel(i));
  labels.push_back(MakeLabel(8, "Compass Value"));  // unchecked index, any label
  EXPECT_TRUE(CheckLayout(labels).ok);
}

TEST(MkDebugLayoutTest, StockLabelIsRejectedWithIndexExpectedAndActual) {
  std::vector<Label> labels = FullBoardTable();
  labels[kGyroNick] = MakeLabel(kGyroNick, "Analog16");
  const LayoutCheck check = CheckLayout(labels);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.error, "analog index 16: expected label 'GyroNick', board says 'Analog16'");
}

TEST(MkDebugLayoutTest, MissingLabelIsNamed) {
  std::vector<Label> labels = FullBoardTable();
  labels.erase(labels.begin() + kImuSample);
  const LayoutCheck check = CheckLayout(labels);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.error, "analog index 26: expected label 'ImuSample', board sent no label");
}

TEST(MkDebugLayoutTest, LastLabelPerIndexWinsAndGarbageIsEscaped) {
  std::vector<Label> labels = FullBoardTable();
  Label bad = BoardLabel(kAccZ);
  bad.text[4] = '\x01';
  labels.push_back(bad);
  const LayoutCheck check = CheckLayout(labels);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.error, "analog index 6: expected label 'AccZ', board says 'AccZ\\x01'");
  labels.push_back(BoardLabel(kAccZ));
  EXPECT_TRUE(CheckLayout(labels).ok);
}

TEST(MkDebugLayoutTest, CheckLabelHandlesAnyIndex) {
  EXPECT_TRUE(CheckLabel(BoardLabel(3)).ok);
  const LayoutCheck out = CheckLabel(MakeLabel(200, "x"));
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("200"), std::string::npos);
  // Trailing characters matter: all 16 must match.
  Label l = BoardLabel(kGas);
  l.text[15] = 'x';
  EXPECT_FALSE(CheckLabel(l).ok);
}

}  // namespace
}  // namespace hexsim::wire::mk::layout
