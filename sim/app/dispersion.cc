#include "sim/app/dispersion.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "sim/standard_normal.h"

namespace hexsim::app {
namespace {

// A truncated normal redraws at most this often before it gives up (bounds far out in
// a tail).
constexpr int kMaxTruncatedDraws = 10000;

std::string OriginOf(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? file + ":" + std::to_string(mark.line + 1) : file;
}

InputError DispersionError(const std::string& origin, const std::string& key, const std::string& problem) {
  return InputError(origin + ": dispersions." + key + ": " + problem);
}

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
  return parts;
}

bool IsIndex(const std::string& part) {
  return !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
}

// A number of a law's field, or throws naming it.
double NumberField(const YAML::Node& node, const std::string& origin, const std::string& key,
                   const std::string& field) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    throw DispersionError(origin, key, field + " must be a finite number");
  }
  return value;
}

// A [LO, HI] pair with LO <= HI.
void BoundsField(const YAML::Node& node, const std::string& origin, const std::string& key,
                 const std::string& field, double* lo, double* hi) {
  if (!node.IsSequence() || node.size() != 2) {
    throw DispersionError(origin, key, field + " must be a list [lo, hi]");
  }
  *lo = NumberField(node[0], origin, key, field + "[0]");
  *hi = NumberField(node[1], origin, key, field + "[1]");
  if (*lo > *hi) throw DispersionError(origin, key, field + " must have lo <= hi");
}

// Rejects fields of a law's mapping other than `allowed`.
void OnlyFields(const YAML::Node& law, const std::string& origin, const std::string& key,
                const std::vector<std::string>& allowed) {
  for (const auto& field : law) {
    if (!field.first.IsScalar()) throw DispersionError(origin, key, "a field name must be a plain name");
    const std::string name = field.first.Scalar();
    bool known = false;
    for (const std::string& a : allowed) known = known || a == name;
    if (!known) throw DispersionError(origin, key, "unknown field '" + name + "'");
  }
}

Dispersion ReadOne(const std::string& key, const YAML::Node& spec, const std::string& origin) {
  Dispersion d;
  d.key = key;
  d.origin = origin;
  if (key.empty() || key == "seed" || key.rfind("seed.", 0) == 0 || key == "dispersions" ||
      key.rfind("dispersions.", 0) == 0) {
    throw DispersionError(origin, key, "cannot be dispersed");
  }
  for (const std::string& part : SplitPath(key)) {
    if (part.empty()) throw DispersionError(origin, key, "empty key in path");
  }
  if (!spec.IsMap() || spec.size() != 1) {
    throw DispersionError(origin, key, "must be exactly one of {normal: ...}, {uniform: ...}, {choice: [...]}");
  }
  const std::string law_name = spec.begin()->first.as<std::string>("");
  const YAML::Node law = spec.begin()->second;
  if (law_name == "normal") {
    d.law = Dispersion::Law::kNormal;
    if (!law.IsMap()) throw DispersionError(origin, key, "normal must be {mean|scale: X, std: S}");
    OnlyFields(law, origin, key, {"mean", "scale", "std", "truncate"});
    const bool has_mean = law["mean"].IsDefined(), has_scale = law["scale"].IsDefined();
    if (has_mean == has_scale) throw DispersionError(origin, key, "normal needs exactly one of mean and scale");
    d.relative = has_scale;
    d.center = NumberField(has_mean ? law["mean"] : law["scale"], origin, key, has_mean ? "mean" : "scale");
    if (!law["std"].IsDefined()) throw DispersionError(origin, key, "normal needs std");
    d.std = NumberField(law["std"], origin, key, "std");
    if (d.std < 0.0) throw DispersionError(origin, key, "std must be >= 0");
    if (law["truncate"].IsDefined()) {
      BoundsField(law["truncate"], origin, key, "truncate", &d.lo, &d.hi);
      if (d.center < d.lo || d.center > d.hi) {
        throw DispersionError(origin, key, "truncate must contain the " + std::string(has_mean ? "mean" : "scale"));
      }
    }
  } else if (law_name == "uniform") {
    d.law = Dispersion::Law::kUniform;
    if (law.IsMap()) {
      OnlyFields(law, origin, key, {"scale"});
      if (!law["scale"].IsDefined()) throw DispersionError(origin, key, "uniform needs [lo, hi] or {scale: [lo, hi]}");
      d.relative = true;
      BoundsField(law["scale"], origin, key, "uniform.scale", &d.lo, &d.hi);
    } else {
      BoundsField(law, origin, key, "uniform", &d.lo, &d.hi);
    }
  } else if (law_name == "choice") {
    d.law = Dispersion::Law::kChoice;
    if (!law.IsSequence() || law.size() == 0) throw DispersionError(origin, key, "choice must be a non-empty list");
    for (const auto& value : law) d.choices.push_back(YAML::Clone(value));
  } else {
    throw DispersionError(origin, key, "unknown law '" + law_name + "' (normal, uniform or choice)");
  }
  return d;
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a, 64 bit.
uint64_t HashName(const std::string& name) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The node at `parts` of `tree`, through maps and list indices; undefined if absent.
YAML::Node NodeAt(const YAML::Node& tree, const std::vector<std::string>& parts, size_t count) {
  YAML::Node current;
  current.reset(tree);
  for (size_t i = 0; i < count; ++i) {
    YAML::Node next;
    if (current.IsSequence() && IsIndex(parts[i])) {
      const size_t index = std::strtoull(parts[i].c_str(), nullptr, 10);
      if (index >= current.size()) return YAML::Node(YAML::NodeType::Undefined);
      next.reset(current[index]);
    } else if (current.IsMap() && current[parts[i]].IsDefined()) {
      next.reset(current[parts[i]]);
    } else {
      return YAML::Node(YAML::NodeType::Undefined);
    }
    current.reset(next);
  }
  return current;
}

// Sets `value` at `parts` of `root`; a missing list on the way is copied from `nominal`,
// a missing mapping created.
void SetAt(YAML::Node* root, const std::vector<std::string>& parts, const YAML::Node& value,
           const YAML::Node& nominal, const Dispersion& d) {
  if (!root->IsMap()) *root = YAML::Node(YAML::NodeType::Map);
  YAML::Node current;
  current.reset(*root);
  for (size_t i = 0; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    if (current.IsSequence()) {
      const size_t index = IsIndex(parts[i]) ? std::strtoull(parts[i].c_str(), nullptr, 10) : current.size();
      if (index >= current.size()) throw DispersionError(d.origin, d.key, "'" + parts[i] + "' is not an index of the list");
      if (last) {
        current[index] = value;
        return;
      }
      YAML::Node next;
      next.reset(current[index]);
      current.reset(next);
      continue;
    }
    if (!current.IsMap()) throw DispersionError(d.origin, d.key, "the path runs through a value that is not a mapping");
    if (last) {
      current[parts[i]] = value;
      return;
    }
    if (!current[parts[i]].IsDefined() || current[parts[i]].IsNull()) {
      const YAML::Node from = NodeAt(nominal, parts, i + 1);
      current[parts[i]] = from.IsSequence() ? YAML::Clone(from) : YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node next;
    next.reset(current[parts[i]]);
    current.reset(next);
  }
}

// One numeric draw of `d` around `nominal` (used only by relative laws).
double DrawNumber(const Dispersion& d, double nominal, std::mt19937_64& rng, const std::string& name) {
  double x = 0.0;
  if (d.law == Dispersion::Law::kUniform) {
    x = d.lo + (d.hi - d.lo) * Uniform01(rng);
  } else {
    const sim::StandardNormal normal;
    int tries = 0;
    do {
      if (++tries > kMaxTruncatedDraws) {
        throw DispersionError(d.origin, d.key, "no draw of " + name + " inside truncate in " +
                                                   std::to_string(kMaxTruncatedDraws) + " tries");
      }
      x = d.center + d.std * normal(rng);
    } while (x < d.lo || x > d.hi);
  }
  return d.relative ? nominal * x : x;
}

double NominalNumber(const YAML::Node& node, const Dispersion& d, const std::string& name) {
  double value = 0.0;
  if (!node.IsDefined() || !node.IsScalar() || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value)) {
    throw DispersionError(d.origin, d.key, name + " has no numeric nominal value to scale: give mean (or absolute bounds) instead");
  }
  return value;
}

}  // namespace

std::vector<Dispersion> ReadDispersions(const YAML::Node& node, const std::string& file) {
  std::vector<Dispersion> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  if (!node.IsMap()) throw InputError(OriginOf(file, node) + ": dispersions must map key paths to laws");
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      throw InputError(OriginOf(file, entry.first) + ": key 'dispersions.?': a key must be a plain name (a key path)");
    }
    const std::string key = entry.first.Scalar();
    out.push_back(ReadOne(key, entry.second, OriginOf(file, entry.first)));
  }
  return out;
}

std::mt19937_64 DispersionStream(uint64_t seed, const std::string& name) {
  return std::mt19937_64(SplitMix64(seed ^ SplitMix64(HashName(name))));
}

std::vector<DrawnValue> DrawDispersions(const std::vector<Dispersion>& dispersions, uint64_t seed,
                                        const YAML::Node& nominal, YAML::Node* root) {
  std::vector<DrawnValue> drawn;
  for (const Dispersion& d : dispersions) {
    const std::vector<std::string> parts = SplitPath(d.key);
    const YAML::Node at = NodeAt(nominal, parts, parts.size());
    if (d.law == Dispersion::Law::kChoice) {
      std::mt19937_64 rng = DispersionStream(seed, d.key);
      const size_t index = std::min(d.choices.size() - 1,
                                    static_cast<size_t>(Uniform01(rng) * static_cast<double>(d.choices.size())));
      const YAML::Node value = YAML::Clone(d.choices[index]);
      DrawnValue v;
      v.name = d.key;
      v.text = YAML::Dump(value);
      double number = 0.0;
      if (value.IsScalar() && YAML::convert<double>::decode(value, number)) v.number = number;
      SetAt(root, parts, value, nominal, d);
      drawn.push_back(v);
      continue;
    }
    // A list key draws each element on its own stream.
    if (at.IsSequence()) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (size_t i = 0; i < at.size(); ++i) {
        const std::string name = d.key + "." + std::to_string(i);
        std::mt19937_64 rng = DispersionStream(seed, name);
        const double x = DrawNumber(d, d.relative ? NominalNumber(at[i], d, name) : 0.0, rng, name);
        list.push_back(schema::FormatDouble(x));
        drawn.push_back({name, x, schema::FormatDouble(x)});
      }
      SetAt(root, parts, list, nominal, d);
      continue;
    }
    std::mt19937_64 rng = DispersionStream(seed, d.key);
    const double x = DrawNumber(d, d.relative ? NominalNumber(at, d, d.key) : 0.0, rng, d.key);
    SetAt(root, parts, YAML::Node(schema::FormatDouble(x)), nominal, d);
    drawn.push_back({d.key, x, schema::FormatDouble(x)});
  }
  return drawn;
}

nlohmann::json DispersedMetrics(const std::vector<DrawnValue>& drawn) {
  nlohmann::json out = nlohmann::json::object();
  for (const DrawnValue& value : drawn) {
    nlohmann::json* node = &out;
    for (const std::string& part : SplitPath(value.name)) node = &(*node)[part];
    if (std::isnan(value.number)) {
      *node = value.text;
    } else {
      *node = value.number;
    }
  }
  return out;
}

}  // namespace hexsim::app
