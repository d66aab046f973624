// A checked reader for YAML input files (scenarios): every value is read through
// it so that a wrong type, an out-of-range value or an unknown key is reported with
// the file, the line and the full key path, in the style of MuJoCo's XML errors.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsim::app {

/// Bad input file. what() is "FILE:LINE: key 'a.b.c': problem".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads a YAML file. Throws InputError naming the file (and line for syntax errors).
YAML::Node LoadYamlFile(const std::string& path);

/// One YAML mapping being read. Remembers which keys were read so Finish() can
/// reject the ones nobody asked for (a misspelt key is an error, not a silent default).
class YamlMap {
 public:
  /// Wraps `node`, which must be a map (or null/absent, read as empty).
  /// Throws InputError if it is another kind of node.
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  /// True when `key` is present.
  bool Has(const std::string& key) const;

  /// Reads an optional number; `fallback` when absent. Throws InputError when it is not
  /// a finite number or lies outside [lo, hi].
  double Number(const std::string& key, double fallback, double lo = -1e300, double hi = 1e300);
  /// Reads a required number (see Number()).
  double RequiredNumber(const std::string& key, double lo = -1e300, double hi = 1e300);
  /// Reads an optional integer in [lo, hi].
  long long Integer(const std::string& key, long long fallback, long long lo, long long hi);
  /// Reads an optional boolean.
  bool Bool(const std::string& key, bool fallback);
  /// Reads an optional string.
  std::string String(const std::string& key, const std::string& fallback);
  /// Reads an optional string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices);
  /// Reads an optional fixed-size list of numbers; `fallback` when absent.
  std::vector<double> Numbers(const std::string& key, const std::vector<double>& fallback,
                              size_t size);
  /// Returns the sub-map at `key` (empty when absent). Throws when it is not a map.
  YamlMap Map(const std::string& key);
  /// Returns each element of the list of maps at `key` (empty when absent).
  std::vector<YamlMap> MapList(const std::string& key);
  /// Returns the raw node at `key` (null when absent) and marks the key as read.
  YAML::Node Raw(const std::string& key);
  /// Returns all keys of the map in file order.
  std::vector<std::string> Keys() const;

  /// Throws InputError naming the first key that was never read.
  void Finish() const;

  /// Builds an InputError for `key` (or the map itself when empty) with `problem`.
  InputError Error(const std::string& key, const std::string& problem) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node Child(const std::string& key) const;
  std::string KeyPath(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

/// One numeric field of a parameter struct bound to a YAML key, for ReadNumbers().
struct NumberField {
  const char* key;
  double* value;
  double lo = -1e300;
  double hi = 1e300;
};

/// Reads each of `fields` from `map` (keeping the struct's value when the key is
/// absent). Throws InputError like YamlMap::Number().
void ReadNumbers(YamlMap& map, std::initializer_list<NumberField> fields);

}  // namespace hexsim::app
