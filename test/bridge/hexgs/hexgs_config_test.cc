// hexgs's configuration file: the shipped files load, keys reach the parameters, and
// every mistake names the file, line and key.
#include "bridge/hexgs/hexgs_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hexsim::hexgs {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& text) {
  try {
    ParseHexgsConfig(text, "cfg.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(HexgsConfigTest, ShippedFilesLoadWithCorruptionOff) {
  for (const char* name : {"sim_room.yaml", "room_template.yaml"}) {
    const RelayParams p = LoadHexgsConfig(std::string(HEXSIM_SOURCE_DIR) + "/bridge/hexgs/config/" + name);
    EXPECT_EQ(p.mapping.world_north_east_down[1], "-y") << name;
    EXPECT_EQ(p.ground_station.link.downlink.mean_s, 0.0) << name;
    EXPECT_EQ(p.ground_station.noise.position_std_m, 0.0) << name;
    EXPECT_EQ(p.ground_station.link.processing_delay_s, 0.0) << name;
    EXPECT_EQ(p.sample_time, SampleTime::kReceive) << name;
  }
}

TEST(HexgsConfigTest, KeysReachTheParameters) {
  const RelayParams p = ParseHexgsConfig(R"(
mocap:
  world_axes: {north: +x, east: +z, down: -y}
  body_axes: {forward: +z, right: -x, down: -y}
  ned_origin_m: [1, 2, 3]
  sample_time: source
  latency_s: 0.004
  reorder_window_frames: 50
  max_gap_frames: 500
  source_resync_s: 0.5
ground_station:
  mode: trigger
  sampling: {rate_hz: 25}
  link: {downlink: {mean_s: 0.19, std_s: 0.06}, drop_probability: 0.1}
  noise: {position_std_m: 0.02}
  faults: {keep_one_in_n: 5}
  seed: 9
)",
                                         "cfg.yaml");
  EXPECT_EQ(p.mapping.world_north_east_down[2], "-y");
  EXPECT_EQ(p.mapping.body_forward_right_down[0], "+z");
  EXPECT_EQ(p.mapping.ned_origin_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.sample_time, SampleTime::kSource);
  EXPECT_EQ(p.latency_s, 0.004);
  EXPECT_EQ(p.sequence_reorder_frames, 50u);
  EXPECT_EQ(p.sequence_max_gap_frames, 500u);
  EXPECT_EQ(p.source_resync_s, 0.5);
  EXPECT_EQ(p.ground_station.mode, groundstation::GroundStationMode::kTrigger);
  EXPECT_EQ(p.ground_station.sampling.rate_hz, 25.0);
  EXPECT_EQ(p.ground_station.link.downlink.mean_s, 0.19);
  EXPECT_EQ(p.ground_station.link.uplink.mean_s, 0.0);
  EXPECT_EQ(p.ground_station.link.drop_probability, 0.1);
  EXPECT_EQ(p.ground_station.noise.position_std_m, 0.02);
  EXPECT_EQ(p.ground_station.faults.keep_one_in_n, 5);
  EXPECT_EQ(p.ground_station.seed, 9u);
}

TEST(HexgsConfigTest, MistakesNameFileLineAndKey) {
  EXPECT_THAT(ErrorOf("mocap:\n  latncy_s: 0.1\n"), HasSubstr("cfg.yaml:2: key 'mocap.latncy_s': unknown key"));
  EXPECT_THAT(ErrorOf("ground_station:\n  link:\n    drop_probability: 2\n"),
              HasSubstr("cfg.yaml:3: key 'ground_station.link.drop_probability': value 2.0 is outside [0.0, 1.0]"));
  EXPECT_THAT(ErrorOf("mocap:\n  sample_time: gps\n"), HasSubstr("key 'mocap.sample_time'"));
  EXPECT_THAT(ErrorOf("ground_station:\n  mode: pull\n"), HasSubstr("expected one of {push, trigger}, got 'pull'"));
  EXPECT_THAT(ErrorOf("mocap:\n  world_axes: {north: +x, east: +y, down: -z}\n"), HasSubstr("left-handed"));
  EXPECT_THAT(ErrorOf("mocap:\n  ned_origin_m: [1, 2]\n"), HasSubstr("list of 3 numbers"));
  EXPECT_THAT(ErrorOf("mocap: [1\n"), HasSubstr("cfg.yaml:"));
  EXPECT_THROW(LoadHexgsConfig("/nonexistent/hexgs.yaml"), ConfigError);
}

// The Ground Station stage has one schema: hexgs and a scenario accept and reject the
// same values (trigger_max_mismatch_s used to be allowed down to 0 in scenarios only).
TEST(HexgsConfigTest, GroundStationRangesAreTheScenarioRanges) {
  EXPECT_THAT(ErrorOf("ground_station:\n  sampling: {trigger_max_mismatch_s: 0}\n"),
              HasSubstr("value 0.0 is outside [1e-06, 10.0]"));
}

TEST(HexgsConfigTest, EffectiveConfigReadsBackToTheSameParameters) {
  RelayParams p = ParseHexgsConfig("mocap: {latency_s: 0.004, sample_time: source}\nground_station: {seed: 9}\n",
                                   "cfg.yaml");
  const std::string dump = DumpHexgsConfig(p);
  const RelayParams q = ParseHexgsConfig(dump, "dump.yaml");
  EXPECT_EQ(q.latency_s, 0.004);
  EXPECT_EQ(q.sample_time, SampleTime::kSource);
  EXPECT_EQ(q.ground_station.seed, 9u);
  EXPECT_EQ(q.mapping.world_north_east_down, p.mapping.world_north_east_down);
  EXPECT_EQ(DumpHexgsConfig(q), dump);
}

}  // namespace
}  // namespace hexsim::hexgs
