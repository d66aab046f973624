#include "bridge/wire/pty_answerer.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "bridge/wire/pty.h"

namespace hexsim::wire {
namespace {

TEST(PtyAnswererTest, AnswersEveryRequestAndEndsCleanly) {
  PtyPair pty;
  const std::vector<uint8_t> answer = {'#', 'b', 'B', '\r'};
  PtyAnswerer client(pty.slave_path(), 10, answer, 5);
  const std::vector<uint8_t> request(10, 'x');
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(pty.WriteAllMaster(request.data(), request.size(), 2000).status, IoStatus::kOk);
    std::vector<uint8_t> got;
    uint8_t buffer[64];
    while (got.size() < answer.size()) {
      ASSERT_TRUE(pty.WaitMasterReadable(2000)) << "no answer to request " << i;
      const IoResult r = pty.ReadMaster(buffer, sizeof buffer);
      got.insert(got.end(), buffer, buffer + r.bytes);
    }
    EXPECT_EQ(got, answer);
  }
  EXPECT_TRUE(client.Finish());
}

TEST(PtyAnswererTest, ABadDeviceThrowsInsteadOfHanging) {
  EXPECT_THROW(PtyAnswerer("/dev/no-such-pty", 10, {'x'}, 1), std::runtime_error);
}

TEST(PtyAnswererTest, AClientLeftWithoutRequestsIsReportedAsFailed) {
  PtyPair pty;
  PtyAnswerer client(pty.slave_path(), 10, {'x'}, 1);
  EXPECT_FALSE(client.Finish());  // gives up after 2 s without a request
}

}  // namespace
}  // namespace hexsim::wire
