#include "bridge/schema/yaml_schema.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hexsim::schema {
namespace {

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

// The value of `key` in mapping `map` (undefined when absent); keys that are not
// scalars never match.
YAML::Node ChildOf(const YAML::Node& map, const std::string& key, bool want_key_node) {
  if (!map || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : map) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return want_key_node ? kv.first : kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool Present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

std::string Located(const std::string& file, const YAML::Mark& mark) {
  return mark.line >= 0 ? file + ":" + std::to_string(mark.line + 1) : file;
}

}  // namespace

// ---------------------------------------------------------------------------------
// Formatting and files.

std::string FormatDouble(double value) {
  char text[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  std::string out = text;
  if (out.find_first_of(".eEn") == std::string::npos) out += ".0";
  return out;
}

YAML::Node LoadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::ParserException& e) {
    throw InputError(Located(path, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

YAML::Node ParseYamlText(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(Located(name, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

// ---------------------------------------------------------------------------------
// Overrides and merging.

namespace {

// Parses a list index part of an override path, or returns false.
bool ParseIndex(const std::string& part, size_t size, size_t* index) {
  if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return false;
  const unsigned long long parsed = std::strtoull(part.c_str(), nullptr, 10);
  if (parsed >= size) return false;
  *index = static_cast<size_t>(parsed);
  return true;
}

std::pair<std::string, std::string> ApplyOverrideUnchecked(YAML::Node& root,
                                                           const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--set " + text + ": expected KEY.PATH=VALUE");
  const std::string path = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw InputError("--set " + text + ": empty key in path");
    parts.push_back(part);
  }
  if (parts.empty()) throw InputError("--set " + text + ": empty key in path");
  if (!Present(root)) root = YAML::Node(YAML::NodeType::Map);
  // Walk the tree; numeric parts index into lists, other parts create maps.
  // yaml-cpp's Node::operator= assigns into the referenced node; reset() rebinds.
  YAML::Node current;
  current.reset(root);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    YAML::Node next;
    if (current.IsSequence()) {
      size_t index = 0;
      if (!ParseIndex(part, current.size(), &index)) {
        throw InputError("--set " + text + ": '" + part + "' is not an index of the list");
      }
      next.reset(current[index]);
    } else if (current.IsMap()) {
      if (!Present(ChildOf(current, part, false))) {
        if (part.find_first_not_of("0123456789") == std::string::npos) {
          throw InputError("--set " + text + ": '" + part +
                           "' is not an index of the list (write the list in the file to override its elements)");
        }
        current[part] = YAML::Node(YAML::NodeType::Map);
      }
      next.reset(current[part]);
    } else {
      throw InputError("--set " + text + ": '" + path + "' is inside a value that is not a mapping");
    }
    current.reset(next);
  }
  if (current.IsSequence()) {
    size_t index = 0;
    if (!ParseIndex(parts.back(), current.size(), &index)) {
      throw InputError("--set " + text + ": '" + parts.back() + "' is not an index of the list");
    }
    current[index] = value;
  } else if (current.IsMap() || !Present(current)) {
    current[parts.back()] = value;
  } else {
    throw InputError("--set " + text + ": '" + path + "' is inside a value that is not a mapping");
  }
  return {path, "--set " + path + "=" + value_text};
}

}  // namespace

std::pair<std::string, std::string> ApplyOverride(YAML::Node& root, const std::string& assignment) {
  try {
    return ApplyOverrideUnchecked(root, assignment);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + assignment + ": cannot apply: " + e.msg);
  }
}

void MergeYaml(YAML::Node& base, const YAML::Node& overrides) {
  if (!overrides.IsMap()) return;
  if (!base.IsMap()) base = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : overrides) {
    if (!kv.first.IsScalar()) continue;
    const std::string& key = kv.first.Scalar();
    YAML::Node existing = ChildOf(base, key, false);
    if (existing.IsMap() && kv.second.IsMap()) {
      MergeYaml(existing, kv.second);
    } else {
      base[key] = YAML::Clone(kv.second);
    }
  }
}

// ---------------------------------------------------------------------------------
// YamlReader.

YamlReader::YamlReader(YAML::Node root, std::string file, std::map<std::string, std::string> overrides)
    : file_(std::move(file)), overrides_(std::move(overrides)) {
  stack_.push_back(MapContext{root, "", {}});
  CheckIsMap(stack_.back());
}

std::string YamlReader::PathOf(const std::string& key) const { return Join(stack_.back().path, key); }

YAML::Node YamlReader::Value(const std::string& key) {
  MapContext& context = stack_.back();
  context.read.insert(key);
  YAML::Node node = ChildOf(context.node, key, false);
  if (!Present(node)) return YAML::Node(YAML::NodeType::Undefined);
  nodes_.emplace(Join(context.path, key), node);
  return node;
}

void YamlReader::CheckIsMap(const MapContext& context) const {
  if (Present(context.node) && !context.node.IsMap()) {
    throw ErrorAt(context.node, context.path.empty() ? "(top level)" : context.path,
                  "expected a mapping, got " + Describe(context.node));
  }
}

void YamlReader::BeginSection(const char* key) {
  MapContext& parent = stack_.back();
  parent.read.insert(key);
  YAML::Node child = ChildOf(parent.node, key, false);
  const std::string path = Join(parent.path, key);
  if (child.IsDefined()) nodes_.emplace(path, ChildOf(parent.node, key, true));
  stack_.push_back(MapContext{child, path, {}});
  CheckIsMap(stack_.back());
}

YamlReader::OptionalKind YamlReader::ReadOptionalKind(const char* key) {
  const YAML::Node node = ChildOf(stack_.back().node, key, false);
  if (!Present(node)) return OptionalKind::kAbsent;
  if (node.IsMap()) return OptionalKind::kMapping;
  const std::string path = PathOf(key);
  if (node.IsScalar() && node.Scalar() == "none") {
    stack_.back().read.insert(key);
    nodes_.emplace(path, node);
    return OptionalKind::kNone;
  }
  throw ErrorAt(node, path, "expected none or a mapping, got " + Describe(node));
}

void YamlReader::EndMap() {
  HEXSIM_CHECK(!stack_.empty());
  const MapContext& context = stack_.back();
  if (context.node.IsDefined() && context.node.IsMap()) {
    for (const auto& kv : context.node) {
      if (!kv.first.IsScalar()) {
        throw ErrorAt(kv.first, Join(context.path, "?"),
                      "a key must be a plain name, got " + Describe(kv.first));
      }
      if (!context.read.count(kv.first.Scalar())) {
        throw ErrorAt(kv.first, Join(context.path, kv.first.Scalar()), "unknown key");
      }
    }
  }
  stack_.pop_back();
}

void YamlReader::Finish() {
  HEXSIM_CHECK_MSG(stack_.size() == 1, "Finish() inside a section");
  EndMap();
}

double YamlReader::ToDouble(const YAML::Node& node, const std::string& path) const {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    throw ErrorAt(node, path, "expected a number, got " + Describe(node));
  }
  if (!std::isfinite(value)) throw ErrorAt(node, path, "expected a finite number, got " + Describe(node));
  return value;
}

void YamlReader::CheckRange(const YAML::Node& node, const std::string& path, double value, double lo,
                            double hi) const {
  if (value < lo || value > hi) {
    throw ErrorAt(node, path,
                  "value " + FormatDouble(value) + " is outside [" + FormatDouble(lo) + ", " +
                      FormatDouble(hi) + "]");
  }
}

void YamlReader::Num(const char* key, double& value, double lo, double hi) {
  const YAML::Node node = Value(key);
  if (!node) return;
  const double parsed = ToDouble(node, PathOf(key));
  CheckRange(node, PathOf(key), parsed, lo, hi);
  value = parsed;
}

bool YamlReader::ReadInteger(const char* key, long long* value, long long lo, long long hi) {
  const YAML::Node node = Value(key);
  if (!node) return false;
  long long parsed = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, parsed)) {
    throw ErrorAt(node, PathOf(key), "expected an integer, got " + Describe(node));
  }
  if (parsed < lo || parsed > hi) {
    throw ErrorAt(node, PathOf(key),
                  "value " + std::to_string(parsed) + " is outside [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  }
  *value = parsed;
  return true;
}

void YamlReader::Bool(const char* key, bool& value) {
  const YAML::Node node = Value(key);
  if (!node) return;
  bool parsed = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, parsed)) {
    throw ErrorAt(node, PathOf(key), "expected true or false, got " + Describe(node));
  }
  value = parsed;
}

void YamlReader::Str(const char* key, std::string& value) {
  const YAML::Node node = Value(key);
  if (!node) return;
  if (!node.IsScalar()) throw ErrorAt(node, PathOf(key), "expected a string, got " + Describe(node));
  value = node.Scalar();
}

void YamlReader::Strs(const char* key, std::vector<std::string>& value) {
  const YAML::Node node = Value(key);
  if (!node) return;
  if (!node.IsSequence()) throw ErrorAt(node, PathOf(key), "expected a list of strings, got " + Describe(node));
  std::vector<std::string> strings;
  for (size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) {
      throw ErrorAt(node[i], PathOf(key) + "." + std::to_string(i), "expected a string, got " + Describe(node[i]));
    }
    strings.push_back(node[i].Scalar());
  }
  value = strings;
}

int YamlReader::ReadChoice(const char* key, const std::vector<const char*>& names) {
  const YAML::Node node = Value(key);
  if (!node) return -1;
  if (node.IsScalar()) {
    for (size_t i = 0; i < names.size(); ++i) {
      if (node.Scalar() == names[i]) return static_cast<int>(i);
    }
  }
  std::string list;
  for (const char* name : names) list += std::string(list.empty() ? "" : ", ") + name;
  throw ErrorAt(node, PathOf(key), "expected one of {" + list + "}, got " + Describe(node));
}

void YamlReader::ReadRow(const YAML::Node& node, const std::string& path, double* out, size_t n,
                         double lo, double hi) const {
  if (!node.IsSequence() || node.size() != n) {
    throw ErrorAt(node, path,
                  "expected a list of " + std::to_string(n) + " numbers, got " +
                      (node.IsSequence() ? "a list of " + std::to_string(node.size()) : Describe(node)));
  }
  // Every element is checked before any is stored, so a bad row leaves `out` as it was.
  std::vector<double> values(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string element = path + "[" + std::to_string(i) + "]";
    values[i] = ToDouble(node[i], element);
    CheckRange(node[i], element, values[i], lo, hi);
  }
  std::copy(values.begin(), values.end(), out);
}

void YamlReader::ReadRowAt(const char* key, double* out, size_t n, double lo, double hi) {
  const YAML::Node node = Value(key);
  if (!node) return;
  ReadRow(node, PathOf(key), out, n, lo, hi);
}

size_t YamlReader::BeginRows(const char* key) {
  const YAML::Node node = Value(key);
  if (!node) return kAbsent;
  if (!node.IsSequence()) throw ErrorAt(node, PathOf(key), "expected a list, got " + Describe(node));
  return node.size();
}

void YamlReader::ReadRowElement(const char* key, size_t index, double* out, size_t n, double lo,
                                double hi) {
  const YAML::Node list = ChildOf(stack_.back().node, key, false);
  ReadRow(list[index], PathOf(key) + "." + std::to_string(index), out, n, lo, hi);
}

size_t YamlReader::BeginList(const char* key) {
  const YAML::Node node = Value(key);
  if (!node) return kAbsent;
  if (!node.IsSequence()) throw ErrorAt(node, PathOf(key), "expected a list, got " + Describe(node));
  return node.size();
}

void YamlReader::BeginListElement(const char* key, size_t index) {
  const YAML::Node list = ChildOf(stack_.back().node, key, false);
  const YAML::Node element = list[index];
  const std::string path = PathOf(key) + "." + std::to_string(index);
  nodes_.emplace(path, element);
  if (!element.IsMap()) throw ErrorAt(element, path, "expected a mapping, got " + Describe(element));
  stack_.push_back(MapContext{element, path, {}});
}

void YamlReader::Required(const char* key) {
  const MapContext& context = stack_.back();
  if (!Present(ChildOf(context.node, key, false))) {
    throw ErrorAt(context.node, Join(context.path, key), "is required");
  }
}

void YamlReader::NumMap(const char* key, std::map<std::string, double>& value, double lo, double hi) {
  BeginSection(key);
  const YAML::Node node = stack_.back().node;
  if (node.IsDefined() && node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;  // EndMap() names it
      double number = 0.0;
      Num(kv.first.Scalar().c_str(), number, lo, hi);
      if (Present(kv.second)) value[kv.first.Scalar()] = number;
    }
  }
  EndMap();
}

std::vector<std::string> YamlReader::BeginKeyedList(const char* key) {
  BeginSection(key);
  std::vector<std::string> names;
  const YAML::Node node = stack_.back().node;
  if (node.IsDefined() && node.IsMap()) {
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) names.push_back(kv.first.Scalar());
    }
  }
  return names;
}

void YamlReader::BeginKeyedElement(const std::string& name) {
  MapContext& parent = stack_.back();
  parent.read.insert(name);
  const YAML::Node element = ChildOf(parent.node, name, false);
  const std::string path = Join(parent.path, name);
  nodes_.emplace(path, ChildOf(parent.node, name, true));
  stack_.push_back(MapContext{element, path, {}});
  if (!element.IsMap()) throw ErrorAt(element, path, "expected a mapping, got " + Describe(element));
}

void YamlReader::CheckPlainKeys(const YAML::Node& node, const std::string& path) const {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) CheckPlainKeys(node[i], path + "." + std::to_string(i));
  } else if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw ErrorAt(kv.first, Join(path, "?"), "a key must be a plain name, got " + Describe(kv.first));
      }
      CheckPlainKeys(kv.second, Join(path, kv.first.Scalar()));
    }
  }
}

void YamlReader::Raw(const char* key, YAML::Node& value) {
  const YAML::Node node = Value(key);
  if (!node) return;
  if (!node.IsMap()) throw ErrorAt(node, PathOf(key), "expected a mapping, got " + Describe(node));
  // Whoever reads the copy later cannot say where a bad key was: check them here.
  CheckPlainKeys(node, PathOf(key));
  value = YAML::Clone(node);
}

bool YamlReader::Given(const std::string& path) const { return nodes_.count(path) > 0; }

InputError YamlReader::ErrorFor(const std::string& path, const std::string& problem) const {
  const auto it = nodes_.find(path);
  return ErrorAt(it != nodes_.end() ? it->second : YAML::Node(YAML::NodeType::Undefined), path, problem);
}

InputError YamlReader::Error(const std::string& key, const std::string& problem) const {
  const MapContext& context = stack_.back();
  const std::string path = key.empty() ? context.path : Join(context.path, key);
  const auto it = nodes_.find(path);
  const YAML::Node at = it != nodes_.end() ? it->second : context.node;
  return ErrorAt(at, path.empty() ? "(top level)" : path, problem);
}

InputError YamlReader::ErrorAt(const YAML::Node& node, const std::string& path,
                               const std::string& problem) const {
  // A value that came from an override is reported against the override: the most
  // specific one, when one overrides a part of another's value.
  const std::string* origin = nullptr;
  size_t origin_length = 0;
  for (const auto& [override_path, text] : overrides_) {
    if ((path == override_path || path.rfind(override_path + ".", 0) == 0 ||
         path.rfind(override_path + "[", 0) == 0) &&
        (origin == nullptr || override_path.size() > origin_length)) {
      origin = &text;
      origin_length = override_path.size();
    }
  }
  if (origin != nullptr) return InputError(*origin + ": key '" + path + "': " + problem);
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  return InputError(Located(file_, mark) + ": key '" + path + "': " + problem);
}

// ---------------------------------------------------------------------------------
// YamlWriter.

YamlWriter::YamlWriter() { out_ << YAML::BeginMap; }

void YamlWriter::WriteRow(const double* row, size_t n) {
  out_ << YAML::Flow << YAML::BeginSeq;
  for (size_t i = 0; i < n; ++i) out_ << FormatDouble(row[i]);
  out_ << YAML::EndSeq;
}

void YamlWriter::NumMap(const char* key, const std::map<std::string, double>& value, double, double) {
  out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
  for (const auto& [name, number] : value) out_ << YAML::Key << name << YAML::Value << FormatDouble(number);
  out_ << YAML::EndMap;
}

void YamlWriter::Raw(const char* key, const YAML::Node& value) {
  out_ << YAML::Key << key << YAML::Value;
  if (value.IsDefined() && !value.IsNull()) {
    out_ << value;
  } else {
    out_ << YAML::BeginMap << YAML::EndMap;
  }
}

std::string YamlWriter::Text() {
  out_ << YAML::EndMap;
  return std::string(out_.c_str()) + "\n";
}

// ---------------------------------------------------------------------------------
// ParamLister.

ParamInfo& ParamLister::Add(const char* key, const char* kind, double lo, double hi, std::string text) {
  ParamInfo info;
  info.path = Join(key);
  info.kind = kind;
  info.lo = lo;
  info.hi = hi;
  info.default_text = std::move(text);
  params_.push_back(std::move(info));
  return params_.back();
}

std::string ParamLister::Row(const double* values, size_t n) {
  std::string text = "[";
  for (size_t i = 0; i < n; ++i) text += (i ? ", " : "") + FormatDouble(values[i]);
  return text + "]";
}

const ParamInfo* ParamLister::Find(const std::string& path) const {
  for (const ParamInfo& info : params_) {
    if (info.path == path) return &info;
  }
  return nullptr;
}

}  // namespace hexsim::schema
