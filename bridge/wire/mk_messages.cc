#include "bridge/wire/mk_messages.h"

#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire::mk {
namespace {

// Little-endian s16 helpers (the AVR firmware's byte order).
inline void PutS16(uint8_t* p, int16_t v) {
  const uint16_t u = static_cast<uint16_t>(v);
  p[0] = static_cast<uint8_t>(u & 0xff);
  p[1] = static_cast<uint8_t>(u >> 8);
}
inline int16_t GetS16(const uint8_t* p) {
  return static_cast<int16_t>(static_cast<uint16_t>(p[0] | (p[1] << 8)));
}

// Serialises one message's payload into `out` (room for kMaxPayloadBytes); returns
// the payload size in bytes.
struct PayloadWriter {
  uint8_t* out;
  size_t operator()(const VersionRequest&) const { return 0; }
  size_t operator()(const Version& m) const {
    out[0] = m.sw_major;
    out[1] = m.sw_minor;
    out[2] = m.proto_major;
    out[3] = m.proto_minor;
    out[4] = m.sw_patch;
    std::memcpy(out + 5, m.hardware_error.data(), m.hardware_error.size());
    return kVersionBytes;
  }
  size_t operator()(const LabelRequest& m) const {
    out[0] = m.index;
    return 1;
  }
  size_t operator()(const Label& m) const {
    out[0] = m.index;
    std::memcpy(out + 1, m.text.data(), kLabelChars);
    return kLabelBytes;
  }
  size_t operator()(const DebugRequest& m) const {
    out[0] = m.interval_10ms;
    return 1;
  }
  size_t operator()(const DebugOut& m) const {
    out[0] = m.status[0];
    out[1] = m.status[1];
    for (size_t i = 0; i < kAnalogCount; ++i) PutS16(out + 2 + 2 * i, m.analog[i]);
    return kDebugOutBytes;
  }
  size_t operator()(const ExternControl& m) const {
    out[0] = m.digital[0];
    out[1] = m.digital[1];
    out[2] = m.remote_buttons;
    out[3] = static_cast<uint8_t>(m.nick);
    out[4] = static_cast<uint8_t>(m.roll);
    out[5] = static_cast<uint8_t>(m.yaw);
    out[6] = m.gas;
    out[7] = static_cast<uint8_t>(m.height);
    out[8] = m.free;
    out[9] = m.frame;
    out[10] = m.config;
    return kExternControlBytes;
  }
  size_t operator()(const Confirm& m) const {
    out[0] = m.frame;
    return 1;
  }
  size_t operator()(const MotorTest& m) const {
    std::memcpy(out, m.motor.data(), kMotorTestCount);
    return kMotorTestCount;
  }
  size_t operator()(const MotorTestAck&) const { return 0; }
  size_t operator()(const Data3dRequest& m) const {
    out[0] = m.interval_10ms;
    return 1;
  }
  size_t operator()(const Data3d& m) const {
    for (size_t i = 0; i < 3; ++i) PutS16(out + 2 * i, m.angle_0p1deg[i]);
    for (size_t i = 0; i < 3; ++i) out[6 + i] = static_cast<uint8_t>(m.centroid[i]);
    for (size_t i = 0; i < 5; ++i) out[9 + i] = static_cast<uint8_t>(m.reserve[i]);
    return kData3dBytes;
  }
};

struct CommandVisitor {
  char operator()(const VersionRequest&) const { return cmd::kVersionRequest; }
  char operator()(const Version&) const { return cmd::kVersion; }
  char operator()(const LabelRequest&) const { return cmd::kLabelRequest; }
  char operator()(const Label&) const { return cmd::kLabel; }
  char operator()(const DebugRequest&) const { return cmd::kDebugRequest; }
  char operator()(const DebugOut&) const { return cmd::kDebugOut; }
  char operator()(const ExternControl&) const { return cmd::kExternControl; }
  char operator()(const Confirm&) const { return cmd::kConfirm; }
  char operator()(const MotorTest&) const { return cmd::kMotorTest; }
  char operator()(const MotorTestAck&) const { return cmd::kMotorTestAck; }
  char operator()(const Data3dRequest&) const { return cmd::kData3dRequest; }
  char operator()(const Data3d&) const { return cmd::kData3d; }
};

}  // namespace

bool Version::operator==(const Version& o) const {
  return sw_major == o.sw_major && sw_minor == o.sw_minor && proto_major == o.proto_major &&
         proto_minor == o.proto_minor && sw_patch == o.sw_patch &&
         hardware_error == o.hardware_error;
}

bool ExternControl::operator==(const ExternControl& o) const {
  return digital == o.digital && remote_buttons == o.remote_buttons && nick == o.nick &&
         roll == o.roll && yaw == o.yaw && gas == o.gas && height == o.height &&
         free == o.free && frame == o.frame && config == o.config;
}

bool Data3d::operator==(const Data3d& o) const {
  return angle_0p1deg == o.angle_0p1deg && centroid == o.centroid && reserve == o.reserve;
}

std::string_view Label::Trimmed() const {
  size_t n = kLabelChars;
  while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\0')) --n;
  return std::string_view(text.data(), n);
}

Label MakeLabel(uint8_t index, std::string_view text) {
  HEXSIM_CHECK_MSG(text.size() <= kLabelChars, "label text longer than 16 characters");
  Label label;
  label.index = index;
  label.text.fill(' ');
  std::memcpy(label.text.data(), text.data(), text.size());
  return label;
}

char CommandOf(const Message& msg) { return std::visit(CommandVisitor{}, msg); }

size_t Encode(const Message& msg, uint8_t address, uint8_t* out, size_t capacity) {
  uint8_t payload[kMaxPayloadBytes];
  const size_t n = std::visit(PayloadWriter{payload}, msg);
  return EncodeFrame(address, CommandOf(msg), payload, n, out, capacity);
}

EncodedFrame Encode(const Message& msg, uint8_t address) {
  EncodedFrame frame;
  frame.size = Encode(msg, address, frame.bytes.data(), frame.bytes.size());
  return frame;
}

const char* ToString(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kUnknownCommand: return "unknown command";
    case DecodeStatus::kPayloadTooShort: return "payload too short";
  }
  return "invalid status";
}

DecodeStatus Decode(const Frame& frame, Message* out) {
  const uint8_t* p = frame.payload.data();
  const size_t n = frame.payload_size;
  const auto need = [n](size_t bytes) { return n >= bytes; };

  switch (frame.command) {
    case cmd::kVersionRequest:
      *out = VersionRequest{};
      return DecodeStatus::kOk;
    case cmd::kVersion: {
      if (!need(kVersionBytes)) return DecodeStatus::kPayloadTooShort;
      Version m;
      m.sw_major = p[0];
      m.sw_minor = p[1];
      m.proto_major = p[2];
      m.proto_minor = p[3];
      m.sw_patch = p[4];
      std::memcpy(m.hardware_error.data(), p + 5, m.hardware_error.size());
      *out = m;
      return DecodeStatus::kOk;
    }
    case cmd::kLabelRequest: {
      if (!need(1)) return DecodeStatus::kPayloadTooShort;
      *out = LabelRequest{p[0]};
      return DecodeStatus::kOk;
    }
    case cmd::kLabel: {
      if (!need(kLabelBytes)) return DecodeStatus::kPayloadTooShort;
      Label m;
      m.index = p[0];
      std::memcpy(m.text.data(), p + 1, kLabelChars);
      *out = m;
      return DecodeStatus::kOk;
    }
    case cmd::kDebugRequest: {
      if (!need(1)) return DecodeStatus::kPayloadTooShort;
      *out = DebugRequest{p[0]};
      return DecodeStatus::kOk;
    }
    case cmd::kDebugOut: {
      if (!need(kDebugOutBytes)) return DecodeStatus::kPayloadTooShort;
      DebugOut m;
      m.status = {p[0], p[1]};
      for (size_t i = 0; i < kAnalogCount; ++i) m.analog[i] = GetS16(p + 2 + 2 * i);
      *out = m;
      return DecodeStatus::kOk;
    }
    case cmd::kExternControl: {
      if (!need(kExternControlBytes)) return DecodeStatus::kPayloadTooShort;
      ExternControl m;
      m.digital = {p[0], p[1]};
      m.remote_buttons = p[2];
      m.nick = static_cast<int8_t>(p[3]);
      m.roll = static_cast<int8_t>(p[4]);
      m.yaw = static_cast<int8_t>(p[5]);
      m.gas = p[6];
      m.height = static_cast<int8_t>(p[7]);
      m.free = p[8];
      m.frame = p[9];
      m.config = p[10];
      *out = m;
      return DecodeStatus::kOk;
    }
    case cmd::kConfirm: {
      if (!need(1)) return DecodeStatus::kPayloadTooShort;
      *out = Confirm{p[0]};
      return DecodeStatus::kOk;
    }
    case cmd::kMotorTest: {
      // V0.8x sends 16 values; older firmwares 4 (the firmware tells them apart by length).
      if (!need(kMotorTestLegacyCount)) return DecodeStatus::kPayloadTooShort;
      MotorTest m;
      const size_t count = need(kMotorTestCount) ? kMotorTestCount : kMotorTestLegacyCount;
      std::memcpy(m.motor.data(), p, count);
      *out = m;
      return DecodeStatus::kOk;
    }
    case cmd::kMotorTestAck:
      *out = MotorTestAck{};
      return DecodeStatus::kOk;
    case cmd::kData3dRequest: {
      if (!need(1)) return DecodeStatus::kPayloadTooShort;
      *out = Data3dRequest{p[0]};
      return DecodeStatus::kOk;
    }
    case cmd::kData3d: {
      if (!need(kData3dBytes)) return DecodeStatus::kPayloadTooShort;
      Data3d m;
      for (size_t i = 0; i < 3; ++i) m.angle_0p1deg[i] = GetS16(p + 2 * i);
      for (size_t i = 0; i < 3; ++i) m.centroid[i] = static_cast<int8_t>(p[6 + i]);
      for (size_t i = 0; i < 5; ++i) m.reserve[i] = static_cast<int8_t>(p[9 + i]);
      *out = m;
      return DecodeStatus::kOk;
    }
    default:
      return DecodeStatus::kUnknownCommand;
  }
}

}  // namespace hexsim::wire::mk
