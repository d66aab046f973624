// Tests of the board's serial port through a real pty: a client opens the slave with
// termios (wire::SerialPort) as hexfsw would, sends `v`, `d`, `b` and receives `V`,
// periodic `D` and `B` with the right content and sim-time timing, while the test
// drives the board in simulation time. Also: the sim clock is published before each
// frame, frames nobody drains are dropped and counted, a missing device is a clear error.
#include "bridge/flightctrl/flightctrl_link.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "bridge/wire/mk_debug_layout.h"
#include "test/scratch_dir.h"

namespace hexsim::flightctrl {
namespace {

namespace mk = wire::mk;
namespace layout = wire::mk::layout;

constexpr double kDt_s = 0.001;
const double kByte_s = 10.0 / 57600.0;

struct Received {
  mk::Frame frame;
  double t_s;  // sim time of the step at which the client read it
};

// One board served on a pty, one client on the slave, stepped in sim time.
class PtyRig {
 public:
  PtyRig() : emu(FlightCtrlParams{}, NoiseFreeImuParams(), Armed(), 1) {
    truth.f_frd_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  truth.battery_V = 14.8;
    truth.battery_V = 14.8;
    link = FlightCtrlLink::CreatePty(&emu, &clock_writer);
    client = std::make_unique<wire::SerialPort>(link->device_path(), wire::SerialPortParams{57600});
    emu.Sense(0.0, truth);
  }
  static RcScript Armed() {
    RcScript s;
    s.arm_time_s = 0.0;
    s.throttle_unit = 200.0;
    return s;
  }
  double t() const { return step * kDt_s; }
  void ClientSend(const mk::Message& m) {
    const mk::EncodedFrame f = mk::Encode(m, mk::kFcAddress);
    ClientWrite(f.data(), f.size);
  }
  // Writes bytes and waits until the master side can read them: pty delivery goes
  // through the kernel's flip buffer, so the test waits rather than race it.
  void ClientWrite(const uint8_t* data, size_t n) {
    ASSERT_EQ(client->WriteAll(data, n, 1000).status, wire::IoStatus::kOk);
    ASSERT_TRUE(link->WaitReadable(1000));
  }
  // One step: board control, physics-free sense, the port both ways, the client reads.
  void RunTo(double t_end) {
    while (t() < t_end - 1e-12) {
      emu.Control(t());
      ++step;
      emu.Sense(t(), truth);
      ASSERT_EQ(link->Transmit(t()), LinkStatus::kOk);
      // Read until every byte written so far has arrived (bounded wait).
      uint8_t buf[512];
      while (client_bytes < link->counters().tx_bytes) {
        if (!client->WaitReadable(1000)) break;
        const wire::IoResult r = client->Read(buf, sizeof buf);
        if (r.status != wire::IoStatus::kOk) break;
        client_bytes += r.bytes;
        decoder.Feed(buf, r.bytes, [&](const mk::Frame& f) {
          received.push_back({f, t()});
          clock_at_read_us.push_back(clock_reader->NowUs());
        });
      }
      ASSERT_EQ(client_bytes, link->counters().tx_bytes);
      ASSERT_EQ(link->Receive(t()), LinkStatus::kOk);
    }
  }
  std::vector<Received> Got(char command) const {
    std::vector<Received> out;
    for (const Received& r : received) {
      if (r.frame.command == command) out.push_back(r);
    }
    return out;
  }

  std::string clock_path = scratch::NewDir("flightctrl_link_test") + "/clock";
  wire::SimClockWriter clock_writer{clock_path};
  std::unique_ptr<wire::SimClockReader> clock_reader = std::make_unique<wire::SimClockReader>(clock_path);
  FlightCtrlEmulator emu;
  ImuTruth truth;
  std::unique_ptr<FlightCtrlLink> link;
  std::unique_ptr<wire::SerialPort> client;
  mk::FrameDecoder decoder;
  long step = 0;
  uint64_t client_bytes = 0;
  std::vector<Received> received;
  std::vector<int64_t> clock_at_read_us;
};

TEST(FlightCtrlLinkTest, ClientGetsVersionDebugAndConfirmThroughARealPty) {
  PtyRig rig;
  EXPECT_EQ(rig.link->device_path().rfind("/dev/pts/", 0), 0u) << rig.link->device_path();

  // GIVEN the client asks for the version at t = 0.1 s.
  rig.RunTo(0.1);
  rig.ClientSend(mk::VersionRequest{});
  rig.RunTo(0.2);
  // THEN V arrives after the request's 6 bytes and the answer's 22 bytes of line time
  // (the board reads the request at the 0.101 step: queued 0.10110, delivered 0.10586,
  // written at the 0.106 step).
  auto v = rig.Got('V');
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NEAR(v[0].t_s, 0.106, 1e-9);
  mk::Version version;
  ASSERT_TRUE(mk::DecodeAs(v[0].frame, &version));
  EXPECT_EQ(version, FlightCtrlParams{}.version);
  EXPECT_EQ(rig.clock_at_read_us[0], 106000);  // the sim clock was published first

  // WHEN it subscribes to D every 2 x 10.24 ms at t = 0.2 s.
  rig.ClientSend(mk::DebugRequest{2});
  rig.RunTo(1.2);
  // THEN D frames arrive every 22-23 ms of sim time (21-22 firmware ticks of 1.024 ms,
  // on 1 ms steps), 94 bytes each, with the layout.
  auto d = rig.Got('D');
  ASSERT_GE(d.size(), 43u);
  EXPECT_LE(d.size(), 46u);
  EXPECT_NEAR(d[0].t_s, 0.220, 1e-9);  // read 0.201, taken 0.20274, queued 0.203, 16.3 ms on the line
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].frame.wire_size, 94);
    mk::DebugOut out;
    ASSERT_TRUE(mk::DecodeAs(d[i].frame, &out));
    EXPECT_EQ(out.analog[layout::kAccZ], -981);
    EXPECT_EQ(out.analog[layout::kImuSample], static_cast<int16_t>(i));
    EXPECT_EQ(out.analog[layout::kVoltage], 148);
    if (i > 0) {
      const double gap = d[i].t_s - d[i - 1].t_s;
      EXPECT_TRUE(std::abs(gap - 0.022) < 1e-9 || std::abs(gap - 0.023) < 1e-9) << gap;
    }
  }

  // WHEN it sends ExternControl with Frame = 5.
  mk::ExternControl b;
  b.gas = 120;
  b.config = 0x01;
  b.frame = 5;
  rig.ClientSend(b);
  rig.RunTo(1.4);
  // THEN B [5] comes back and the board flies on min(RC 200, Gas 120).
  auto c = rig.Got('B');
  ASSERT_EQ(c.size(), 1u);
  mk::Confirm confirm;
  ASSERT_TRUE(mk::DecodeAs(c[0].frame, &confirm));
  EXPECT_EQ(confirm.frame, 5);
  EXPECT_TRUE(rig.emu.external_control_active());
  EXPECT_DOUBLE_EQ(rig.emu.inner_loop().gas_in_use_unit(), 120.0);
  // D frames carry the throttle in use and motor setpoints.
  mk::DebugOut last;
  ASSERT_TRUE(mk::DecodeAs(rig.Got('D').back().frame, &last));
  EXPECT_EQ(last.analog[layout::kGas], 120);
  EXPECT_NEAR(last.analog[layout::kMotor6], 120, 2);

  // Every frame was read with the sim clock already showing its delivery step.
  ASSERT_EQ(rig.clock_at_read_us.size(), rig.received.size());
  for (size_t i = 0; i < rig.received.size(); ++i) {
    EXPECT_EQ(rig.clock_at_read_us[i], std::llround(rig.received[i].t_s * 1e6)) << i;
  }
  // Every byte the client sent was taken; nothing rejected.
  EXPECT_EQ(rig.emu.rx_counters().rejected(), 0u);
  EXPECT_EQ(rig.emu.rx_counters().framing.frames_ok, 3u);
  EXPECT_EQ(rig.link->counters().tx_dropped, 0u);
}

TEST(FlightCtrlLinkTest, ClientBytesSplitAcrossReadsAreReassembled) {
  PtyRig rig;
  rig.RunTo(0.05);
  const mk::EncodedFrame f = mk::Encode(mk::VersionRequest{}, mk::kFcAddress);
  rig.ClientWrite(f.data(), 3);
  rig.RunTo(0.06);
  rig.ClientWrite(f.data() + 3, f.size - 3);
  rig.RunTo(0.1);
  auto v = rig.Got('V');
  ASSERT_EQ(v.size(), 1u);
  // The last 3 bytes were read at 0.061: V delivered at 0.061 + 25 byte times.
  EXPECT_NEAR(v[0].t_s, std::ceil((0.061 + 25 * kByte_s) * 1000.0) / 1000.0, 1e-9);
}

TEST(FlightCtrlLinkTest, FramesNobodyReadsAreDroppedAndCounted) {
  // GIVEN a pty whose slave nobody reads and a board sending D as fast as the line allows.
  FlightCtrlEmulator emu(FlightCtrlParams{}, NoiseFreeImuParams(), RcScript{}, 1);
  auto link = FlightCtrlLink::CreatePty(&emu);
  ImuTruth truth;
  truth.f_frd_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  truth.battery_V = 14.8;
  const mk::EncodedFrame d = mk::Encode(mk::DebugRequest{1}, mk::kFcAddress);
  for (long k = 0; k <= 400000 && link->counters().tx_dropped == 0; ++k) {
    const double t = k * kDt_s;
    if (k % 3000 == 0) emu.OnRxBytes(d.data(), d.size, t);  // renew within the 4 s lapse
    emu.Control(t);
    emu.Sense(t, truth);
    ASSERT_EQ(link->Transmit(t), LinkStatus::kOk);
  }
  // THEN the port fills up, later frames are dropped whole and counted, never a hang.
  EXPECT_GT(link->counters().tx_frames, 10u);
  EXPECT_GT(link->counters().tx_dropped, 0u);
}

TEST(FlightCtrlLinkTest, MissingDeviceIsAClearError) {
  FlightCtrlEmulator emu(FlightCtrlParams{}, NoiseFreeImuParams(), RcScript{}, 1);
  const std::string path = "/dev/hexsim-no-such-tty";
  try {
    FlightCtrlLink::OpenDevice(&emu, path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hexsim::flightctrl
