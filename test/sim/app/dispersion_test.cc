#include "sim/app/dispersion.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "bridge/wire/check.h"
#include "sim/app/scenario.h"
#include "sim/model_params.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

std::vector<Dispersion> Read(const std::string& text) {
  return ReadDispersions(YAML::Load(text), "sweep.yaml");
}

std::string ReadError(const std::string& text) {
  try {
    Read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Draws `text`'s dispersions for `seed` against `nominal`; returns name -> value.
std::map<std::string, double> Draw(const std::string& text, uint64_t seed,
                                   const std::string& nominal = "{}", YAML::Node* root_out = nullptr) {
  YAML::Node root(YAML::NodeType::Map);
  std::map<std::string, double> out;
  for (const DrawnValue& v : DrawDispersions(Read(text), seed, YAML::Load(nominal), &root)) {
    out[v.name] = v.number;
  }
  if (root_out != nullptr) *root_out = root;
  return out;
}

TEST(DispersionTest, ADrawDependsOnTheSeedAndItsOwnNameOnly) {
  const std::string one = "{vehicle.mass_kg: {normal: {mean: 1.9, std: 0.1}}}";
  const std::string three =
      "{imu.gyro_lsb_rad_s: {uniform: [0, 1]}, vehicle.mass_kg: {normal: {mean: 1.9, std: 0.1}},"
      " environment.gust_std_m_s: {uniform: [0, 1]}}";
  for (uint64_t seed : {1, 2, 77}) {
    EXPECT_EQ(Draw(one, seed).at("vehicle.mass_kg"), Draw(three, seed).at("vehicle.mass_kg"));
  }
  EXPECT_NE(Draw(one, 1).at("vehicle.mass_kg"), Draw(one, 2).at("vehicle.mass_kg"));
  // Two parameters with the same law draw differently on the same seed.
  const auto both = Draw("{a.x: {uniform: [0, 1]}, a.y: {uniform: [0, 1]}}", 5);
  EXPECT_NE(both.at("a.x"), both.at("a.y"));
}

TEST(DispersionTest, NormalDrawsHaveTheirMeanAndStdAndStayInsideTheTruncation) {
  double sum = 0.0, sum2 = 0.0, lowest = 1e9, highest = -1e9;
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    const double x =
        Draw("{k: {normal: {mean: 2.0, std: 0.5, truncate: [1.0, 3.5]}}}", seed).at("k");
    sum += x;
    sum2 += x * x;
    lowest = std::min(lowest, x);
    highest = std::max(highest, x);
  }
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  // A normal truncated at -2 and +3 sigma: mean 2 + 0.5 x 0.0498, std 0.5 x 0.933.
  EXPECT_NEAR(mean, 2.0249, 0.02);
  EXPECT_NEAR(std, 0.4665, 0.02);
  EXPECT_GE(lowest, 1.0);
  EXPECT_LE(highest, 3.5);
  EXPECT_LT(lowest, 1.1);  // the truncation is reached, not far inside
}

TEST(DispersionTest, RelativeLawsScaleTheNominalValue) {
  const std::string nominal = "{vehicle: {k_F: 2.0e-4}}";
  for (int seed = 0; seed < 200; ++seed) {
    const double k = Draw("{vehicle.k_F: {uniform: {scale: [0.9, 1.1]}}}", seed, nominal).at("vehicle.k_F");
    EXPECT_GE(k, 1.8e-4);
    EXPECT_LE(k, 2.2e-4);
  }
  // std 0 gives the nominal times the scale exactly.
  EXPECT_DOUBLE_EQ(Draw("{vehicle.k_F: {normal: {scale: 1.5, std: 0}}}", 3, nominal).at("vehicle.k_F"), 3.0e-4);
}

TEST(DispersionTest, AListKeyDrawsEachElementOnItsOwnStream) {
  YAML::Node root;
  const auto drawn = Draw("{vehicle.motor_thrust_scale: {normal: {scale: 1, std: 0.1}}}", 9,
                          "{vehicle: {motor_thrust_scale: [1, 1, 1, 1, 1, 0.5]}}", &root);
  ASSERT_EQ(drawn.size(), 6u);
  std::set<double> distinct;
  for (int i = 0; i < 6; ++i) distinct.insert(drawn.at("vehicle.motor_thrust_scale." + std::to_string(i)));
  EXPECT_EQ(distinct.size(), 6u);
  ASSERT_TRUE(root["vehicle"]["motor_thrust_scale"].IsSequence());
  EXPECT_DOUBLE_EQ(root["vehicle"]["motor_thrust_scale"][5].as<double>(),
                   drawn.at("vehicle.motor_thrust_scale.5"));
  EXPECT_NEAR(drawn.at("vehicle.motor_thrust_scale.5"), 0.5, 0.2);
  // One element alone: its stream is the same as in the whole list, and the list is
  // copied from the nominal tree with only that element changed.
  YAML::Node one;
  const auto element = Draw("{vehicle.motor_thrust_scale.5: {normal: {scale: 1, std: 0.1}}}", 9,
                            "{vehicle: {motor_thrust_scale: [1, 1, 1, 1, 1, 0.5]}}", &one);
  EXPECT_EQ(element.at("vehicle.motor_thrust_scale.5"), drawn.at("vehicle.motor_thrust_scale.5"));
  EXPECT_EQ(one["vehicle"]["motor_thrust_scale"][0].as<double>(), 1.0);
}

TEST(DispersionTest, AChoicePicksEveryValueAboutEquallyOften) {
  std::map<std::string, int> picks;
  for (int seed = 0; seed < 3000; ++seed) {
    YAML::Node root(YAML::NodeType::Map);
    const auto drawn = DrawDispersions(Read("{ground_station.mode: {choice: [push, trigger, push2]}}"),
                                       seed, YAML::Load("{}"), &root);
    ++picks[root["ground_station"]["mode"].as<std::string>()];
    EXPECT_TRUE(std::isnan(drawn[0].number));
  }
  ASSERT_EQ(picks.size(), 3u);
  for (const auto& [value, count] : picks) EXPECT_NEAR(count, 1000, 100) << value;
}

TEST(DispersionTest, MalformedLawsNameTheFileLineAndKey) {
  EXPECT_EQ(ReadError("a.b: {normal: {mean: 1}}"), "sweep.yaml:1: dispersions.a.b: normal needs std");
  EXPECT_NE(ReadError("a.b: {gauss: {mean: 1, std: 2}}").find("unknown law 'gauss'"), std::string::npos);
  EXPECT_NE(ReadError("a.b: {normal: {mean: 1, scale: 1, std: 1}}").find("exactly one of mean and scale"),
            std::string::npos);
  EXPECT_NE(ReadError("a.b: {normal: {mean: 1, std: -1}}").find("std must be >= 0"), std::string::npos);
  EXPECT_NE(ReadError("a.b: {uniform: [2, 1]}").find("lo <= hi"), std::string::npos);
  EXPECT_NE(ReadError("a.b: {choice: []}").find("non-empty"), std::string::npos);
  EXPECT_NE(ReadError("a.b: {normal: {mean: 1, std: 1, sdt: 2}}").find("unknown field 'sdt'"),
            std::string::npos);
  EXPECT_NE(ReadError("a.b: {normal: {mean: 5, std: 1, truncate: [0, 1]}}").find("must contain"),
            std::string::npos);
  EXPECT_NE(ReadError("\n\nseed: {uniform: [1, 9]}").find("sweep.yaml:3: dispersions.seed: cannot be dispersed"),
            std::string::npos);
  EXPECT_NE(ReadError("a.b: {normal: {mean: x, std: 1}}").find("mean must be a finite number"),
            std::string::npos);
}

TEST(DispersionTest, ARelativeLawWithoutANominalValueIsAnError) {
  try {
    Draw("{fsw.control.gain: {normal: {scale: 1, std: 0.1}}}", 1, "{fsw: {}}");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dispersions.fsw.control.gain: fsw.control.gain has no numeric nominal"),
              std::string::npos)
        << e.what();
  }
}

TEST(DispersionTest, DispersedMetricsNestByTheDotsOfEachName) {
  const nlohmann::json m = DispersedMetrics({{"vehicle.mass_kg", 1.9, "1.9"},
                                             {"vehicle.motor_thrust_scale.2", 0.95, "0.95"},
                                             {"ground_station.mode", NAN, "trigger"}});
  EXPECT_EQ(m["vehicle"]["mass_kg"].get<double>(), 1.9);
  EXPECT_EQ(m["vehicle"]["motor_thrust_scale"]["2"].get<double>(), 0.95);
  EXPECT_EQ(m["ground_station"]["mode"].get<std::string>(), "trigger");
}

// Scenario files with dispersions.

std::string WriteScenario(const std::string& name, const std::string& text) {
  const std::string path =
      scratch::Path("dispersion_test", name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

TEST(DispersionScenarioTest, DrawnValuesAreInPlaceAndScaleTheModelsValues) {
  const std::string path = WriteScenario("dispersed", R"(name: d
duration_s: 5
seed: 11
vehicle: {mass_kg: 2.0}
dispersions:
  vehicle.mass_kg: {normal: {scale: 1.0, std: 0.05}}
  vehicle.k_F: {uniform: {scale: [0.9, 1.1]}}
  battery.initial_soc: {uniform: [0.5, 0.9]}
  imu.acc_noise_density_m_s2_rt_hz: {normal: {scale: 2, std: 0}}
  initial.position_ned_m: {uniform: [-0.5, 0.5]}
)");
  const Scenario s = LoadScenario(path);
  const sim::ModelNominals model = sim::ReadModelNominals(sim::DefaultRoomModelPath());
  const Scenario same = LoadScenario(path, {"seed=11"});
  ASSERT_EQ(s.dispersed.size(), 7u);
  std::map<std::string, double> drawn;
  for (const DrawnValue& v : s.dispersed) drawn[v.name] = v.number;
  // The scenario's own mass is the nominal of its scale law, the model's k_F of the other.
  EXPECT_EQ(s.world.param_overrides.at("mass_kg"), drawn.at("vehicle.mass_kg"));
  EXPECT_NEAR(drawn.at("vehicle.mass_kg"), 2.0, 0.3);
  EXPECT_GE(drawn.at("vehicle.k_F"), 0.9 * model.vehicle.at("k_F"));
  EXPECT_LE(drawn.at("vehicle.k_F"), 1.1 * model.vehicle.at("k_F"));
  EXPECT_EQ(s.world.param_overrides.at("k_F"), drawn.at("vehicle.k_F"));
  EXPECT_EQ(s.world.battery.given.initial_soc, drawn.at("battery.initial_soc"));
  EXPECT_DOUBLE_EQ(s.imu.acc_noise_density_m_s2_rt_hz, 2 * flightctrl::ImuParams().acc_noise_density_m_s2_rt_hz);
  EXPECT_EQ(s.initial.p_ned_m.x(), drawn.at("initial.position_ned_m.0"));
  // Another seed, other values; the same seed, the same values.
  const Scenario other = LoadScenario(path, {"seed=12"});
  EXPECT_NE(other.world.param_overrides.at("k_F"), s.world.param_overrides.at("k_F"));
  EXPECT_EQ(same.world.param_overrides.at("k_F"), s.world.param_overrides.at("k_F"));
}

TEST(DispersionScenarioTest, TheEffectiveScenarioLoadsBackWithoutDrawingAgain) {
  const std::string path = WriteScenario("dumped", R"(name: d
duration_s: 5
seed: 4
dispersions:
  vehicle.k_F: {normal: {scale: 1.0, std: 0.05}}
  environment.wind_ned_m_s: {normal: {mean: 0, std: 0.5}}
)");
  const Scenario s = LoadScenario(path);
  const std::string text = DumpScenario(s);
  EXPECT_EQ(text.rfind("# The values drawn by the dispersions of ", 0), 0u) << text;
  EXPECT_EQ(text.find("dispersions:"), std::string::npos);
  const Scenario back = LoadScenario(WriteScenario("dumped_back", text));
  EXPECT_TRUE(back.dispersed.empty());
  EXPECT_EQ(back.world.param_overrides.at("k_F"), s.world.param_overrides.at("k_F"));
  EXPECT_EQ(back.world.environment.wind_world_m_s, s.world.environment.wind_world_m_s);
}

TEST(DispersionScenarioTest, ABadDrawnValueNamesTheDispersionThatDrewIt) {
  const std::string path = WriteScenario("baddraw", R"(name: d
duration_s: 5
dispersions:
  ground_station.link.drop_probability: {uniform: [2, 3]}
)");
  try {
    LoadScenario(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":4: dispersions.ground_station.link.drop_probability drew "), std::string::npos)
        << what;
    EXPECT_NE(what.find("key 'ground_station.link.drop_probability'"), std::string::npos) << what;
  }
}

TEST(DispersionScenarioTest, ABadDrawnListNamesEveryElementItDrew) {
  const std::string path = WriteScenario("badlist", R"(name: d
duration_s: 5
dispersions:
  vehicle.motor_thrust_scale: {uniform: [2.5, 3]}
)");
  try {
    LoadScenario(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":4: dispersions.vehicle.motor_thrust_scale drew [2."), std::string::npos) << what;
    const std::string list = what.substr(what.find("drew ["), what.find(']') - what.find("drew ["));
    EXPECT_EQ(std::count(list.begin(), list.end(), ','), 5) << what;  // six elements
  }
}

}  // namespace
}  // namespace hexsim::app
