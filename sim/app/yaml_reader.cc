#include "sim/app/yaml_reader.h"

#include <cmath>
#include <sstream>

namespace hexsim::app {
namespace {

std::string Where(const std::string& file, const YAML::Mark& mark) {
  std::ostringstream out;
  out << file;
  if (mark.line >= 0) out << ":" << mark.line + 1;
  return out.str();
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::ParserException& e) {
    throw InputError(Where(path, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node.IsDefined() ? node : YAML::Node()), file_(std::move(file)),
      path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw Error("", "expected a mapping of keys to values");
  }
}

std::string YamlMap::KeyPath(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(top level)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

InputError YamlMap::Error(const std::string& key, const std::string& problem) const {
  YAML::Mark mark = node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark();
  if (!key.empty() && node_.IsMap()) {
    // Point at the key itself when it exists.
    for (const auto& kv : node_) {
      if (kv.first.as<std::string>() == key) {
        mark = kv.first.Mark();
        break;
      }
    }
  }
  return InputError(Where(file_, mark) + ": key '" + KeyPath(key) + "': " + problem);
}

YAML::Node YamlMap::Child(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  const YAML::Node& map = node_;
  const YAML::Node child = map[key];
  return child.IsDefined() ? child : YAML::Node(YAML::NodeType::Undefined);
}

bool YamlMap::Has(const std::string& key) const {
  const YAML::Node child = Child(key);
  return child.IsDefined() && !child.IsNull();
}

double YamlMap::Number(const std::string& key, double fallback, double lo, double hi) {
  read_.insert(key);
  if (!Has(key)) return fallback;
  const YAML::Node child = Child(key);
  double value = 0.0;
  if (!child.IsScalar() || !YAML::convert<double>::decode(child, value) || !std::isfinite(value)) {
    throw Error(key, "expected a finite number");
  }
  if (value < lo || value > hi) {
    std::ostringstream problem;
    problem << "value " << value << " is outside [" << lo << ", " << hi << "]";
    throw Error(key, problem.str());
  }
  return value;
}

double YamlMap::RequiredNumber(const std::string& key, double lo, double hi) {
  if (!Has(key)) {
    read_.insert(key);
    throw Error(key, "is required");
  }
  return Number(key, 0.0, lo, hi);
}

long long YamlMap::Integer(const std::string& key, long long fallback, long long lo, long long hi) {
  read_.insert(key);
  if (!Has(key)) return fallback;
  long long value = 0;
  if (!Child(key).IsScalar() || !YAML::convert<long long>::decode(Child(key), value)) {
    throw Error(key, "expected an integer");
  }
  if (value < lo || value > hi) {
    throw Error(key, "value " + std::to_string(value) + " is outside [" + std::to_string(lo) +
                         ", " + std::to_string(hi) + "]");
  }
  return value;
}

bool YamlMap::Bool(const std::string& key, bool fallback) {
  read_.insert(key);
  if (!Has(key)) return fallback;
  bool value = false;
  if (!Child(key).IsScalar() || !YAML::convert<bool>::decode(Child(key), value)) {
    throw Error(key, "expected true or false");
  }
  return value;
}

std::string YamlMap::String(const std::string& key, const std::string& fallback) {
  read_.insert(key);
  if (!Has(key)) return fallback;
  if (!Child(key).IsScalar()) throw Error(key, "expected a string");
  return Child(key).as<std::string>();
}

std::string YamlMap::Choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& choices) {
  const std::string value = String(key, fallback);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw Error(key, "'" + value + "' is not one of: " + list);
}

std::vector<double> YamlMap::Numbers(const std::string& key, const std::vector<double>& fallback,
                                     size_t size) {
  read_.insert(key);
  if (!Has(key)) return fallback;
  const YAML::Node child = Child(key);
  if (!child.IsSequence() || child.size() != size) {
    throw Error(key, "expected a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> values(size);
  for (size_t i = 0; i < size; ++i) {
    if (!child[i].IsScalar() || !YAML::convert<double>::decode(child[i], values[i]) ||
        !std::isfinite(values[i])) {
      throw Error(key, "element " + std::to_string(i) + " is not a finite number");
    }
  }
  return values;
}

YamlMap YamlMap::Map(const std::string& key) {
  read_.insert(key);
  return YamlMap(Child(key), file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key) {
  read_.insert(key);
  std::vector<YamlMap> out;
  if (!Has(key)) return out;
  const YAML::Node child = Child(key);
  if (!child.IsSequence()) throw Error(key, "expected a list");
  for (size_t i = 0; i < child.size(); ++i) {
    out.emplace_back(child[i], file_, KeyPath(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

YAML::Node YamlMap::Raw(const std::string& key) {
  read_.insert(key);
  return Child(key);
}

std::vector<std::string> YamlMap::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

void YamlMap::Finish() const {
  for (const auto& key : Keys()) {
    if (read_.count(key) == 0) throw Error(key, "unknown key");
  }
}

void ReadNumbers(YamlMap& map, std::initializer_list<NumberField> fields) {
  for (const NumberField& f : fields) *f.value = map.Number(f.key, *f.value, f.lo, f.hi);
}

}  // namespace hexsim::app
