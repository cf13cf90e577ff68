/// @file
/// The study test kit, for outside plugin authors' tests: run a whole study, through the
/// real loader, in one call, and read its rows by column name. With it a plugin's test
/// can put the model in a real network and compare it with a built-in model it must
/// equal (docs/examples/outside_plugin). The model-level checks (the Jacobian against
/// finite differences) are kron/sdk/testkit.h, which needs no engine.
#ifndef KRON_ENGINE_TESTKIT_H_
#define KRON_ENGINE_TESTKIT_H_

#include <string>
#include <vector>

#include "kron/engine/network.h"
#include "kron/engine/simulation.h"

namespace kron::testkit {

struct StudyRun {
  SimulationResult result;
  std::vector<std::string> columns;  ///< "omega:<bus>", "P_e:<bus>", then [record] variables
  std::vector<double> t;
  std::vector<std::vector<double>> rows;  ///< one per t, one value per column
  /// Column `name` over the rows; throws Error listing the columns when there is none.
  std::vector<double> Column(const std::string& name) const;
};

/// Simulate the scenario (TOML text; relative paths in it resolve against the current
/// folder) on `network`, with the plugins of KRON_PLUGIN_PATH, the engine's own and
/// `plugin_files`. Throws Error on a refused input (as the kron command would print it)
/// and when the run fails.
StudyRun RunStudy(const Network& network, const std::string& scenario_text,
                  const std::vector<std::string>& plugin_files = {});
/// The same on a network file (any format kron reads).
StudyRun RunStudy(const std::string& network_path, const std::string& scenario_text,
                  const std::vector<std::string>& plugin_files = {});

}  // namespace kron::testkit

#endif  // KRON_ENGINE_TESTKIT_H_
