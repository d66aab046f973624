// The include graph of the source tree follows the table in docs/architecture.md:
// every `#include "..."` of a file in bridge/, fsw/, sim/ or tools/ names a header of
// its own unit or of a unit its row allows, and every `#include <...>` of a third-party
// library names one its row allows. The test reads the rule from the document, so the
// picture a reader sees is the rule that is checked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace hexsim {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = HEXSIM_SOURCE_DIR;

// One row of the table: the unit (folders, whose files directly in them belong to it,
// and single files), the units it may include and the third-party libraries it may use.
struct Unit {
  std::string name;                  // its first entry
  std::vector<std::string> entries;  // "bridge/wire" (a folder) or "sim/frames.h" (a file)
  std::set<std::string> may_include;  // unit names
  std::set<std::string> libraries;    // third-party names, see kLibraries
};

// Third-party libraries by the include prefix that identifies them.
const std::map<std::string, std::string> kLibraries = {
    {"mujoco/", "MuJoCo"}, {"GL/", "OSMesa"},     {"yaml-cpp/", "yaml-cpp"},
    {"Eigen/", "Eigen"},   {"CLI/", "CLI11"},     {"nlohmann/", "nlohmann-json"},
    {"benchmark/", "benchmark"}, {"gtest/", "GoogleTest"}, {"gmock/", "GoogleTest"},
    {"zstd.h", "zstd"}, {"sodium", "libsodium"}};

// The backticked words of a table cell.
std::vector<std::string> Ticked(const std::string& cell) {
  std::vector<std::string> out;
  static const std::regex kTick("`([^`]+)`");
  for (std::sregex_iterator it(cell.begin(), cell.end(), kTick), end; it != end; ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream in(row);
  std::string cell;
  std::getline(in, cell, '|');  // before the first bar
  while (std::getline(in, cell, '|')) cells.push_back(cell);
  return cells;
}

// Reads the table that follows the line "<!-- include graph -->".
std::vector<Unit> ReadTable() {
  std::ifstream doc(kRoot / "docs/architecture.md");
  EXPECT_TRUE(doc.good()) << "docs/architecture.md";
  std::vector<Unit> units;
  std::string line;
  bool in_table = false;
  while (std::getline(doc, line)) {
    if (line.find("<!-- include graph -->") != std::string::npos) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("|", 0) != 0) {
      if (!units.empty()) break;
      continue;
    }
    const std::vector<std::string> cells = Cells(line);
    if (cells.size() < 4 || cells[0].find("---") != std::string::npos || Ticked(cells[0]).empty()) continue;
    Unit unit;
    unit.entries = Ticked(cells[0]);
    unit.name = unit.entries.front();
    for (const std::string& u : Ticked(cells[2])) unit.may_include.insert(u);
    for (const std::string& l : Ticked(cells[3])) unit.libraries.insert(l);
    units.push_back(unit);
  }
  return units;
}

// The unit a file belongs to: a unit naming the file itself, else the one naming its
// folder; nullptr when none does.
const Unit* UnitOf(const std::vector<Unit>& units, const std::string& file) {
  for (const Unit& u : units) {
    for (const std::string& e : u.entries) {
      if (e == file) return &u;
    }
  }
  const std::string folder = fs::path(file).parent_path().string();
  for (const Unit& u : units) {
    for (const std::string& e : u.entries) {
      if (e == folder) return &u;
    }
  }
  return nullptr;
}

std::vector<std::string> SourceFiles() {
  std::vector<std::string> files;
  for (const char* top : {"bridge", "fsw", "sim", "tools"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / top)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".h" || ext == ".cc") files.push_back(fs::relative(entry.path(), kRoot).string());
    }
  }
  return files;
}

TEST(IncludeGraphTest, TheDocumentedTableIsComplete) {
  const std::vector<Unit> units = ReadTable();
  ASSERT_GE(units.size(), 10u) << "the include-graph table of docs/architecture.md was not found";
  std::set<std::string> names;
  for (const Unit& u : units) names.insert(u.name);
  for (const Unit& u : units) {
    for (const std::string& e : u.entries) EXPECT_TRUE(fs::exists(kRoot / e)) << "no " << e;
    for (const std::string& d : u.may_include) EXPECT_TRUE(names.count(d)) << u.name << " allows unknown unit " << d;
    for (const std::string& l : u.libraries) {
      bool known = false;
      for (const auto& [prefix, name] : kLibraries) known |= name == l;
      EXPECT_TRUE(known) << u.name << " allows unknown library " << l;
    }
  }
  // Every source file belongs to a unit.
  for (const std::string& file : SourceFiles()) EXPECT_NE(UnitOf(units, file), nullptr) << file;
}

TEST(IncludeGraphTest, EveryIncludeIsAllowed) {
  const std::vector<Unit> units = ReadTable();
  ASSERT_FALSE(units.empty());
  static const std::regex kInclude(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  int checked = 0;
  for (const std::string& file : SourceFiles()) {
    const Unit* unit = UnitOf(units, file);
    if (unit == nullptr) continue;  // reported by the other test
    std::ifstream in(kRoot / file);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      std::smatch m;
      if (!std::regex_search(line, m, kInclude)) continue;
      const std::string target = m[2];
      const std::string where = file + ":" + std::to_string(line_no) + ": " + target;
      if (m[1] == "\"") {
        const Unit* to = UnitOf(units, target);
        ASSERT_NE(to, nullptr) << where << " (a header in no unit)";
        ++checked;
        EXPECT_TRUE(to == unit || unit->may_include.count(to->name))
            << where << ": " << unit->name << " may not include " << to->name;
      } else {
        for (const auto& [prefix, library] : kLibraries) {
          if (target.rfind(prefix, 0) != 0) continue;
          ++checked;
          EXPECT_TRUE(unit->libraries.count(library)) << where << ": " << unit->name << " may not use " << library;
        }
      }
    }
  }
  EXPECT_GT(checked, 300);  // the check saw the real tree
}

}  // namespace
}  // namespace hexsim
