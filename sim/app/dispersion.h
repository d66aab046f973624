// Dispersions: scenario keys drawn at random from the run's seed, for Monte Carlo
// campaigns (`dispersions:` in a scenario or a sweep file; scenarios/README.md).
//
// A dispersion names a scenario key by its dotted path (the same paths `--set` takes:
// `vehicle.mass_kg`, `imu.accel_noise_std_m_s2`, `initial.position_ned_m`) and a law:
//
//   {normal: {mean: M, std: S}}           M + S z
//   {normal: {scale: K, std: S}}          nominal x (K + S z)
//   {uniform: [LO, HI]}                   uniform in [LO, HI]
//   {uniform: {scale: [LO, HI]}}          nominal x uniform in [LO, HI]
//   {choice: [A, B, ...]}                 one of the values, equally likely
//
// A normal law may add `truncate: [LO, HI]` (in the units of its mean, or of its scale
// factor): draws outside are redrawn. The nominal value is the scenario's own value of
// the key, the default when the scenario leaves it out, or the vehicle model's value
// (for `vehicle.*` and `battery.*`). A key whose value is a list (motor_thrust_scale,
// position_ned_m, wind_ned_m_s) draws each element independently; a choice picks the
// whole value.
//
// Each parameter has its own random stream, seeded by the run's seed and the
// parameter's name only (`vehicle.motor_thrust_scale.2` for a list element): adding,
// removing or reordering another dispersion never changes its draw, and the streams
// are independent of the run's noise streams.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace hexsim::app {

/// One dispersed key and its law, as read from a `dispersions:` mapping.
struct Dispersion {
  enum class Law { kNormal, kUniform, kChoice };
  std::string key;     ///< the scenario key path it sets
  Law law = Law::kNormal;
  bool relative = false;  ///< `scale`: the draw multiplies the nominal value
  double center = 0.0;    ///< normal: mean, or scale factor
  double std = 0.0;       ///< normal: standard deviation (of the value, or of the factor)
  double lo = -std::numeric_limits<double>::infinity();  ///< uniform bounds, or the truncation
  double hi = std::numeric_limits<double>::infinity();
  std::vector<YAML::Node> choices;  ///< choice: the values
  std::string origin;  ///< "FILE:LINE" of its entry, for messages
};

/// One drawn value.
struct DrawnValue {
  std::string name;  ///< the key path, with the element index for a list element
  double number = std::numeric_limits<double>::quiet_NaN();  ///< NaN for a choice that is not a number
  std::string text;  ///< the value as YAML text (what the scenario gets)
};

/// Reads a `dispersions:` mapping (key path -> law) of `file`. An absent or null node
/// gives none. Throws InputError "FILE:LINE: dispersions.KEY: problem" for a law that is
/// not exactly one of normal, uniform or choice, a missing or extra field, a negative
/// std, bounds out of order, an empty choice, or the keys `seed` and `dispersions`.
std::vector<Dispersion> ReadDispersions(const YAML::Node& node, const std::string& file);

/// The random stream of the parameter `name` of a run with seed `seed`: a 64-bit
/// Mersenne Twister seeded from the seed and a hash of the name only.
std::mt19937_64 DispersionStream(uint64_t seed, const std::string& name);

/// Draws every dispersion of `dispersions` for the run with seed `seed`, takes nominal
/// values from `nominal` (a scenario tree holding every key with its effective value),
/// and writes the drawn values into `root` (the scenario file's tree) at their keys,
/// creating maps along the path and copying a list from `nominal` before setting one of
/// its elements. Returns the drawn values in the order of `dispersions`, list elements
/// in order. Throws InputError naming the dispersion's origin when a relative law has no
/// numeric nominal value, the key's nominal shape does not fit the law (a list element
/// that does not exist), or a truncated normal finds no draw inside its bounds.
std::vector<DrawnValue> DrawDispersions(const std::vector<Dispersion>& dispersions, uint64_t seed,
                                        const YAML::Node& nominal, YAML::Node* root);

/// The drawn values as metrics.json's `dispersed` section: nested by the dots of each
/// name (`dispersed.vehicle.mass_kg`), numbers as numbers, other choices as their text.
nlohmann::json DispersedMetrics(const std::vector<DrawnValue>& drawn);

}  // namespace hexsim::app
