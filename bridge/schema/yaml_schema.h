// The YAML side of the parameter schemas (bridge/schema/schema.h): the visitors that
// read a struct from YAML with checks, write it back as YAML, and list its keys; and
// the YAML file handling every configuration shares (loading with located errors,
// `--set key.path=value` overrides, merging).
//
// Every error is a hexsim::InputError whose message names where the bad value came
// from: "FILE:LINE: key 'a.b.c': problem", or "--set a.b=VALUE: key 'a.b': problem"
// when an override carried it.
//
// Links yaml-cpp and the standard library only (hexfsw links it).
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "bridge/schema/schema.h"
#include "bridge/wire/check.h"

namespace hexsim::schema {

/// Formats a double with the fewest significant digits that read back to the same value;
/// integral values keep a ".0" so they stay recognisably floating point.
std::string FormatDouble(double value);

/// Loads the YAML file at `path`. Throws InputError "PATH: cannot open file" or
/// "PATH:LINE: YAML syntax error: ...".
YAML::Node LoadYamlFile(const std::string& path);

/// Parses YAML text; `name` stands for the file in messages. Throws InputError on a
/// syntax error ("NAME:LINE: YAML syntax error: ...").
YAML::Node ParseYamlText(const std::string& text, const std::string& name);

/// Applies one "a.b.c=value" override to `root` (a mapping, or null: it becomes one).
/// The value is parsed as YAML (numbers, booleans, lists, mappings); maps are created
/// along the path as needed and a numeric part indexes an existing list element.
/// Returns {"a.b.c", "--set a.b.c=value"}: the key path and where its value came from,
/// for YamlReader's `overrides`. Throws InputError on a malformed assignment, a bad
/// index or a path through a value that is not a mapping.
std::pair<std::string, std::string> ApplyOverride(YAML::Node& root, const std::string& assignment);

/// Deep-merges `overrides` into `base`: mappings merge key by key, anything else
/// replaces. Keys that are not scalars are skipped (the reader reports them).
void MergeYaml(YAML::Node& base, const YAML::Node& overrides);

/// Visitor that reads a struct from YAML (schema.h protocol, plus the extensions
/// NumMap, KeyedList and Raw). Every accessor checks type and range; a key nobody
/// declared is an error when its mapping ends (Finish() for the top level). Absent and
/// null keys keep the struct's value.
class YamlReader {
 public:
  static constexpr bool kReads = true;

  /// Reads from `root` (a mapping, or null/undefined for an empty file). `file` names
  /// the source in messages; `overrides` maps each overridden key path to where its
  /// value came from (ApplyOverride's "--set a.b=value", or any such origin text), so
  /// that an error about it reads "ORIGIN: key 'a.b': problem" (an error about a.b.c
  /// takes the origin of a.b.c when both are given).
  /// Throws InputError when `root` is neither a mapping nor empty.
  YamlReader(YAML::Node root, std::string file, std::map<std::string, std::string> overrides = {});

  template <class F>
  void Section(const char* key, F&& body) {
    BeginSection(key);
    body();
    EndMap();
  }
  void Num(const char* key, double& value, double lo, double hi);
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void Int(const char* key, T& value, long long lo, long long hi) {
    long long parsed = 0;
    if (ReadInteger(key, &parsed, lo, hi)) value = static_cast<T>(parsed);
  }
  void Bool(const char* key, bool& value);
  void Str(const char* key, std::string& value);
  /// Extension: a list of strings.
  void Strs(const char* key, std::vector<std::string>& value);
  template <class E>
  void Choice(const char* key, E& value, const Choices<E>& choices) {
    std::vector<const char*> names;
    for (const auto& choice : choices) names.push_back(choice.first);
    const int index = ReadChoice(key, names);
    if (index >= 0) value = choices[static_cast<size_t>(index)].second;
  }
  template <size_t N>
  void Nums(const char* key, std::array<double, N>& value, double lo, double hi) {
    ReadRowAt(key, value.data(), N, lo, hi);
  }
  template <int N>
  void Nums(const char* key, Eigen::Matrix<double, N, 1>& value, double lo, double hi) {
    ReadRowAt(key, value.data(), N, lo, hi);
  }
  template <size_t N>
  void Rows(const char* key, std::vector<std::array<double, N>>& value, double lo, double hi) {
    const size_t count = BeginRows(key);
    if (count == kAbsent) return;
    value.assign(count, std::array<double, N>{});
    for (size_t i = 0; i < count; ++i) ReadRowElement(key, i, value[i].data(), N, lo, hi);
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& value, F&& body) {
    const size_t count = BeginList(key);
    if (count == kAbsent) return;
    value.assign(count, T{});
    for (size_t i = 0; i < count; ++i) {
      BeginListElement(key, i);
      body(value[i]);
      EndMap();
    }
  }
  template <class E>
  E Peek(const char* key, E fallback, const Choices<E>& choices) {
    E value = fallback;
    Choice(key, value, choices);
    return value;
  }
  /// The key must be present (and not null) in the current mapping.
  void Required(const char* key);

  /// Extension: a mapping of free names to numbers in [lo, hi] (e.g. model overrides).
  void NumMap(const char* key, std::map<std::string, double>& value, double lo, double hi);
  /// Extension: a mapping whose keys name the elements (stored in `name` of each) and
  /// whose values are mappings read by body(element), in file order.
  template <class T, class F>
  void KeyedList(const char* key, std::vector<T>& value, std::string T::*name, F&& body) {
    const std::vector<std::string> names = BeginKeyedList(key);
    value.assign(names.size(), T{});
    for (size_t i = 0; i < names.size(); ++i) {
      value[i].*name = names[i];
      BeginKeyedElement(names[i]);
      body(value[i]);
      EndMap();
    }
    EndMap();
  }
  /// Extension: any YAML value, taken as it is (a copy); must be a mapping if present,
  /// and every key in it, at any depth, a plain name (else InputError at that key).
  void Raw(const char* key, YAML::Node& value);
  /// Extension: a section that may instead be the word `none`. A mapping sets `present`
  /// and is read by body() as Section; `none` clears `present`; an absent key keeps it
  /// (body() then reads nothing). Anything else is an error.
  template <class F>
  void OptionalSection(const char* key, bool& present, F&& body) {
    const OptionalKind kind = ReadOptionalKind(key);
    if (kind == OptionalKind::kNone) {
      present = false;
      return;
    }
    if (kind == OptionalKind::kMapping) present = true;
    Section(key, body);
  }

  /// Rejects unknown keys of the top-level mapping. Call once, after the visit.
  void Finish();
  /// True when the value at full key `path` (e.g. "vehicle.lam1x") was present.
  bool Given(const std::string& path) const;
  /// An error about the value at full key `path`, located at it when it was read
  /// (for checks across keys), else at the file.
  InputError ErrorFor(const std::string& path, const std::string& problem) const;
  /// An error about `key` of the mapping being read, located at its value when it was
  /// given, else at the mapping; an empty `key` means the mapping itself. For checks
  /// inside a Section, List or KeyedList body.
  InputError Error(const std::string& key, const std::string& problem) const;

 private:
  static constexpr size_t kAbsent = static_cast<size_t>(-1);
  enum class OptionalKind { kAbsent, kNone, kMapping };
  struct MapContext {
    YAML::Node node;  // a mapping, or undefined/null when absent
    std::string path;
    std::set<std::string> read;
  };

  void BeginSection(const char* key);
  OptionalKind ReadOptionalKind(const char* key);
  size_t BeginList(const char* key);
  void BeginListElement(const char* key, size_t index);
  size_t BeginRows(const char* key);
  void ReadRowElement(const char* key, size_t index, double* out, size_t n, double lo, double hi);
  std::vector<std::string> BeginKeyedList(const char* key);
  void BeginKeyedElement(const std::string& name);
  void EndMap();
  bool ReadInteger(const char* key, long long* value, long long lo, long long hi);
  int ReadChoice(const char* key, const std::vector<const char*>& names);
  void ReadRowAt(const char* key, double* out, size_t n, double lo, double hi);

  YAML::Node Value(const std::string& key);
  void CheckPlainKeys(const YAML::Node& node, const std::string& path) const;
  void CheckIsMap(const MapContext& context) const;
  double ToDouble(const YAML::Node& node, const std::string& path) const;
  void CheckRange(const YAML::Node& node, const std::string& path, double value, double lo,
                  double hi) const;
  void ReadRow(const YAML::Node& node, const std::string& path, double* out, size_t n, double lo,
               double hi) const;
  std::string PathOf(const std::string& key) const;
  InputError ErrorAt(const YAML::Node& node, const std::string& path, const std::string& problem) const;

  std::string file_;
  std::map<std::string, std::string> overrides_;
  std::vector<MapContext> stack_;
  std::map<std::string, YAML::Node> nodes_;  // every value read, by full key path
};

/// Visitor that writes a struct as YAML, every key in declaration order, numbers with
/// the fewest digits that read back exactly: YamlReader reads the text back to the
/// same values (non-finite numbers are left out: they can only be defaults).
class YamlWriter {
 public:
  static constexpr bool kReads = false;

  YamlWriter();

  template <class F>
  void Section(const char* key, F&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body();
    out_ << YAML::EndMap;
  }
  /// Writes a finite value; a non-finite one (an "never" time such as +inf, which no
  /// reader accepts) is left out, so reading back keeps the struct's default.
  void Num(const char* key, const double& value, double, double) {
    if (!std::isfinite(value)) return;
    out_ << YAML::Key << key << YAML::Value << FormatDouble(value);
  }
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void Int(const char* key, const T& value, long long, long long) {
    out_ << YAML::Key << key << YAML::Value << static_cast<long long>(value);
  }
  void Bool(const char* key, const bool& value) {
    out_ << YAML::Key << key << YAML::Value << (value ? "true" : "false");
  }
  void Str(const char* key, const std::string& value) {
    out_ << YAML::Key << key << YAML::Value << value;
  }
  void Strs(const char* key, const std::vector<std::string>& value) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& text : value) out_ << text;
    out_ << YAML::EndSeq;
  }
  template <class E>
  void Choice(const char* key, const E& value, const Choices<E>& choices) {
    for (const auto& [name, option] : choices) {
      if (option == value) {
        out_ << YAML::Key << key << YAML::Value << name;
        return;
      }
    }
  }
  template <size_t N>
  void Nums(const char* key, const std::array<double, N>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value;
    WriteRow(value.data(), N);
  }
  template <int N>
  void Nums(const char* key, const Eigen::Matrix<double, N, 1>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value;
    WriteRow(value.data(), N);
  }
  template <size_t N>
  void Rows(const char* key, const std::vector<std::array<double, N>>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (const auto& row : value) WriteRow(row.data(), N);
    out_ << YAML::EndSeq;
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& value, F&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (T& element : value) {
      out_ << YAML::BeginMap;
      body(element);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  template <class E>
  E Peek(const char*, E fallback, const Choices<E>&) {
    return fallback;
  }
  void Required(const char*) {}
  void NumMap(const char* key, const std::map<std::string, double>& value, double, double);
  template <class T, class F>
  void KeyedList(const char* key, std::vector<T>& value, std::string T::*name, F&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    for (T& element : value) {
      out_ << YAML::Key << element.*name << YAML::Value << YAML::BeginMap;
      body(element);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndMap;
  }
  void Raw(const char* key, const YAML::Node& value);
  /// `key: none` when not present, else the section.
  template <class F>
  void OptionalSection(const char* key, const bool& present, F&& body) {
    if (!present) {
      out_ << YAML::Key << key << YAML::Value << "none";
      return;
    }
    Section(key, body);
  }

  /// The YAML text written so far, closed (call once, after the visit).
  std::string Text();

 private:
  void WriteRow(const double* row, size_t n);
  YAML::Emitter out_;
};

/// One parameter of a schema, as ParamLister lists it.
struct ParamInfo {
  std::string path;          ///< full key, e.g. "ground_station.link.downlink.mean_s"
  std::string kind;          ///< number, integer, bool, string, choice, numbers, rows, list, map, any
  double lo = 0.0;           ///< range (number, integer, numbers, rows)
  double hi = 0.0;
  std::string default_text;  ///< the struct's value, as YamlWriter writes it
  std::vector<std::string> choices;  ///< the option names (choice)
};

/// Visitor that lists every key of a schema with its kind, range and the value of the
/// visited struct (a default-constructed struct gives the defaults). A List's element
/// keys are listed under "key.0" from one default element.
class ParamLister {
 public:
  static constexpr bool kReads = false;

  template <class F>
  void Section(const char* key, F&& body) {
    prefix_.push_back(Join(key));
    body();
    prefix_.pop_back();
  }
  void Num(const char* key, const double& value, double lo, double hi) {
    Add(key, "number", lo, hi, FormatDouble(value));
  }
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void Int(const char* key, const T& value, long long lo, long long hi) {
    Add(key, "integer", static_cast<double>(lo), static_cast<double>(hi),
        std::to_string(static_cast<long long>(value)));
  }
  void Bool(const char* key, const bool& value) { Add(key, "bool", 0, 1, value ? "true" : "false"); }
  void Str(const char* key, const std::string& value) { Add(key, "string", 0, 0, value); }
  void Strs(const char* key, const std::vector<std::string>& value) {
    std::string text;
    for (const std::string& s : value) text += (text.empty() ? "" : ", ") + s;
    Add(key, "strings", 0, 0, "[" + text + "]");
  }
  template <class E>
  void Choice(const char* key, const E& value, const Choices<E>& choices) {
    ParamInfo& info = Add(key, "choice", 0, 0, "");
    for (const auto& [name, option] : choices) {
      info.choices.push_back(name);
      if (option == value) info.default_text = name;
    }
  }
  template <size_t N>
  void Nums(const char* key, const std::array<double, N>& value, double lo, double hi) {
    Add(key, "numbers", lo, hi, Row(value.data(), N));
  }
  template <int N>
  void Nums(const char* key, const Eigen::Matrix<double, N, 1>& value, double lo, double hi) {
    Add(key, "numbers", lo, hi, Row(value.data(), N));
  }
  template <size_t N>
  void Rows(const char* key, const std::vector<std::array<double, N>>&, double lo, double hi) {
    Add(key, "rows", lo, hi, "");
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>&, F&& body) {
    Add(key, "list", 0, 0, "");
    T element{};
    prefix_.push_back(Join(key) + ".0");
    body(element);
    prefix_.pop_back();
  }
  template <class E>
  E Peek(const char*, E fallback, const Choices<E>&) {
    return fallback;
  }
  void Required(const char*) {}
  void NumMap(const char* key, const std::map<std::string, double>&, double lo, double hi) {
    Add(key, "map", lo, hi, "");
  }
  template <class T, class F>
  void KeyedList(const char* key, std::vector<T>&, std::string T::*, F&&) {
    Add(key, "map", 0, 0, "");
  }
  void Raw(const char* key, const YAML::Node&) { Add(key, "any", 0, 0, ""); }
  /// Lists the section's keys (the values of the visited struct, present or not).
  template <class F>
  void OptionalSection(const char* key, const bool&, F&& body) {
    Section(key, body);
  }

  /// The parameters listed so far, in declaration order.
  const std::vector<ParamInfo>& params() const { return params_; }
  /// The parameter at full key `path`, or nullptr.
  const ParamInfo* Find(const std::string& path) const;

 private:
  std::string Join(const char* key) const {
    return prefix_.empty() ? std::string(key) : prefix_.back() + "." + key;
  }
  ParamInfo& Add(const char* key, const char* kind, double lo, double hi, std::string text);
  static std::string Row(const double* values, size_t n);

  std::vector<std::string> prefix_;
  std::vector<ParamInfo> params_;
};

/// Reads `root` into `params` through `visit(reader, params)` and checks that no key
/// is unknown; returns the reader for checks across keys. Throws InputError.
template <class T, class Visit>
YamlReader ReadParams(const YAML::Node& root, const std::string& file,
                      const std::map<std::string, std::string>& overrides, T& params,
                      Visit&& visit) {
  YamlReader reader(root, file, overrides);
  visit(reader, params);
  reader.Finish();
  return reader;
}

/// Writes `params` as YAML text through `visit(writer, params)`.
template <class T, class Visit>
std::string WriteParams(const T& params, Visit&& visit) {
  T copy = params;
  YamlWriter writer;
  visit(writer, copy);
  return writer.Text();
}

/// Lists the keys of `params` through `visit(lister, params)`.
template <class T, class Visit>
std::vector<ParamInfo> ListParams(const T& params, Visit&& visit) {
  T copy = params;
  ParamLister lister;
  visit(lister, copy);
  return lister.params();
}

}  // namespace hexsim::schema
