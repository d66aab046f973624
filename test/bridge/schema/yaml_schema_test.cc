// The YAML visitors of the parameter schemas, on a small schema that uses every kind
// of declaration: values reach the struct, every mistake names file, line and key (or
// the override), the writer's text reads back to the same struct, and the lister
// gives the catalogue of keys with ranges and defaults.
#include "bridge/schema/yaml_schema.h"
#include "test/scratch_dir.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace hexsim::schema {
namespace {

using ::testing::HasSubstr;

enum class Mode { kPush, kTrigger };

struct Leg {
  double length_m = 1.0;
  bool reversed = false;
};

struct Params {
  double rate_hz = 10.0;
  int count = 3;
  uint64_t seed = 7;
  bool enabled = true;
  std::string label = "hexa";
  Mode mode = Mode::kPush;
  std::array<double, 3> gains = {1.0, 2.0, 3.0};
  Eigen::Vector3d p_ned_m = Eigen::Vector3d(0.5, -0.5, 0.0);
  std::vector<std::array<double, 2>> table = {{0.0, 1.0}};
  std::vector<Leg> legs;
  double inner_s = 0.25;
};

template <class V>
void VisitParams(V& v, Params& p) {
  v.Num("rate_hz", p.rate_hz, 0.1, 100);
  v.Int("count", p.count, 0, 10);
  v.Int("seed", p.seed, 0, 1LL << 62);
  v.Bool("enabled", p.enabled);
  v.Str("label", p.label);
  v.Choice("mode", p.mode, Choices<Mode>{{"push", Mode::kPush}, {"trigger", Mode::kTrigger}});
  v.Nums("gains", p.gains, -10, 10);
  v.Nums("p_ned_m", p.p_ned_m, -100, 100);
  v.Rows("table", p.table, -1e3, 1e3);
  v.List("legs", p.legs, [&](Leg& leg) {
    v.Required("length_m");
    v.Num("length_m", leg.length_m, 0, 50);
    v.Bool("reversed", leg.reversed);
  });
  v.Section("inner", [&] { v.Num("delay_s", p.inner_s, 0, 1); });
}

auto Visit = [](auto& v, Params& p) { VisitParams(v, p); };

Params Read(const std::string& text, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = ParseYamlText(text, "p.yaml");
  std::map<std::string, std::string> applied;
  for (const std::string& o : overrides) applied.insert(ApplyOverride(root, o));
  Params p;
  ReadParams(root, "p.yaml", applied, p, Visit);
  return p;
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    Read(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlReaderTest, ValuesReachTheStructAndAbsentKeysKeepDefaults) {
  const Params p = Read(R"(
rate_hz: 25
count: 4
seed: 4611686018427387904
label: six
mode: trigger
gains: [0.5, -1, 2]
table: [[1, 2], [3, 4]]
legs: [{length_m: 2, reversed: true}, {length_m: 3}]
inner: {delay_s: 0.5}
)");
  EXPECT_EQ(p.rate_hz, 25.0);
  EXPECT_EQ(p.count, 4);
  EXPECT_EQ(p.seed, uint64_t{1} << 62);
  EXPECT_TRUE(p.enabled);  // default
  EXPECT_EQ(p.label, "six");
  EXPECT_EQ(p.mode, Mode::kTrigger);
  EXPECT_EQ(p.gains[1], -1.0);
  EXPECT_EQ(p.p_ned_m, Eigen::Vector3d(0.5, -0.5, 0.0));  // default
  ASSERT_EQ(p.table.size(), 2u);
  EXPECT_EQ(p.table[1][0], 3.0);
  ASSERT_EQ(p.legs.size(), 2u);
  EXPECT_TRUE(p.legs[0].reversed);
  EXPECT_EQ(p.legs[1].length_m, 3.0);
  EXPECT_EQ(p.inner_s, 0.5);
  // An empty file and a null value keep every default.
  EXPECT_EQ(Read("").rate_hz, 10.0);
  EXPECT_EQ(Read("rate_hz:\n").rate_hz, 10.0);
}

TEST(YamlReaderTest, MistakesNameFileLineAndFullKey) {
  EXPECT_THAT(ErrorOf("rate_hz: 1\ninner:\n  dealy_s: 0.1\n"),
              HasSubstr("p.yaml:3: key 'inner.dealy_s': unknown key"));
  EXPECT_THAT(ErrorOf("rate_hz: fast\n"), HasSubstr("p.yaml:1: key 'rate_hz': expected a number, got 'fast'"));
  EXPECT_THAT(ErrorOf("rate_hz: .nan\n"), HasSubstr("expected a finite number"));
  EXPECT_THAT(ErrorOf("\nrate_hz: 500\n"), HasSubstr("p.yaml:2: key 'rate_hz': value 500.0 is outside [0.1, 100.0]"));
  EXPECT_THAT(ErrorOf("count: 2.5\n"), HasSubstr("key 'count': expected an integer"));
  EXPECT_THAT(ErrorOf("count: 11\n"), HasSubstr("value 11 is outside [0, 10]"));
  EXPECT_THAT(ErrorOf("seed: -1\n"), HasSubstr("key 'seed': value -1 is outside"));
  EXPECT_THAT(ErrorOf("enabled: maybe\n"), HasSubstr("expected true or false"));
  EXPECT_THAT(ErrorOf("label: [a]\n"), HasSubstr("key 'label': expected a string"));
  EXPECT_THAT(ErrorOf("mode: pull\n"), HasSubstr("expected one of {push, trigger}, got 'pull'"));
  EXPECT_THAT(ErrorOf("gains: [1, 2]\n"), HasSubstr("expected a list of 3 numbers, got a list of 2"));
  EXPECT_THAT(ErrorOf("gains: [1, 2, 30]\n"), HasSubstr("key 'gains[2]': value 30.0 is outside"));
  EXPECT_THAT(ErrorOf("table: [[1, 2], [3]]\n"), HasSubstr("key 'table.1'"));
  EXPECT_THAT(ErrorOf("legs:\n  - {length_m: 1}\n  - {reversed: true}\n"),
              HasSubstr("p.yaml:3: key 'legs.1.length_m': is required"));
  EXPECT_THAT(ErrorOf("legs: [7]\n"), HasSubstr("key 'legs.0': expected a mapping"));
  EXPECT_THAT(ErrorOf("inner: 3\n"), HasSubstr("key 'inner': expected a mapping, got '3'"));
  EXPECT_THAT(ErrorOf("[1, 2]\n"), HasSubstr("key '(top level)': expected a mapping"));
  EXPECT_THAT(ErrorOf("? [a, b]\n: 1\n"), HasSubstr("a key must be a plain name"));
  EXPECT_THAT(ErrorOf("rate_hz: [1\n"), HasSubstr("p.yaml:2: YAML syntax error"));
}

TEST(YamlReaderTest, AValueFromAnOverrideIsReportedAgainstTheOverride) {
  EXPECT_EQ(Read("rate_hz: 1\n", {"rate_hz=2", "inner.delay_s=0.75", "legs=[{length_m: 4}]"}).inner_s, 0.75);
  EXPECT_EQ(Read("legs: [{length_m: 1}, {length_m: 2}]\n", {"legs.1.length_m=9"}).legs[1].length_m, 9.0);
  EXPECT_THAT(ErrorOf("rate_hz: 1\n", {"rate_hz=500"}),
              HasSubstr("--set rate_hz=500: key 'rate_hz': value 500.0 is outside"));
  EXPECT_THAT(ErrorOf("", {"inner.typo=1"}), HasSubstr("--set inner.typo=1: key 'inner.typo': unknown key"));
  EXPECT_THAT(ErrorOf("", {"noequals"}), HasSubstr("--set noequals: expected KEY.PATH=VALUE"));
  EXPECT_THAT(ErrorOf("", {"a..b=1"}), HasSubstr("empty key in path"));
  EXPECT_THAT(ErrorOf("legs: [{length_m: 1}]\n", {"legs.3.length_m=1"}), HasSubstr("'3' is not an index"));
  EXPECT_THAT(ErrorOf("rate_hz: 1\n", {"rate_hz.x=1"}), HasSubstr("not a mapping"));
  EXPECT_THAT(ErrorOf("", {"rate_hz=[1"}), HasSubstr("value is not valid YAML"));
}

// GIVEN structs filled with seeded random values WHEN written and read back THEN every
// value is the same, to the bit.
TEST(YamlWriterTest, WrittenTextReadsBackToTheSameValues) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Params p;
    p.rate_hz = 0.1 + 99.9 * (0.5 + 0.5 * u(rng));
    p.count = static_cast<int>(rng() % 11);
    p.seed = rng() >> 2;
    p.enabled = rng() % 2;
    p.label = "leg #" + std::to_string(trial) + ": x";
    p.mode = rng() % 2 ? Mode::kPush : Mode::kTrigger;
    for (double& g : p.gains) g = 10 * u(rng);
    p.p_ned_m = Eigen::Vector3d(u(rng), u(rng), 1e-9 * u(rng));
    p.table.assign(rng() % 4, {u(rng), 1e3 * u(rng)});
    p.legs.assign(rng() % 3, Leg{25 + 25 * u(rng), true});
    const std::string text = WriteParams(p, Visit);
    const Params q = Read(text);
    EXPECT_EQ(q.rate_hz, p.rate_hz) << text;
    EXPECT_EQ(q.count, p.count);
    EXPECT_EQ(q.seed, p.seed);
    EXPECT_EQ(q.enabled, p.enabled);
    EXPECT_EQ(q.label, p.label);
    EXPECT_EQ(q.mode, p.mode);
    EXPECT_EQ(q.gains, p.gains);
    EXPECT_EQ(q.p_ned_m, p.p_ned_m);
    EXPECT_EQ(q.table, p.table);
    ASSERT_EQ(q.legs.size(), p.legs.size());
    for (size_t i = 0; i < p.legs.size(); ++i) EXPECT_EQ(q.legs[i].length_m, p.legs[i].length_m);
    EXPECT_EQ(WriteParams(q, Visit), text);
  }
}

TEST(FormatDoubleTest, ShortestTextThatReadsBack) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(3.0), "3.0");
  EXPECT_EQ(FormatDouble(1e-12), "1e-12");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
}

TEST(ParamListerTest, ListsEveryKeyWithKindRangeAndDefault) {
  const std::vector<ParamInfo> params = ListParams(Params{}, Visit);
  ParamLister lister;
  Params p;
  VisitParams(lister, p);
  ASSERT_EQ(lister.params().size(), params.size());
  const ParamInfo* rate = lister.Find("rate_hz");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(rate->kind, "number");
  EXPECT_EQ(rate->lo, 0.1);
  EXPECT_EQ(rate->hi, 100.0);
  EXPECT_EQ(rate->default_text, "10.0");
  const ParamInfo* mode = lister.Find("mode");
  ASSERT_NE(mode, nullptr);
  EXPECT_EQ(mode->default_text, "push");
  EXPECT_EQ(mode->choices, (std::vector<std::string>{"push", "trigger"}));
  ASSERT_NE(lister.Find("inner.delay_s"), nullptr);
  ASSERT_NE(lister.Find("legs.0.length_m"), nullptr);
  EXPECT_EQ(lister.Find("gains")->default_text, "[1.0, 2.0, 3.0]");
  EXPECT_EQ(lister.Find("nothing"), nullptr);
}

TEST(MergeYamlTest, MapsMergeKeyByKeyAnythingElseReplaces) {
  YAML::Node base = YAML::Load("a: {b: 1, c: 2}\nl: [1, 2, 3]\n");
  MergeYaml(base, YAML::Load("a: {c: 5, d: 6}\nl: [9]\n? [x]\n: 1\n"));
  EXPECT_EQ(base["a"]["b"].as<int>(), 1);
  EXPECT_EQ(base["a"]["c"].as<int>(), 5);
  EXPECT_EQ(base["a"]["d"].as<int>(), 6);
  EXPECT_EQ(base["l"].size(), 1u);
  EXPECT_EQ(base.size(), 2u);  // the non-scalar key was skipped
}

TEST(LoadYamlFileTest, MissingFileAndSyntaxErrorNameTheFile) {
  const std::string path = scratch::Path("yaml_schema_test", "bad_syntax.yaml");
  std::ofstream(path) << "a: 1\nb: [1, 2\nc: 3\n";
  try {
    LoadYamlFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":"));
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  }
  EXPECT_THROW(LoadYamlFile("/nonexistent/x.yaml"), InputError);
}

}  // namespace
}  // namespace hexsim::schema
