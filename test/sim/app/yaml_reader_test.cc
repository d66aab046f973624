#include "sim/app/yaml_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace hexsim::app {
namespace {

YamlMap Parse(const std::string& text) { return YamlMap(YAML::Load(text), "s.yaml", ""); }

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlMapTest, ReadsValuesAndDefaults) {
  YamlMap m = Parse("a: 1.5\nb: true\nc: hello\nv: [1, 2, 3]\n");
  EXPECT_DOUBLE_EQ(m.Number("a", 0.0), 1.5);
  EXPECT_TRUE(m.Bool("b", false));
  EXPECT_EQ(m.String("c", ""), "hello");
  EXPECT_EQ(m.Numbers("v", {}, 3), (std::vector<double>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(m.Number("missing", 7.0), 7.0);
  EXPECT_NO_THROW(m.Finish());
}

TEST(YamlMapTest, UnknownKeyNamesKeyAndLine) {
  YamlMap m = Parse("a: 1\n\nsub:\n  x: 1\n  typo: 2\n");
  m.Number("a", 0);
  YamlMap sub = m.Map("sub");
  sub.Number("x", 0);
  const std::string e = ErrorOf([&] { sub.Finish(); });
  EXPECT_NE(e.find("s.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("sub.typo"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(YamlMapTest, TypeErrorNamesKeyAndLine) {
  YamlMap m = Parse("x: 1\nduration_s: long\n");
  const std::string e = ErrorOf([&] { m.Number("duration_s", 0); });
  EXPECT_NE(e.find("s.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("finite number"), std::string::npos) << e;
}

TEST(YamlMapTest, RangeAndChoiceErrors) {
  YamlMap m = Parse("rate: -3\nmode: sideways\nn: 1.5\n");
  EXPECT_NE(ErrorOf([&] { m.Number("rate", 0, 0, 100); }).find("outside"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Choice("mode", "push", {"push", "trigger"}); }).find("push, trigger"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { m.Integer("n", 0, 0, 10); }).find("integer"), std::string::npos);
}

TEST(YamlMapTest, ListOfWrongSizeIsAnError) {
  YamlMap m = Parse("v: [1, 2]\n");
  EXPECT_NE(ErrorOf([&] { m.Numbers("v", {}, 3); }).find("list of 3"), std::string::npos);
}

TEST(YamlMapTest, NonMapIsAnError) {
  EXPECT_NE(ErrorOf([] { YamlMap(YAML::Load("[1, 2]"), "s.yaml", "x"); }).find("mapping"),
            std::string::npos);
}

TEST(LoadYamlFileTest, SyntaxErrorNamesFileAndLine) {
  const std::string path = std::string(::testing::TempDir()) + "bad_syntax.yaml";
  {
    std::ofstream out(path);
    out << "a: 1\nb: [1, 2\nc: 3\n";
  }
  const std::string e = ErrorOf([&] { LoadYamlFile(path); });
  EXPECT_NE(e.find(path + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([] { LoadYamlFile("/nonexistent.yaml"); }).find("cannot open"),
            std::string::npos);
}

}  // namespace
}  // namespace hexsim::app
