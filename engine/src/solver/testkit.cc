#include "kron/engine/testkit.h"

#include "kron/engine/error.h"
#include "kron/engine/observer.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/scenario.h"
#include "kron/engine/study.h"

namespace kron::testkit {
namespace {

struct Collect : Observer {
  StudyRun* run;
  explicit Collect(StudyRun* r) : run(r) {}
  void Start(const Study&, const RecordLayout& layout) override { run->columns = layout.columns; }
  void Row(double t, const std::vector<double>& values) override {
    run->t.push_back(t);
    run->rows.push_back(values);
  }
};

}  // namespace

std::vector<double> StudyRun::Column(const std::string& name) const {
  for (size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] != name) continue;
    std::vector<double> out;
    for (const std::vector<double>& row : rows) out.push_back(row[k]);
    return out;
  }
  std::string known;
  for (const std::string& c : columns) known += (known.empty() ? "" : ", ") + c;
  throw Error("RunStudy: no column '" + name + "' (columns: " + known + ")");
}

StudyRun RunStudy(const Network& network, const std::string& scenario_text,
                  const std::vector<std::string>& plugin_files) {
  PluginRegistry registry;
  registry.LoadDefault(plugin_files);
  for (const std::string& f : plugin_files)
    for (const LoadFailure& failure : registry.failures())
      if (failure.path == f) throw Error(f + ": cannot load the plugin: " + failure.reason);
  const auto study =
      Study::Build(network, ParseScenario(scenario_text, ".", "<RunStudy>"), registry);
  StudyRun run;
  Collect collect(&run);
  run.result = Simulate(*study, {&collect});
  if (!run.result.ok) throw Error("RunStudy: the run failed: " + run.result.error);
  return run;
}

StudyRun RunStudy(const std::string& network_path, const std::string& scenario_text,
                  const std::vector<std::string>& plugin_files) {
  return RunStudy(ReadAnyNetwork(network_path), scenario_text, plugin_files);
}

}  // namespace kron::testkit
