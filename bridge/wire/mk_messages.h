// Typed MikroKopter FlightCtrl messages (stock firmware V0.84a, uart.h/uart.c, and
// wiki.mikrokopter.de/en/SerialCommands), in MikroKopter units: raw u8/s8/s16 fields
// exactly as they travel on the wire (multi-byte values little endian). Conversion to
// SI belongs to the FlightCtrl emulator and to hexfsw's configuration, not here; the
// meaning and scale of each DebugOut::analog index is in mk_debug_layout.h.
//
//   PC -> FC                          FC -> PC
//   'v' VersionRequest (empty)        'V' Version (10 bytes)
//   'a' LabelRequest  (u8 index)      'A' Label (u8 index, char[16])
//   'd' DebugRequest  (u8 interval)   'D' DebugOut (u8 Status[2], s16 Analog[32])
//   'b' ExternControl (11 bytes)      'B' Confirm (u8 Frame)
//   't' MotorTest     (u8[16])        'T' MotorTestAck (empty)
//   'c' Data3dRequest (u8 interval)   'C' Data3d (s16 Angle[3], s8 Centroid[3], s8[5])
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

#include "bridge/wire/mk_frame.h"

namespace hexsim::wire::mk {

/// Command letters of the messages below.
namespace cmd {
inline constexpr char kVersionRequest = 'v';
inline constexpr char kVersion = 'V';
inline constexpr char kLabelRequest = 'a';
inline constexpr char kLabel = 'A';
inline constexpr char kDebugRequest = 'd';
inline constexpr char kDebugOut = 'D';
inline constexpr char kExternControl = 'b';
inline constexpr char kConfirm = 'B';
inline constexpr char kMotorTest = 't';
inline constexpr char kMotorTestAck = 'T';
inline constexpr char kData3dRequest = 'c';
inline constexpr char kData3d = 'C';
}  // namespace cmd

/// Number of s16 analog values in a `D` frame.
inline constexpr size_t kAnalogCount = 32;
/// Characters in one `A` label (space padded, not NUL terminated).
inline constexpr size_t kLabelChars = 16;
/// Motor values in a `t` frame (V0.8x firmwares; older ones sent 4).
inline constexpr size_t kMotorTestCount = 16;
/// Motor values a legacy 4-motor `t` frame carries.
inline constexpr size_t kMotorTestLegacyCount = 4;
/// Firmware "milliseconds" per unit of a `d`/`c` interval: 10 ticks of 1.024 ms.
inline constexpr double kIntervalUnitS = 0.01024;

/// 'v': version request, empty payload.
struct VersionRequest {
  bool operator==(const VersionRequest&) const { return true; }
};

/// 'V': version info (struct str_VersionInfo, 10 bytes).
struct Version {
  uint8_t sw_major = 0;     ///< Firmware major version (0 for V0.84a).
  uint8_t sw_minor = 84;    ///< Firmware minor version (84 for V0.84a).
  uint8_t proto_major = 11; ///< Serial protocol major version (11 for V0.84a).
  uint8_t proto_minor = 0;  ///< Serial protocol minor version.
  uint8_t sw_patch = 0;     ///< Firmware patch letter index ('a' = 0).
  std::array<uint8_t, 5> hardware_error{};  ///< Error bits; all zero when healthy.
  bool operator==(const Version& o) const;
};

/// 'a': request of the label of one analog index.
struct LabelRequest {
  uint8_t index = 0;  ///< Analog index 0..31.
  bool operator==(const LabelRequest& o) const { return index == o.index; }
};

/// 'A': the label of one analog index, 16 characters, space padded.
struct Label {
  uint8_t index = 0;                       ///< Analog index 0..31.
  std::array<char, kLabelChars> text{};    ///< Label characters, space padded.
  /// Returns the label without its trailing spaces and NULs.
  std::string_view Trimmed() const;
  bool operator==(const Label& o) const { return index == o.index && text == o.text; }
};

/// Builds a Label from `index` and `text`, space padding it to 16 characters.
/// Precondition (checked, aborts): text.size() <= kLabelChars.
Label MakeLabel(uint8_t index, std::string_view text);

/// 'd': subscribe to `D` frames every interval x 10 firmware ms (x 10.24 ms); 0 stops.
/// The subscription lapses after 4 s unless renewed.
struct DebugRequest {
  uint8_t interval_10ms = 0;  ///< Send interval in units of kIntervalUnitS; 0 = stop.
  bool operator==(const DebugRequest& o) const { return interval_10ms == o.interval_10ms; }
};

/// 'D': debug data (struct str_DebugOut, 66 bytes; a `D` frame is 94 bytes).
struct DebugOut {
  std::array<uint8_t, 2> status{};         ///< Status bytes.
  std::array<int16_t, kAnalogCount> analog{};  ///< Analog values; see mk_debug_layout.h.
  bool operator==(const DebugOut& o) const { return status == o.status && analog == o.analog; }
};

/// 'b': ExternControl (struct str_ExternControl, 11 bytes). Used by the board only
/// when Config bit 0 is set and its ExternalControl parameter is > 128.
struct ExternControl {
  std::array<uint8_t, 2> digital{};  ///< Digital outputs.
  uint8_t remote_buttons = 0;        ///< Remote display keys.
  int8_t nick = 0;                   ///< Added (x Stick_P) to the RC nick stick.
  int8_t roll = 0;                   ///< Added (x Stick_P) to the RC roll stick.
  int8_t yaw = 0;                    ///< Added to the RC yaw stick.
  uint8_t gas = 0;                   ///< Throttle; the board uses min(RC throttle, gas).
  int8_t height = 0;                 ///< Height setpoint (unused without barometer).
  uint8_t free = 0;                  ///< Unused byte.
  uint8_t frame = 0;                 ///< Frame counter; != 0 asks for a `B` confirm.
  uint8_t config = 0;                ///< Bit 0: external control enabled.
  bool operator==(const ExternControl& o) const;
};

/// 'B': confirm of an ExternControl frame, echoing its Frame byte.
struct Confirm {
  uint8_t frame = 0;  ///< The confirmed ExternControl::frame.
  bool operator==(const Confirm& o) const { return frame == o.frame; }
};

/// 't': motor test values (0-255), applied by the board only while motors are off.
struct MotorTest {
  std::array<uint8_t, kMotorTestCount> motor{};  ///< Setpoint per motor slot.
  bool operator==(const MotorTest& o) const { return motor == o.motor; }
};

/// 'T': motor test acknowledgement, empty payload.
struct MotorTestAck {
  bool operator==(const MotorTestAck&) const { return true; }
};

/// 'c': subscribe to `C` 3D data every interval x 10 firmware ms; 0 stops.
struct Data3dRequest {
  uint8_t interval_10ms = 0;  ///< Send interval in units of kIntervalUnitS; 0 = stop.
  bool operator==(const Data3dRequest& o) const { return interval_10ms == o.interval_10ms; }
};

/// 'C': 3D attitude data (struct str_Data3D, 14 bytes).
struct Data3d {
  std::array<int16_t, 3> angle_0p1deg{};  ///< Nick, roll, heading in 0.1 deg.
  std::array<int8_t, 3> centroid{};       ///< Centroid nick, roll, yaw.
  std::array<int8_t, 5> reserve{};        ///< Reserved bytes.
  bool operator==(const Data3d& o) const;
};

/// Any of the messages above.
using Message = std::variant<VersionRequest, Version, LabelRequest, Label, DebugRequest,
                             DebugOut, ExternControl, Confirm, MotorTest, MotorTestAck,
                             Data3dRequest, Data3d>;

/// Payload sizes in bytes (before padding) of each message.
inline constexpr size_t kVersionBytes = 10;
inline constexpr size_t kLabelBytes = 1 + kLabelChars;
inline constexpr size_t kDebugOutBytes = 2 + 2 * kAnalogCount;
inline constexpr size_t kExternControlBytes = 11;
inline constexpr size_t kData3dBytes = 14;

/// Returns the command letter of `msg`'s type.
char CommandOf(const Message& msg);

/// Encodes `msg` as a frame to numeric `address` into `out`, returning the bytes
/// written; allocation free. Precondition (checked, aborts): address <= kMaxAddress
/// and capacity >= the frame size (kMaxFrameBytes always suffices).
size_t Encode(const Message& msg, uint8_t address, uint8_t* out, size_t capacity);

/// Encodes `msg` as a frame to numeric `address` by value (kFcAddress by default).
EncodedFrame Encode(const Message& msg, uint8_t address = kFcAddress);

/// Why a frame did not decode into a message.
enum class DecodeStatus {
  kOk,               ///< Decoded.
  kUnknownCommand,   ///< The command letter is none of the messages above.
  kPayloadTooShort,  ///< The payload is shorter than the message needs.
};

/// Returns a short English name for `status` ("ok", "unknown command", ...).
const char* ToString(DecodeStatus status);

/// Decodes an accepted frame into the message its command letter names; never throws.
/// Extra payload bytes (padding) are ignored. A `t` frame with 4 to 15 payload bytes
/// is the legacy 4-motor form: motors 5-16 decode as 0. On failure *out is unchanged.
DecodeStatus Decode(const Frame& frame, Message* out);

/// Decodes `frame` into `*out` when its command is T's letter and the payload is
/// long enough; returns false (and leaves *out unchanged) otherwise. Never throws.
template <typename T>
bool DecodeAs(const Frame& frame, T* out) {
  Message msg;
  if (Decode(frame, &msg) != DecodeStatus::kOk) return false;
  if (const T* typed = std::get_if<T>(&msg)) {
    *out = *typed;
    return true;
  }
  return false;
}

}  // namespace hexsim::wire::mk
