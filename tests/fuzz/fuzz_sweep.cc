// Fuzz harness: the sweep reader (TOML, kron-sweep/1), then every axis it reads met with
// a bound IEEE 37 DAPI study (with one event), and its first and last elements labelled
// and applied to a scenario (a placement) or a context (the others), without integrating.
#include <algorithm>

#include "fuzz_input.h"
#include "kron/engine/error.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/study.h"
#include "sweep/sweep_axes.h"
#include "sweep/sweep_spec.h"

namespace {

const char* const kBase = R"(format = "kron-scenario/1"
network = ")" KRON_FUZZ_IEEE37 R"("
[[node]]
model = "kron.inverter.droop"
select = "sources"
rating = "rating"
D = "rating / 3.7699111843"
P_star = "0.6 * rating"
[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
[[layer]]
name = "comm"
select = "sources"
graph = "ring"
model = "kron.link.consensus"
w = 5.0
[[node]]
layer = "comm"
model = "kron.secondary.dapi"
select = "sources"
k = 0.2
D = "rating / 3.7699111843"
[[event]]
t = 2.0
select = "loaded"
param = "P_star"
scale = 1.2
[solver]
t_end = 5.0
)";

const kron::Study& Base() {
  static kron::PluginRegistry* registry = [] {
    auto* r = new kron::PluginRegistry();
    r->LoadDefault();
    return r;
  }();
  static const std::unique_ptr<kron::Study> study =
      kron::Study::Build(kron::ParseScenario(kBase, ".", "base.toml"), *registry);
  return *study;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const kron::Study& base = Base();
  try {
    const kron::sweep::Spec spec = kron::sweep::ReadSpec(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.toml",
        kron::fuzz::Folder().string());
    for (size_t a = 0; a < spec.axes.size(); ++a) {
      const kron::sweep::ResolvedAxis axis(spec.axes[a], a, spec.seed, base);
      for (size_t k : {size_t(0), axis.size() - 1}) {
        (void)axis.Label(k);
        if (spec.axes[a].kind == kron::sweep::Axis::Kind::kPlace) {
          kron::Scenario sc = base.scenario();
          axis.Place(k, &sc);
        } else {
          kron::Context c(base);
          double last = 0;
          axis.Apply(k, &c, &last);
        }
      }
    }
  } catch (const kron::Error&) {
  }
  return 0;
}
