// Parameter schemas: every component's parameters are declared once, next to their
// struct, by a function template that walks the struct with a visitor:
//
//   template <class V>
//   void VisitParams(V& v, CortexParams& p) {
//     v.Num("position_jitter_std_m", p.position_jitter_std_m, 0, 1);
//     v.Num("dropout_mean_s", p.dropout_mean_s, 1e-6, 1e6);
//   }
//
// A declaration gives the key, the field and its range. The rest of what describes a
// parameter is already beside it: the default is the struct's member initialiser, the
// unit is the key's suffix (the house naming rule: `_m`, `_s`, `_rad_s`, `_hz`, ...;
// `_unit` for MikroKopter units), and the doc is the field's `///<` comment.
//
// The same walk serves every use, so the keys that are read, written, listed and
// overridden can never differ (bridge/schema/yaml_schema.h has the visitors):
// - YamlReader: YAML -> struct, checking type and range, rejecting unknown keys, with
//   errors naming file, line and full key;
// - YamlWriter: struct -> YAML (the effective configuration, every value);
// - ParamLister: the catalogue of keys with kind, range and default (for docs, for
//   checking a key before it is overridden, dispersed or swept).
//
// The visitor protocol (every visitor provides all of these):
//   Section(key, body)                         a nested mapping; body() declares its keys
//   Num(key, double&, lo, hi)                  a finite number in [lo, hi]
//   Int(key, T&, lo, hi)                       an integer (any integral T) in [lo, hi]
//   Bool(key, bool&)                           true or false
//   Str(key, std::string&)                     a string
//   Choice(key, E&, const Choices<E>&)         one of named options (an enum)
//   Nums(key, std::array<double,N>& | Eigen::Matrix<double,N,1>&, lo, hi)  N numbers
//   Rows(key, std::vector<std::array<double,N>>&, lo, hi)  a list of rows of N numbers
//   List(key, std::vector<T>&, body(T&))       a list of mappings
//   Peek(key, fallback, const Choices<E>&)     the value of a tag read ahead (readers);
//                                              writers and listers return `fallback`
//   Required(key)                              the key must be present (readers only)
//   static constexpr bool kReads               true for visitors that fill the struct
//
// This header is standard library only: parameter headers of every program (hexfsw
// included) may include it.
#pragma once

#include <utility>
#include <vector>

namespace hexsim::schema {

/// The named options of an enum parameter, in the order they are documented.
template <class E>
using Choices = std::vector<std::pair<const char*, E>>;

}  // namespace hexsim::schema
