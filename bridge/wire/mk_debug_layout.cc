#include "bridge/wire/mk_debug_layout.h"

#include <cstdio>

#include "bridge/wire/check.h"

namespace hexsim::wire::mk::layout {
namespace {

// Label names by index; unused indices are "Analog<idx>".
constexpr std::array<std::string_view, kAnalogCount> kNames = {
    "AngleNick", "AngleRoll", "AccNick",  "AccRoll",  "YawGyro",  "Height",   "AccZ",
    "Gas",       "Analog8",   "Voltage",  "Analog10", "Analog11", "Motor1",   "Motor2",
    "Motor3",    "Motor4",    "GyroNick", "GyroRoll", "Motor5",   "Analog19", "Analog20",
    "Analog21",  "Analog22",  "Analog23", "Analog24", "Motor6",   "ImuSample", "Analog27",
    "Analog28",  "Analog29",  "Analog30", "Analog31"};

// Printable rendering of a received label for error messages (control bytes escaped).
std::string Printable(const Label& label) {
  std::string out;
  for (const char c : label.Trimmed()) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
  }
  return out;
}

}  // namespace

std::string_view LabelName(uint8_t index) {
  HEXSIM_CHECK_MSG(index < kAnalogCount, "analog index out of range");
  return kNames[index];
}

Label BoardLabel(uint8_t index) { return MakeLabel(index, LabelName(index)); }

LayoutCheck CheckLabel(const Label& received) {
  if (received.index >= kAnalogCount) {
    return {false, "analog index " + std::to_string(received.index) +
                       ": out of range (the debug layout has 32 values)"};
  }
  const Label expected = BoardLabel(received.index);
  if (received.text == expected.text) return {};
  return {false, "analog index " + std::to_string(received.index) + ": expected label '" +
                     std::string(LabelName(received.index)) + "', board says '" +
                     Printable(received) + "'"};
}

LayoutCheck CheckLayout(const std::vector<Label>& received) {
  // Last label per index wins.
  std::array<const Label*, kAnalogCount> by_index{};
  for (const Label& label : received) {
    if (label.index < kAnalogCount) by_index[label.index] = &label;
  }
  for (const uint8_t index : kCheckedIndices) {
    if (by_index[index] == nullptr) {
      return {false, "analog index " + std::to_string(index) + ": expected label '" +
                         std::string(LabelName(index)) + "', board sent no label"};
    }
    LayoutCheck check = CheckLabel(*by_index[index]);
    if (!check.ok) return check;
  }
  return {};
}

}  // namespace hexsim::wire::mk::layout
