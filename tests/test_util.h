// Helpers shared by the tests: scratch folders, files, and a registry of the
// first-party plugins from the build tree.
#ifndef KRON_TESTS_TEST_UTIL_H_
#define KRON_TESTS_TEST_UTIL_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "kron/engine/observer.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/results.h"
#include "kron/engine/scenario.h"
#include "kron/engine/simulation.h"
#include "kron/engine/study.h"

namespace kron::test {

/// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id too: two test runs at once (two builds' suites) share no folder.
    path_ = std::filesystem::temp_directory_path() /
            ("kron_test_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name, const std::string& text) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline PluginRegistry& Plugins() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry();
    reg->LoadDirectory(KRON_TEST_PLUGIN_DIR);
    return reg;
  }();
  return *r;
}

inline std::unique_ptr<Study> BuildStudy(const std::string& scenario_path) {
  return Study::Build(ReadScenario(scenario_path), Plugins());
}

/// Simulate with the result files in `dir`, as kron simulate writes them.
inline SimulationResult SimulateInto(Study& study, const std::string& dir) {
  ResultFiles files(dir);
  return Simulate(study, {&files});
}

/// Keeps a run's rows in memory, by column name.
struct Rows : Observer {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void Start(const Study&, const RecordLayout& l) override { columns = l.columns; }
  void Row(double, const std::vector<double>& v) override { rows.push_back(v); }
  double At(size_t row, const std::string& column) const {
    for (size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == column) return rows.at(row)[k];
    ADD_FAILURE() << "no column " << column;
    return 0;
  }
};

inline std::string Ieee37() {
  return std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/ieee37.json";
}

/// A scenario on `network`: droop inverters on the sources, constant-power loads on
/// the rest, with the given droop and setpoint rules, plus `extra` TOML.
inline std::string DroopScenario(const TempDir& dir, const std::string& network,
                                 const std::string& D = "rating / 3.7699111843",
                                 const std::string& P_star = "0.6 * rating",
                                 const std::string& extra = "") {
  return dir.File(
      "scenario.toml",
      "format = \"kron-scenario/1\"\nname = \"test\"\nnetwork = \"" + network +
          "\"\n"
          "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nrating = \"rating\"\n"
          "D = \"" +
          D + "\"\nP_star = \"" + P_star +
          "\"\n"
          "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star = "
          "\"-p_load\"\n" +
          extra);
}

/// TOML for DAPI (kron.secondary.dapi with gain k, a rule) on the buses `select` picks,
/// linked by kron.link.consensus links of weight w over a generated `graph`; D is the rule
/// of the droop coefficients of the inverters the controllers drive.
inline std::string DapiBlocks(const std::string& select = "\"sources\"",
                              const std::string& graph = "ring", const std::string& k = "0.2",
                              double w = 5.0, const std::string& D = "rating / 3.7699111843") {
  return "[[layer]]\nname = \"comm\"\nselect = " + select + "\ngraph = \"" + graph +
         "\"\nmodel = \"kron.link.consensus\"\nw = " + std::to_string(w) +
         "\n[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = " + select +
         "\nk = \"" + k + "\"\nD = \"" + D + "\"\n";
}

/// Expect `f` to throw kron::Error whose message contains every one of `parts`.
template <class F>
void ExpectError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning " << *parts.begin();
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
  }
}

}  // namespace kron::test

#endif  // KRON_TESTS_TEST_UTIL_H_
