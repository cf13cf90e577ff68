// Embedding kron: a network made in code, a scenario from text, one bound study, and
// four runs of it at once, each in its own context with another load, observed in memory.
// Each run's final frequency is checked against Theorem 3.2, ω = Σ P* / Σ D.
#include <kron/engine/context.h>
#include <kron/engine/error.h>
#include <kron/engine/observer.h>
#include <kron/engine/plugin_registry.h>
#include <kron/engine/scenario.h>
#include <kron/engine/simulation.h>
#include <kron/engine/study.h>

#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

// Two droop inverters at the ends of a path, a load in the middle.
kron::Network ThreeBuses() {
  kron::Network net;
  net.name = "three";
  net.buses = {{"A", 0.0, 0.0, 1.0, {}}, {"L", 0.9, 0.0, 0.0, {}}, {"B", 0.0, 0.0, 0.5, {}}};
  net.lines = {{0, 1, 0.0, 0.1, {}}, {1, 2, 0.0, 0.2, {}}};
  return net;
}

constexpr const char* kScenario = R"(format = "kron-scenario/1"
name = "embedded droop"
[[node]]
model = "kron.inverter.droop"
select = "sources"
D = "rating"
P_star = "0.5 * rating"
[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
[solver]
t_end = 5
init = "flat"
[record]
interval = 0.5
)";

// The last row it saw.
struct LastRow : kron::Observer {
  std::vector<double> values;
  void Row(double, const std::vector<double>& v) override { values = v; }
};

}  // namespace

int main() {
  try {
    kron::PluginRegistry plugins;
    plugins.LoadDefault();  // the installed first-party models
    const auto study = kron::Study::Build(ThreeBuses(), kron::ParseScenario(kScenario), plugins);
    const size_t load = study->network().BusIndex("L", "main");
    const std::vector<double> loads{0.3, 0.6, 0.9, 1.2};
    std::vector<LastRow> rows(loads.size());
    std::vector<kron::SimulationResult> results(loads.size());
    std::vector<std::thread> threads;
    for (size_t k = 0; k < loads.size(); ++k)
      threads.emplace_back([&, k] {
        kron::Context context(*study);  // the study stays as it was bound
        context.SetNodeParam(load, "P_star", -loads[k]);
        results[k] = kron::Simulate(*study, context, {&rows[k]});
      });
    for (std::thread& t : threads) t.join();
    int failures = 0;
    for (size_t k = 0; k < loads.size(); ++k) {
      const double expected = (0.5 + 0.25 - loads[k]) / 1.5;  // Σ P* / Σ D
      const double omega = rows[k].values.at(0);              // omega:A, the first column
      const bool ok = results[k].ok && std::abs(omega - expected) < 1e-6;
      std::printf("load %.1f pu: ω = %+.8f rad/s, Σ P*/Σ D = %+.8f  %s\n", loads[k], omega,
                  expected, ok ? "ok" : "WRONG");
      failures += !ok;
    }
    return failures == 0 ? 0 : 1;
  } catch (const kron::Error& e) {
    std::fprintf(stderr, "droop_sweep: %s\n", e.what());
    return 1;
  }
}
