// The kron command-line program: one function per subcommand, each returning the
// process exit code (0 ok, 1 refused input or failed run).
#ifndef KRON_TOOLS_KRON_COMMANDS_H_
#define KRON_TOOLS_KRON_COMMANDS_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kron/engine/plugin_registry.h"
#include "kron/engine/study.h"

namespace kron::cli {

struct Common {
  std::vector<std::string> plugins;  // --plugin FILE
};

/// The default plugins and every --plugin FILE; returns the named files that failed.
std::vector<LoadFailure> LoadPlugins(PluginRegistry& registry, const Common& c);
/// The same, and a named file that failed is an error (Error naming it and why).
void RequirePlugins(PluginRegistry& registry, const Common& c);
/// RequirePlugins, then bind the scenario at `path`; the importer's warnings and (unless
/// the run reports them itself) what the plugins logged while binding go to stderr.
std::unique_ptr<Study> LoadStudy(const Common& c, const std::string& path, PluginRegistry& registry,
                                 bool print_plugin_log = true);

int Simulate(const Common& c, const std::string& scenario, const std::string& out, bool quiet);
int Steady(const Common& c, const std::string& scenario, bool json);
int Analyze(const Common& c, const std::string& scenario, bool json);
struct DispatchOptions {
  std::string scenario;
  std::string problem = "both";  // dc, ac or both
  bool json = false;
  double beta = 0;       // D_i = β/α_i; 0: keep Σ D_i
  std::string write;     // write the scenario with the designed D here
  std::string setpoint;  // design for this setpoint (Theorem 3.4) instead
};
int Dispatch(const Common& c, const DispatchOptions& o);
int NetworkInfo(const std::string& file, bool json);
int NetworkImport(const std::string& file, const std::string& out);
int NetworkExport(const std::string& file, const std::string& incidence,
                  const std::string& laplacian);
int PluginsList(const Common& c);
int PluginsCheck(const Common& c, const std::string& id, int points, uint64_t seed, double tol);
int GenerateFeeder(size_t buses, uint64_t seed, const std::string& out);
struct SweepCommand {
  std::string file;
  std::string out;          // the table's folder (default results/<sweep name>)
  int jobs = 1;             // threads
  long case_index = -1;     // ≥ 0: this case alone, into a results folder
  double case_timeout = 0;  // s; 0: none
  bool resume = false;      // run only the cases the table in `out` lacks
  bool hdf5 = false;        // also DIR/cases.h5: the table
  bool timeseries = false;  // ... and every case's rows (implies hdf5)
  bool quiet = false;
};
int SweepCases(const Common& c, const SweepCommand& o);

}  // namespace kron::cli

#endif  // KRON_TOOLS_KRON_COMMANDS_H_
