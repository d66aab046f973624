// The MoCap pose datagram and CSV formats: exact round trips, LOST records, and bad
// input rejected with a message naming the field, file and line.
#include "bridge/hexgs/mocap_pose.h"
#include "test/scratch_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <random>

namespace hexsim::hexgs {
namespace {

using ::testing::HasSubstr;

MocapPose RandomPose(std::mt19937_64& rng, uint64_t seq) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  MocapPose p;
  p.sequence = seq;
  p.t_source_s = 1000.0 + u(rng);
  p.p_mocap_m = {u(rng), u(rng), u(rng)};
  p.q_mocap_body = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  return p;
}

bool Parse(const std::string& text, MocapPose* pose, std::string* error) {
  return ParsePoseDatagram(text.data(), text.size(), pose, error);
}

TEST(MocapPoseTest, DatagramRoundTripIsBitExact) {
  std::mt19937_64 rng(3);
  for (uint64_t seq = 1; seq <= 200; ++seq) {
    const MocapPose in = RandomPose(rng, seq);
    MocapPose out;
    std::string error;
    ASSERT_TRUE(Parse(FormatPoseDatagram(in), &out, &error)) << error;
    EXPECT_EQ(out.sequence, seq);
    EXPECT_EQ(out.t_source_s, in.t_source_s);
    EXPECT_EQ(out.p_mocap_m, in.p_mocap_m);
    EXPECT_EQ(out.q_mocap_body.coeffs(), in.q_mocap_body.coeffs());
    EXPECT_TRUE(out.tracked);
  }
}

TEST(MocapPoseTest, ParsesHandWrittenAndLostDatagrams) {
  MocapPose p;
  std::string error;
  ASSERT_TRUE(Parse("HXP1 7 12.5 1 -2 0.25 1 0 0 0", &p, &error)) << error;
  EXPECT_EQ(p.sequence, 7u);
  EXPECT_EQ(p.t_source_s, 12.5);
  EXPECT_EQ(p.p_mocap_m, Eigen::Vector3d(1, -2, 0.25));
  ASSERT_TRUE(Parse("HXP1 8 12.51 LOST\n", &p, &error)) << error;
  EXPECT_FALSE(p.tracked);
  EXPECT_EQ(p.sequence, 8u);
}

TEST(MocapPoseTest, RejectsBadDatagramsNamingTheField) {
  MocapPose p;
  std::string error;
  EXPECT_FALSE(Parse("XYZ1 7 12.5 1 2 3 1 0 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("magic"));
  EXPECT_FALSE(Parse("HXP1 7 12.5 1 abc 3 1 0 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("field 5 (Y_M)"));
  EXPECT_FALSE(Parse("HXP1 7 12.5 1 2 3 1 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("9 fields"));
  EXPECT_FALSE(Parse("HXP1 -7 12.5 1 2 3 1 0 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("SEQ"));
  EXPECT_FALSE(Parse("HXP1 7 nan 1 2 3 1 0 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("T_S"));
  EXPECT_FALSE(Parse("HXP1 7 1 1 2 3 2 0 0 0", &p, &error));
  EXPECT_THAT(error, HasSubstr("quaternion norm"));
  EXPECT_FALSE(Parse("HXP1 7 1 1 2 3 1 0 0 0\nHXP1 8", &p, &error));
  EXPECT_THAT(error, HasSubstr("control character"));
  EXPECT_FALSE(ParsePoseDatagram("", 0, &p, &error));
  const std::string big(kMaxPoseDatagramSize + 1, '1');
  EXPECT_FALSE(Parse(big, &p, &error));
}

TEST(MocapPoseTest, RandomBytesNeverCrashTheParser) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 80);
  MocapPose p;
  std::string error;
  for (int i = 0; i < 2000; ++i) {
    std::string text = "HXP1 ";
    for (int n = len(rng); n > 0; --n) text.push_back(static_cast<char>(byte(rng)));
    Parse(text, &p, &error);
  }
  SUCCEED();
}

std::string TempFile(const std::string& text) {
  const std::string path = scratch::NewDir("hexgs_pose_csv") + "/poses.csv";
  std::ofstream(path) << text;
  return path;
}

TEST(MocapPoseTest, CsvRoundTripIsBitExact) {
  std::mt19937_64 rng(5);
  const std::string path = TempFile("");
  std::vector<MocapPose> in;
  {
    PoseCsvWriter writer(path);
    for (uint64_t seq = 1; seq <= 50; ++seq) {
      in.push_back(RandomPose(rng, seq));
      in.back().t_source_s = seq * 0.005;
      in.back().tracked = seq % 10 != 0;
      writer.Write(in.back());
    }
  }
  const std::vector<MocapPose> out = ReadPoseCsv(path);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].t_source_s, in[i].t_source_s);
    EXPECT_EQ(out[i].tracked, in[i].tracked);
    if (in[i].tracked) {
      EXPECT_EQ(out[i].p_mocap_m, in[i].p_mocap_m);
      EXPECT_EQ(out[i].q_mocap_body.coeffs(), in[i].q_mocap_body.coeffs());
    }
  }
}

TEST(MocapPoseTest, CsvErrorsNameFileAndLine) {
  const std::string header = "seq,t_s,x_m,y_m,z_m,qw,qx,qy,qz,tracked\n";
  const auto error_of = [](const std::string& path) {
    try {
      ReadPoseCsv(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(TempFile("t,x\n")), HasSubstr(":1: header"));
  std::string path = TempFile(header + "1,0.1,0,0,0,1,0,0,0,1\n2,0.2,0,x,0,1,0,0,0,1\n");
  EXPECT_THAT(error_of(path), HasSubstr(path + ":3: column 'y_m'"));
  EXPECT_THAT(error_of(TempFile(header + "1,0.1,0,0,0,1,0,0\n")), HasSubstr(":2: 8 columns"));
  EXPECT_THAT(error_of(TempFile(header + "1,0.2,0,0,0,1,0,0,0,1\n2,0.1,0,0,0,1,0,0,0,1\n")),
              HasSubstr(":3: t_s goes backwards"));
  EXPECT_THAT(error_of("/nonexistent/poses.csv"), HasSubstr("/nonexistent/poses.csv: cannot open"));
}

}  // namespace
}  // namespace hexsim::hexgs
