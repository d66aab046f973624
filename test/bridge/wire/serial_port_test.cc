#include "bridge/wire/serial_port.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/time.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "bridge/wire/pty.h"
#include "test/scratch_dir.h"

namespace hexsim::wire {
namespace {

TEST(SerialPortTest, MissingDeviceNamesThePath) {
  const std::string path = "/dev/hexsim-no-such-tty";
  try {
    SerialPort port(path);
    FAIL() << "opened a missing device";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  }
}

TEST(SerialPortTest, NonTtyIsRejectedWithThePath) {
  const std::string path = scratch::Path("serial_port_test", "not_a_tty");
  std::ofstream(path) << "plain file";
  try {
    SerialPort port(path);
    FAIL() << "opened a plain file as a serial port";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not a serial device"), std::string::npos) << what;
    EXPECT_NE(what.find(path), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(SerialPortTest, NonStandardBaudIsRejected) {
  PtyPair pty;
  try {
    SerialPort port(pty.slave_path(), SerialPortParams{12345});
    FAIL() << "accepted 12345 baud";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("12345"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(IsStandardBaud(12345));
  EXPECT_TRUE(IsStandardBaud(57600));
  EXPECT_TRUE(IsStandardBaud(115200));
  EXPECT_TRUE(IsStandardBaud(921600));
}

TEST(SerialPortTest, ConfiguresRaw8N1AtTheRequestedBaud) {
  for (const int baud : {9600, 57600, 115200, 230400}) {
    PtyParams params;
    params.raw = false;  // start from the cooked default so the port must change it
    PtyPair pty(params);
    SerialPort port(pty.slave_path(), SerialPortParams{baud});
    EXPECT_TRUE(port.is_open());
    EXPECT_EQ(port.baud(), baud);
    EXPECT_EQ(port.path(), pty.slave_path());
    termios tio{};
    ASSERT_EQ(::tcgetattr(port.fd(), &tio), 0);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
    EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
    EXPECT_EQ(tio.c_iflag & (ICRNL | IXON | INLCR), 0u);
    EXPECT_EQ(tio.c_oflag & OPOST, 0u);
    speed_t expected = baud == 9600 ? B9600 : baud == 57600 ? B57600 : baud == 115200 ? B115200 : B230400;
    EXPECT_EQ(::cfgetospeed(&tio), expected);
    EXPECT_EQ(::cfgetispeed(&tio), expected);
  }
}

TEST(SerialPortTest, ReadWithoutDataWouldBlock) {
  PtyPair pty;
  SerialPort port(pty.slave_path());
  uint8_t buf[16];
  EXPECT_EQ(port.Read(buf, sizeof buf).status, IoStatus::kWouldBlock);
  EXPECT_FALSE(port.WaitReadable(0));
  EXPECT_EQ(port.Read(buf, 0).status, IoStatus::kOk);
}

void IgnoreAlarm(int) {}

TEST(SerialPortTest, ASignalEndsTheWaitAtOnce) {
  // A loop around WaitReadable must see a stop flag set by a signal handler at once,
  // not after its whole timeout.
  PtyPair pty;
  SerialPort port(pty.slave_path());
  struct sigaction action {};
  action.sa_handler = IgnoreAlarm;  // no SA_RESTART
  struct sigaction old {};
  sigaction(SIGALRM, &action, &old);
  itimerval timer{};
  timer.it_value.tv_usec = 50000;
  setitimer(ITIMER_REAL, &timer, nullptr);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(port.WaitReadable(5000));
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sigaction(SIGALRM, &old, nullptr);
  EXPECT_LT(waited_s, 2.0);
}

TEST(SerialPortTest, DisappearingDeviceIsReported) {
  PtyPair pty;
  SerialPort port(pty.slave_path());
  pty.CloseSlave();
  pty.CloseMaster();  // like pulling the USB adapter
  EXPECT_TRUE(port.WaitReadable(1000));
  uint8_t buf[16];
  const IoResult r = port.Read(buf, sizeof buf);
  EXPECT_EQ(r.status, IoStatus::kDisconnected);
  const std::string text = DescribeIo(r, port.path());
  EXPECT_NE(text.find(port.path()), std::string::npos) << text;
  EXPECT_NE(text.find("disconnected"), std::string::npos) << text;
  const uint8_t byte = 'x';
  EXPECT_EQ(port.WriteAll(&byte, 1, 100).status, IoStatus::kDisconnected);
}

TEST(SerialPortTest, ClosedPortReportsErrorsNotCrashes) {
  PtyPair pty;
  SerialPort port(pty.slave_path());
  port.Close();
  port.Close();
  EXPECT_FALSE(port.is_open());
  uint8_t buf[4];
  EXPECT_EQ(port.Read(buf, sizeof buf).status, IoStatus::kError);
  EXPECT_EQ(port.Write(buf, sizeof buf).status, IoStatus::kError);
}

TEST(SerialPortTest, MoveTransfersOwnership) {
  PtyPair pty;
  SerialPort a(pty.slave_path());
  const int fd = a.fd();
  SerialPort b(std::move(a));
  EXPECT_EQ(b.fd(), fd);
  EXPECT_FALSE(a.is_open());  // NOLINT(bugprone-use-after-move): moved-from state is specified
  SerialPort c(pty.slave_path());
  c = std::move(b);
  EXPECT_EQ(c.fd(), fd);
}

TEST(SerialPortTest, LineTimeIsTenBitsPerByte) {
  EXPECT_DOUBLE_EQ(LineTime_s(94, 57600), 940.0 / 57600.0);  // a D frame: about 16.3 ms
  EXPECT_NEAR(LineTime_s(94, 57600), 0.01632, 1e-5);
  EXPECT_DOUBLE_EQ(LineTime_s(0, 9600), 0.0);
  EXPECT_DEATH(LineTime_s(1, 0), "baud");
}

TEST(SerialPortTest, DescribeIoNamesEveryStatus) {
  EXPECT_NE(DescribeIo({IoStatus::kOk, 3, 0}, "p").find("3 bytes"), std::string::npos);
  EXPECT_NE(DescribeIo({IoStatus::kWouldBlock, 0, 0}, "p").find("would block"), std::string::npos);
  EXPECT_NE(DescribeIo({IoStatus::kDisconnected, 0, 0}, "p").find("end of file"), std::string::npos);
  EXPECT_NE(DescribeIo({IoStatus::kError, 0, EBADF}, "p").find("Bad file"), std::string::npos);
}

}  // namespace
}  // namespace hexsim::wire
