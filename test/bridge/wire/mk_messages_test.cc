#include "bridge/wire/mk_messages.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace hexsim::wire::mk {
namespace {

// Decodes the single frame in `f` (asserting there is exactly one).
Frame DecodeOne(const EncodedFrame& f) {
  FrameDecoder decoder;
  std::vector<Frame> frames;
  decoder.Feed(f.data(), f.size, [&](const Frame& fr) { frames.push_back(fr); });
  EXPECT_EQ(frames.size(), 1u);
  return frames.empty() ? Frame{} : frames[0];
}

Message RoundTrip(const Message& msg, uint8_t address = kFcAddress) {
  const EncodedFrame f = Encode(msg, address);
  const Frame frame = DecodeOne(f);
  EXPECT_EQ(frame.address, address);
  EXPECT_EQ(frame.command, CommandOf(msg));
  Message out;
  EXPECT_EQ(Decode(frame, &out), DecodeStatus::kOk);
  return out;
}

TEST(MkMessagesTest, KnownGoodMessagesEncodeExactly) {
  EXPECT_EQ(Encode(VersionRequest{}).str(), "#bv@x\r");
  EXPECT_EQ(Encode(DebugRequest{10}).str(), "#bd?]==D|\r");
  EXPECT_EQ(Encode(Confirm{1}).str(), "#bB=M==DH\r");
  EXPECT_EQ(Encode(MotorTestAck{}).str(), "#bT@V\r");
  ExternControl ec;
  ec.nick = 5;
  ec.roll = -7;
  ec.gas = 100;
  ec.frame = 1;
  ec.config = 1;
  EXPECT_EQ(Encode(ec).str(), "#bb====>\\a=V====MA=Qe\r");
}

TEST(MkMessagesTest, KnownExternControlFrameDecodesToItsFields) {
  const std::string wire = "#bb====>\\a=V====MA=Qe\r";
  FrameDecoder decoder;
  ExternControl ec;
  bool got = false;
  decoder.Feed(reinterpret_cast<const uint8_t*>(wire.data()), wire.size(),
               [&](const Frame& f) { got = DecodeAs(f, &ec); });
  ASSERT_TRUE(got);
  EXPECT_EQ(ec.nick, 5);
  EXPECT_EQ(ec.roll, -7);
  EXPECT_EQ(ec.gas, 100);
  EXPECT_EQ(ec.frame, 1);
  EXPECT_EQ(ec.config, 1);
  EXPECT_EQ(ec.yaw, 0);
}

TEST(MkMessagesTest, FrameSizesMatchTheFirmware) {
  EXPECT_EQ(Encode(DebugOut{}).size, 94u);       // DESIGN.md: a D frame is always 94 bytes
  EXPECT_EQ(Encode(ExternControl{}).size, 22u);  // 11 bytes -> 16 chars
  EXPECT_EQ(Encode(Version{}).size, 22u);        // 10 bytes -> 16 chars
  EXPECT_EQ(Encode(Label{}).size, 30u);          // 17 bytes -> 24 chars
  EXPECT_EQ(Encode(MotorTest{}).size, 30u);      // 16 bytes -> 24 chars
  EXPECT_EQ(Encode(Data3d{}).size, 26u);         // 14 bytes -> 20 chars
}

TEST(MkMessagesTest, DebugOutIsLittleEndian) {
  DebugOut d;
  d.status = {0x12, 0x34};
  d.analog[0] = -981;
  d.analog[31] = 0x1234;
  const Frame f = DecodeOne(Encode(d));
  ASSERT_GE(f.payload_size, kDebugOutBytes);
  EXPECT_EQ(f.payload[0], 0x12);
  EXPECT_EQ(f.payload[1], 0x34);
  EXPECT_EQ(f.payload[2], static_cast<uint8_t>(-981 & 0xff));
  EXPECT_EQ(f.payload[3], static_cast<uint8_t>((-981 >> 8) & 0xff));
  EXPECT_EQ(f.payload[64], 0x34);
  EXPECT_EQ(f.payload[65], 0x12);
}

TEST(MkMessagesTest, PointerEncodeMatchesByValue) {
  DebugOut d;
  for (size_t i = 0; i < kAnalogCount; ++i) d.analog[i] = static_cast<int16_t>(i * 1000 - 16000);
  uint8_t buf[kMaxFrameBytes];
  const size_t n = Encode(d, kFcAddress, buf, sizeof buf);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(buf), n), Encode(d).str());
}

TEST(MkMessagesTest, LabelsArePaddedAndTrimmed) {
  const Label l = MakeLabel(16, "GyroNick");
  EXPECT_EQ(std::string(l.text.data(), l.text.size()), "GyroNick        ");
  EXPECT_EQ(l.Trimmed(), "GyroNick");
  const Label full = MakeLabel(1, "0123456789abcdef");
  EXPECT_EQ(full.Trimmed(), "0123456789abcdef");
  EXPECT_DEATH(MakeLabel(0, "seventeen chars!!"), "check failed: .*label text longer than 16 characters");
  const Message back = RoundTrip(l);
  EXPECT_EQ(std::get<Label>(back), l);
}

TEST(MkMessagesTest, ShortPayloadAndUnknownCommandAreReported) {
  Message out = Confirm{77};
  // A 'D' frame with only 3 payload bytes.
  const uint8_t three[3] = {1, 2, 3};
  FrameDecoder decoder;
  const EncodedFrame shortd = EncodeFrame(kFcAddress, 'D', three, 3);
  Frame f;
  decoder.Feed(shortd.data(), shortd.size, [&](const Frame& fr) { f = fr; });
  EXPECT_EQ(Decode(f, &out), DecodeStatus::kPayloadTooShort);
  EXPECT_EQ(std::get<Confirm>(out).frame, 77);  // unchanged
  DebugOut d;
  EXPECT_FALSE(DecodeAs(f, &d));

  const EncodedFrame unknown = EncodeFrame(kFcAddress, 'Q', three, 3);
  decoder.Feed(unknown.data(), unknown.size, [&](const Frame& fr) { f = fr; });
  EXPECT_EQ(Decode(f, &out), DecodeStatus::kUnknownCommand);
  EXPECT_STREQ(ToString(DecodeStatus::kUnknownCommand), "unknown command");
  EXPECT_STREQ(ToString(DecodeStatus::kPayloadTooShort), "payload too short");
  EXPECT_STREQ(ToString(DecodeStatus::kOk), "ok");

  // An empty 'B' (confirm needs one byte).
  const EncodedFrame emptyb = EncodeFrame(kFcAddress, 'B', nullptr, 0);
  decoder.Feed(emptyb.data(), emptyb.size, [&](const Frame& fr) { f = fr; });
  EXPECT_EQ(Decode(f, &out), DecodeStatus::kPayloadTooShort);
}

TEST(MkMessagesTest, DecodeAsRejectsOtherTypes) {
  const Frame f = DecodeOne(Encode(Confirm{9}));
  DebugOut d;
  EXPECT_FALSE(DecodeAs(f, &d));
  Confirm c;
  ASSERT_TRUE(DecodeAs(f, &c));
  EXPECT_EQ(c.frame, 9);
}

TEST(MkMessagesTest, LegacyFourMotorTestDecodes) {
  const uint8_t four[4] = {10, 20, 30, 40};
  const Frame f = DecodeOne(EncodeFrame(kFcAddress, 't', four, 4));
  MotorTest m;
  ASSERT_TRUE(DecodeAs(f, &m));
  EXPECT_EQ(m.motor[0], 10);
  EXPECT_EQ(m.motor[3], 40);
  for (size_t i = 4; i < kMotorTestCount; ++i) EXPECT_EQ(m.motor[i], 0) << i;
}

TEST(MkMessagesTest, CommandLettersAreDistinct) {
  const std::vector<Message> all = {VersionRequest{}, Version{},   LabelRequest{}, Label{},
                                    DebugRequest{},   DebugOut{},  ExternControl{}, Confirm{},
                                    MotorTest{},      MotorTestAck{}, Data3dRequest{}, Data3d{}};
  EXPECT_EQ(std::string("vVaAdDbBtTcC"), [&] {
    std::string s;
    for (const Message& m : all) s += CommandOf(m);
    return s;
  }());
}

// Seeded property test: every message type survives encode -> decode with random fields.
class MkMessagesRandomTest : public ::testing::Test {
 protected:
  std::mt19937_64 rng{0x4D4B2011};
  uint8_t U8() { return static_cast<uint8_t>(std::uniform_int_distribution<int>(0, 255)(rng)); }
  int8_t S8() { return static_cast<int8_t>(U8()); }
  int16_t S16() { return static_cast<int16_t>(std::uniform_int_distribution<int>(-32768, 32767)(rng)); }

  Message RandomOf(size_t type) {
    switch (type) {
      case 0: return VersionRequest{};
      case 1: {
        Version v{U8(), U8(), U8(), U8(), U8(), {}};
        for (uint8_t& b : v.hardware_error) b = U8();
        return v;
      }
      case 2: return LabelRequest{U8()};
      case 3: {
        Label l;
        l.index = U8();
        for (char& c : l.text) c = static_cast<char>(U8());
        return l;
      }
      case 4: return DebugRequest{U8()};
      case 5: {
        DebugOut d;
        d.status = {U8(), U8()};
        for (int16_t& a : d.analog) a = S16();
        return d;
      }
      case 6: {
        ExternControl e;
        e.digital = {U8(), U8()};
        e.remote_buttons = U8();
        e.nick = S8();
        e.roll = S8();
        e.yaw = S8();
        e.gas = U8();
        e.height = S8();
        e.free = U8();
        e.frame = U8();
        e.config = U8();
        return e;
      }
      case 7: return Confirm{U8()};
      case 8: {
        MotorTest m;
        for (uint8_t& b : m.motor) b = U8();
        return m;
      }
      case 9: return MotorTestAck{};
      case 10: return Data3dRequest{U8()};
      default: {
        Data3d d;
        for (int16_t& a : d.angle_0p1deg) a = S16();
        for (int8_t& c : d.centroid) c = S8();
        for (int8_t& r : d.reserve) r = S8();
        return d;
      }
    }
  }
};

TEST_F(MkMessagesRandomTest, EveryTypeRoundTrips) {
  for (size_t type = 0; type < std::variant_size_v<Message>; ++type) {
    for (int trial = 0; trial < 300; ++trial) {
      const Message msg = RandomOf(type);
      ASSERT_EQ(msg.index(), type);
      const uint8_t address = static_cast<uint8_t>(std::uniform_int_distribution<int>(0, kMaxAddress)(rng));
      const Message back = RoundTrip(msg, address);
      ASSERT_EQ(back, msg) << "type " << type << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace hexsim::wire::mk
