#include "bridge/wire/pty.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <random>
#include <string>
#include <vector>

#include "bridge/wire/mk_messages.h"
#include "bridge/wire/serial_port.h"

namespace hexsim::wire {
namespace {

// Moves `data` from a writer to a reader in one thread: writes what fits, reads what
// arrived, until everything is through (or the timeout per stall expires).
template <typename WriteFn, typename ReadFn, typename WaitFn>
std::vector<uint8_t> Pump(const std::vector<uint8_t>& data, WriteFn write, ReadFn read, WaitFn wait,
                          std::mt19937_64* rng) {
  std::vector<uint8_t> got;
  got.reserve(data.size());
  std::uniform_int_distribution<size_t> piece(1, 700);
  size_t sent = 0;
  uint8_t buf[4096];
  while (got.size() < data.size()) {
    if (sent < data.size()) {
      const size_t n = rng ? std::min(piece(*rng), data.size() - sent) : data.size() - sent;
      const IoResult w = write(data.data() + sent, n);
      EXPECT_TRUE(w.status == IoStatus::kOk || w.status == IoStatus::kWouldBlock)
          << DescribeIo(w, "writer");
      if (w.status != IoStatus::kOk && w.status != IoStatus::kWouldBlock) break;
      sent += w.bytes;
    }
    if (!wait(sent < data.size() ? 0 : 2000) && sent == data.size()) {
      ADD_FAILURE() << "stalled after " << got.size() << " of " << data.size() << " bytes";
      break;
    }
    const IoResult r = read(buf, sizeof buf);
    if (r.status == IoStatus::kOk) {
      got.insert(got.end(), buf, buf + r.bytes);
    } else if (r.status != IoStatus::kWouldBlock) {
      ADD_FAILURE() << DescribeIo(r, "reader");
      break;
    }
  }
  return got;
}

std::vector<uint8_t> RandomBytes(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<uint8_t> out(n);
  for (uint8_t& b : out) b = static_cast<uint8_t>(byte(rng));
  return out;
}

TEST(PtyTest, CreatesAUsableSlavePath) {
  PtyPair pty;
  EXPECT_GE(pty.master_fd(), 0);
  EXPECT_GE(pty.slave_fd(), 0);
  EXPECT_EQ(pty.slave_path().rfind("/dev/pts/", 0), 0u) << pty.slave_path();
  struct stat st{};
  ASSERT_EQ(::stat(pty.slave_path().c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // Our own fds are close-on-exec, so a child process cannot keep the line alive.
  EXPECT_NE(::fcntl(pty.master_fd(), F_GETFD) & FD_CLOEXEC, 0);
  EXPECT_NE(::fcntl(pty.slave_fd(), F_GETFD) & FD_CLOEXEC, 0);
}

TEST(PtyTest, AMasterAloneIsCloseOnExecAndNonBlocking) {
  PtyParams params;
  params.keep_slave_open = false;
  PtyPair pty(params);
  EXPECT_EQ(pty.slave_fd(), -1);
  EXPECT_NE(::fcntl(pty.master_fd(), F_GETFD) & FD_CLOEXEC, 0);
  EXPECT_NE(::fcntl(pty.master_fd(), F_GETFL) & O_NONBLOCK, 0);
}

TEST(PtyTest, EveryByteValuePassesUnchangedBothWays) {
  // Raw mode on both sides: no echo, no CR/LF translation, no ^C/^D/^S/^Q handling.
  PtyPair pty;
  SerialPort port(pty.slave_path());
  pty.CloseSlave();
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  const auto to_slave = Pump(
      all, [&](const uint8_t* d, size_t n) { return pty.WriteMaster(d, n); },
      [&](uint8_t* b, size_t n) { return port.Read(b, n); },
      [&](int t) { return port.WaitReadable(t); }, nullptr);
  EXPECT_EQ(to_slave, all);
  const auto to_master = Pump(
      all, [&](const uint8_t* d, size_t n) { return port.Write(d, n); },
      [&](uint8_t* b, size_t n) { return pty.ReadMaster(b, n); },
      [&](int t) { return pty.WaitMasterReadable(t); }, nullptr);
  EXPECT_EQ(to_master, all);
  // Nothing was echoed back.
  uint8_t buf[16];
  EXPECT_EQ(pty.ReadMaster(buf, sizeof buf).status, IoStatus::kWouldBlock);
  EXPECT_EQ(port.Read(buf, sizeof buf).status, IoStatus::kWouldBlock);
}

TEST(PtyTest, BulkTransferIsIntactBothWays) {
  PtyPair pty;
  SerialPort port(pty.slave_path(), SerialPortParams{57600});
  const std::vector<uint8_t> data = RandomBytes(1 << 20, 7);
  const auto down = Pump(
      data, [&](const uint8_t* d, size_t n) { return pty.WriteMaster(d, n); },
      [&](uint8_t* b, size_t n) { return port.Read(b, n); },
      [&](int t) { return port.WaitReadable(t); }, nullptr);
  EXPECT_TRUE(down == data) << "master -> slave corrupted (" << down.size() << " bytes)";
  const auto up = Pump(
      data, [&](const uint8_t* d, size_t n) { return port.Write(d, n); },
      [&](uint8_t* b, size_t n) { return pty.ReadMaster(b, n); },
      [&](int t) { return pty.WaitMasterReadable(t); }, nullptr);
  EXPECT_TRUE(up == data) << "slave -> master corrupted (" << up.size() << " bytes)";
}

TEST(PtyTest, FramesWrittenInRandomPiecesDecodeOnTheOtherSide) {
  PtyPair pty;
  SerialPort port(pty.slave_path());
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> s16(-32768, 32767);
  std::vector<uint8_t> stream;
  std::vector<mk::DebugOut> sent;
  for (int i = 0; i < 500; ++i) {
    mk::DebugOut d;
    for (int16_t& a : d.analog) a = static_cast<int16_t>(s16(rng));
    sent.push_back(d);
    const mk::EncodedFrame f = mk::Encode(d);
    stream.insert(stream.end(), f.data(), f.data() + f.size);
  }
  const auto got_bytes = Pump(
      stream, [&](const uint8_t* d, size_t n) { return pty.WriteMaster(d, n); },
      [&](uint8_t* b, size_t n) { return port.Read(b, n); },
      [&](int t) { return port.WaitReadable(t); }, &rng);
  mk::FrameDecoder decoder(mk::FrameDecoderParams{mk::kFcAddress});
  std::vector<mk::DebugOut> got;
  decoder.Feed(got_bytes.data(), got_bytes.size(), [&](const mk::Frame& f) {
    mk::DebugOut d;
    ASSERT_TRUE(mk::DecodeAs(f, &d));
    got.push_back(d);
  });
  ASSERT_EQ(got.size(), sent.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(got[i] == sent[i]) << "frame " << i;
  EXPECT_EQ(decoder.stats().rejected(), 0u);

  // And the other way, ExternControl frames from the slave (the flight software side).
  std::vector<uint8_t> up;
  for (int i = 1; i <= 200; ++i) {
    mk::ExternControl ec;
    ec.gas = static_cast<uint8_t>(i);
    ec.frame = static_cast<uint8_t>(i);
    ec.config = 1;
    const mk::EncodedFrame f = mk::Encode(ec);
    up.insert(up.end(), f.data(), f.data() + f.size);
  }
  const auto up_bytes = Pump(
      up, [&](const uint8_t* d, size_t n) { return port.Write(d, n); },
      [&](uint8_t* b, size_t n) { return pty.ReadMaster(b, n); },
      [&](int t) { return pty.WaitMasterReadable(t); }, &rng);
  int frames = 0;
  mk::FrameDecoder fc_side;
  fc_side.Feed(up_bytes.data(), up_bytes.size(), [&](const mk::Frame& f) {
    mk::ExternControl ec;
    ASSERT_TRUE(mk::DecodeAs(f, &ec));
    ++frames;
    EXPECT_EQ(ec.frame, frames);
  });
  EXPECT_EQ(frames, 200);
}

TEST(PtyTest, WriteAllWaitsForTheReader) {
  // More than the pty buffer holds: WriteAll must report a stall, not block forever.
  PtyPair pty;
  SerialPort port(pty.slave_path());
  const std::vector<uint8_t> big = RandomBytes(1 << 20, 3);
  const IoResult r = pty.WriteAllMaster(big.data(), big.size(), 50);
  EXPECT_EQ(r.status, IoStatus::kWouldBlock);
  EXPECT_GT(r.bytes, 0u);
  EXPECT_LT(r.bytes, big.size());
}

TEST(PtyTest, ClientExitShowsAsDisconnectedOnTheMaster) {
  PtyPair pty;
  {
    SerialPort port(pty.slave_path());
    pty.CloseSlave();
    const uint8_t hello[] = "hi";
    ASSERT_EQ(port.WriteAll(hello, 2, 100).status, IoStatus::kOk);
  }  // the client closes its end
  uint8_t buf[8];
  IoResult r = pty.ReadMaster(buf, sizeof buf);
  ASSERT_EQ(r.status, IoStatus::kOk);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), r.bytes), "hi");
  EXPECT_TRUE(pty.WaitMasterReadable(1000));
  r = pty.ReadMaster(buf, sizeof buf);
  EXPECT_EQ(r.status, IoStatus::kDisconnected) << DescribeIo(r, "master");
}

TEST(PtyTest, KeepSlaveOpenKeepsTheMasterReadableBeforeAClientOpens) {
  PtyPair pty;  // keep_slave_open by default
  uint8_t buf[8];
  EXPECT_EQ(pty.ReadMaster(buf, sizeof buf).status, IoStatus::kWouldBlock);
  PtyParams params;
  params.keep_slave_open = false;
  PtyPair bare(params);
  EXPECT_EQ(bare.slave_fd(), -1);
  EXPECT_EQ(bare.ReadMaster(buf, sizeof buf).status, IoStatus::kDisconnected);
}

TEST(PtyTest, ClosedMasterAndMoveAreSafe) {
  PtyPair a;
  const std::string path = a.slave_path();
  PtyPair b(std::move(a));
  EXPECT_EQ(b.slave_path(), path);
  EXPECT_EQ(a.master_fd(), -1);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  b.CloseMaster();
  b.CloseMaster();
  uint8_t buf[4];
  EXPECT_EQ(b.ReadMaster(buf, sizeof buf).status, IoStatus::kError);
  EXPECT_EQ(b.WriteMaster(buf, sizeof buf).status, IoStatus::kError);
  EXPECT_TRUE(b.WaitMasterReadable(0));
}

}  // namespace
}  // namespace hexsim::wire
