// A kron-sweep/1 file as read (sweep_reader.cc), before its axes meet the network and
// the bound study (sweep_axes.cc).
#ifndef KRON_ENGINE_SRC_SWEEP_SWEEP_SPEC_H_
#define KRON_ENGINE_SRC_SWEEP_SWEEP_SPEC_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kron/engine/scenario.h"

namespace kron::sweep {

/// Seeded draws: element k of an axis takes its values from the counter (seed, axis, k).
struct Distribution {
  enum class Kind { kUniform, kNormal, kLognormal } kind = Kind::kUniform;
  double a = 0, b = 1;  // uniform: low, high; normal: mean, std; lognormal: mu, sigma of ln
  double low = -HUGE_VAL, high = HUGE_VAL;  // normal: truncation (redrawn outside)
};

struct Axis {
  /// kParam: a node parameter on selected buses; kLoad: the scale of every load's power
  /// setpoint; kPlace: K units among candidate buses; kEventTime: the time of a base
  /// event; kContingency: one outage per unit, line or link (N-1).
  enum class Kind { kParam, kLoad, kPlace, kEventTime, kContingency } kind = Kind::kParam;
  std::string name;   // its column in the table
  std::string where;  // sweep file:line of its [[vary]]

  // The values of kParam, kLoad and kEventTime: listed or a range (values), or draws.
  std::vector<double> values;
  bool random = false;
  Distribution distribution;
  size_t draws = 0;
  bool per_bus = false;  // kParam draws: each bus its own value (else one per case)

  // kParam
  std::string param, model;
  std::vector<std::string> layers{"electrical"};
  Selector select;  // default: all buses with the parameter
  bool scale = false;

  // kPlace: the blocks whose selector is written `replace` take the K chosen buses.
  size_t units = 0;
  Selector among;  // kPlace: the candidates; kContingency "unit": the units
  std::vector<std::pair<std::string, std::string>> among_pairs;  // kContingency lines/links
  std::string replace;
  bool combinations = false;

  size_t event = 0;  // kEventTime: the base scenario's [[event]], from 1

  // kContingency
  std::string element;  // "unit", "line" or "link"
  std::string layer;    // "link": the communication layer
  double t = 0;
  double restore = -1;  // ≥ 0: the unit, line or link comes back then
  double ramp = 0;      // a restored unit's soft start
};

struct MetricsSpec {
  double band_hz = 0.01;
  double rocof_window = 0.1;  // s
  double gamma = M_PI / 2;    // the line angle limit of the loading |θ_i − θ_j| / γ
};

struct Spec {
  std::string path, name, scenario_path, scenario_where;
  bool zip = false;
  uint64_t seed = 1;
  std::vector<Axis> axes;
  MetricsSpec metrics;
  std::string text;  // the file's text, for the fingerprint
};

/// Read a sweep from its text; messages name it `name`, relative paths resolve against
/// `base_dir`. Throws Error with name:line.
Spec ReadSpec(const std::string& text, const std::string& name, const std::string& base_dir);

/// Counter-based uniform in [0, 1) from (seed, a, b, c): the same numbers in any order.
double Uniform(uint64_t seed, uint64_t a, uint64_t b, uint64_t c);
/// A draw of `d` from the counter (seed, a, b); throws Error naming `where` when a
/// truncated normal keeps drawing outside its bounds.
double Draw(const Distribution& d, uint64_t seed, uint64_t a, uint64_t b, const std::string& where);

}  // namespace kron::sweep

#endif  // KRON_ENGINE_SRC_SWEEP_SWEEP_SPEC_H_
