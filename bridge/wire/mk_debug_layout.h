// The debug (`D` frame Analog[32]) layout of hexsim's FlightCtrl firmware: the stock
// V0.84a indices plus the nick/roll gyro rates, motors 5-6 and an IMU sample counter in
// slots the stock firmware leaves unused, each named in the `A` label table.
//
// | idx | label     | quantity (body FRD)                         | unit per count |
// |-----|-----------|---------------------------------------------|----------------|
// |  0  | AngleNick | pitch angle theta                           | 0.1 deg        |
// |  1  | AngleRoll | roll angle phi                              | 0.1 deg        |
// |  2  | AccNick   | specific force, body x                      | 0.01 m/s^2     |
// |  3  | AccRoll   | specific force, body y                      | 0.01 m/s^2     |
// |  4  | YawGyro   | yaw rate r                                  | 0.001 rad/s    |
// |  5  | Height    | 0 (no barometer)                            | -              |
// |  6  | AccZ      | specific force, body z (about -981 hovering) | 0.01 m/s^2    |
// |  7  | Gas       | throttle in use                             | 0-255          |
// |  9  | Voltage   | battery voltage                             | 0.1 V          |
// | 12-15 | Motor1..Motor4 | motor setpoints                      | 0-255          |
// | 16  | GyroNick  | pitch rate q                                | 0.001 rad/s    |
// | 17  | GyroRoll  | roll rate p                                 | 0.001 rad/s    |
// | 18  | Motor5    | motor setpoint                              | 0-255          |
// | 25  | Motor6    | motor setpoint                              | 0-255          |
// | 26  | ImuSample | IMU sample counter mod 32768                | 1              |
//
// Other indices carry 0 and the label "Analog<idx>" (e.g. "Analog8").
// Motors are numbered as in eq. (12)/(16): 1 front, then clockwise seen from above.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bridge/wire/mk_messages.h"

namespace hexsim::wire::mk::layout {

/// Analog indices of the quantities above.
inline constexpr uint8_t kAngleNick = 0;
inline constexpr uint8_t kAngleRoll = 1;
inline constexpr uint8_t kAccNick = 2;
inline constexpr uint8_t kAccRoll = 3;
inline constexpr uint8_t kYawGyro = 4;
inline constexpr uint8_t kHeight = 5;
inline constexpr uint8_t kAccZ = 6;
inline constexpr uint8_t kGas = 7;
inline constexpr uint8_t kVoltage = 9;
inline constexpr uint8_t kMotor1 = 12;
inline constexpr uint8_t kMotor2 = 13;
inline constexpr uint8_t kMotor3 = 14;
inline constexpr uint8_t kMotor4 = 15;
inline constexpr uint8_t kGyroNick = 16;
inline constexpr uint8_t kGyroRoll = 17;
inline constexpr uint8_t kMotor5 = 18;
inline constexpr uint8_t kMotor6 = 25;
inline constexpr uint8_t kImuSample = 26;

/// Analog index of motor 1..6 (element i is motor i + 1).
inline constexpr std::array<uint8_t, 6> kMotorIndex = {kMotor1, kMotor2, kMotor3,
                                                       kMotor4, kMotor5, kMotor6};

/// Scales: SI value = count x scale (documented facts of the layout).
inline constexpr double kAngleDegPerCount = 0.1;       ///< AngleNick, AngleRoll.
inline constexpr double kAccMPerS2PerCount = 0.01;     ///< AccNick, AccRoll, AccZ.
inline constexpr double kRateRadPerSPerCount = 0.001;  ///< YawGyro, GyroNick, GyroRoll.
inline constexpr double kVoltageVPerCount = 0.1;       ///< Voltage.
/// ImuSample wraps at this value (it counts 0..32767).
inline constexpr int32_t kImuSampleModulo = 32768;

/// The indices whose labels hexfsw checks before flying (every named index above).
inline constexpr std::array<uint8_t, 18> kCheckedIndices = {
    kAngleNick, kAngleRoll, kAccNick, kAccRoll, kYawGyro, kHeight, kAccZ,  kGas,   kVoltage,
    kMotor1,    kMotor2,    kMotor3,  kMotor4,  kGyroNick, kGyroRoll, kMotor5, kMotor6, kImuSample};

/// Returns the label name of analog `index` without padding (e.g. "GyroNick",
/// "Analog8"). Precondition (checked, aborts): index < kAnalogCount.
std::string_view LabelName(uint8_t index);

/// Returns the `A` message the board sends for analog `index` (name space padded to
/// 16 characters). Precondition (checked, aborts): index < kAnalogCount.
Label BoardLabel(uint8_t index);

/// Outcome of a layout check: ok, or an error naming index, expected and actual label.
struct LayoutCheck {
  bool ok = true;       ///< True when the labels match this layout.
  std::string error;    ///< Empty when ok; else e.g. "analog index 16: expected label
                        ///< 'GyroNick', board says 'Analog16'".
};

/// Checks one received label against this layout: all 16 characters must equal the
/// space-padded name. Never throws on any input.
LayoutCheck CheckLabel(const Label& received);

/// Checks the labels a board sent (in any order, duplicates allowed: the last one for
/// an index wins) against this layout: every index in kCheckedIndices must be present
/// and match; labels of other indices are not checked. The error names the first
/// offending index, in the order of kCheckedIndices. Never throws on any input.
LayoutCheck CheckLayout(const std::vector<Label>& received);

}  // namespace hexsim::wire::mk::layout
