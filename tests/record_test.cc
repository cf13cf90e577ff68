// [record] variables: every model variable and output, and Q_e, as columns; every
// variable of the recorded nodes in summary.json.
#include <fstream>
#include <nlohmann/json.hpp>

#include "kron/engine/observer.h"
#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::Rows;
using test::TempDir;

// The IEEE 37 feeder with AC lines, Q–V droop (n_Q = 0.05, E* = 1) and DAPI, from its
// synchronized state: every row is the steady state.
std::string AcDapi(const TempDir& dir, const std::string& record) {
  return dir.File(
      "ac.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
          "\"\n[lines]\nmodel = \"kron.line.ac\"\n"
          "[[node]]\nmodel = \"kron.inverter.droop_qv\"\nselect = \"sources\"\n"
          "rating = \"rating\"\nD = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n"
          "n_Q = 0.05\n"
          "[[node]]\nmodel = \"kron.load.pq\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
          "Q_star = \"-q_load\"\n" +
          test::DapiBlocks() + "[solver]\nt_end = 0.5\n[record]\ninterval = 0.1\n" + record);
}

TEST(Record, VariablesOutputsAndReactiveInjections) {
  TempDir dir;
  auto study = test::BuildStudy(AcDapi(
      dir,
      "buses = [\"DG799\", \"702\"]\nvariables = [\"E\", \"q\", \"Q_e\", \"comm.z\", \"u\"]\n"));
  Rows rows;
  ResultFiles files(dir.Path("out"));
  const SimulationResult r = Simulate(*study, {&rows, &files});
  ASSERT_TRUE(r.ok) << r.error;
  // z and u are the DAPI controller's, at the inverter only.
  const std::vector<std::string> columns{"omega:DG799", "omega:702", "P_e:DG799",    "P_e:702",
                                         "E:DG799",     "E:702",     "q:DG799",      "q:702",
                                         "Q_e:DG799",   "Q_e:702",   "comm.z:DG799", "u:DG799"};
  EXPECT_EQ(rows.columns, columns);
  double d = 0;
  ASSERT_TRUE(study->NodeParam(study->network().BusIndex("DG799", ""), "D", &d, "comm"));
  for (size_t i = 0; i < rows.rows.size(); ++i) {
    for (const char* bus : {"DG799", "702"}) {
      // q is Q_e by its row (F_q = −q + Q_e).
      EXPECT_NEAR(rows.At(i, std::string("q:") + bus), rows.At(i, std::string("Q_e:") + bus), 1e-9);
    }
    // At the inverter the Q–V droop's equilibrium E = E* − n_Q Q_e; at the PQ load the
    // voltage sags below 1.
    EXPECT_NEAR(rows.At(i, "E:DG799"), 1.0 - 0.05 * rows.At(i, "Q_e:DG799"), 1e-9);
    EXPECT_LT(rows.At(i, "E:702"), 1.0);
    // DAPI's output u = −D z (its gain and parameter factor), and z = −ω_sync ... = 0 once
    // restored: u is the secondary power the inverter adds.
    EXPECT_NEAR(rows.At(i, "u:DG799"), -d * rows.At(i, "comm.z:DG799"), 1e-15);
    EXPECT_NEAR(rows.At(i, "omega:DG799"), 0.0, 1e-9);
    EXPECT_GT(rows.At(i, "u:DG799"), 0.0);
  }
  // summary.json: every variable of every node at the recorded buses.
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.Path("out/summary.json")));
  const auto& v = j["final"]["variables"];
  EXPECT_NEAR(v["DG799"]["electrical"]["E"].get<double>(), rows.At(rows.rows.size() - 1, "E:DG799"),
              1e-12);
  EXPECT_NEAR(v["DG799"]["comm"]["z"].get<double>(), rows.At(rows.rows.size() - 1, "comm.z:DG799"),
              1e-12);
  EXPECT_TRUE(v["702"]["electrical"].contains("q"));
  EXPECT_FALSE(v["702"].contains("comm"));
  // The same header in timeseries.csv.
  std::ifstream csv(dir.Path("out/timeseries.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(0, 2), "t,");
  EXPECT_NE(header.find(",comm.z:DG799,u:DG799"), std::string::npos) << header;
}

TEST(Record, BadVariablesAreRefusedWithTheirLine) {
  TempDir dir;
  auto refused = [&](const std::string& record, std::initializer_list<std::string> parts) {
    test::ExpectError([&] { Simulate(*test::BuildStudy(AcDapi(dir, record))); }, parts);
  };
  refused("variables = [\"nothing\"]\n",
          {"ac.toml:", "[record] variables", "no node at the recorded buses", "'nothing'"});
  refused("variables = [\"comm.E\"]\n", {"'comm.E'"});
  test::ExpectError([&] { test::BuildStudy(AcDapi(dir, "variables = [\"E\", \"E\"]\n")); },
                    {"ac.toml:", "'E' is listed twice"});
  test::ExpectError([&] { test::BuildStudy(AcDapi(dir, "variables = [\"omega\"]\n")); },
                    {"'omega' is always recorded"});
  test::ExpectError([&] { test::BuildStudy(AcDapi(dir, "variables = [1]\n")); },
                    {"ac.toml:", "must be a string"});
  test::ExpectError([&] { test::BuildStudy(AcDapi(dir, "variables = \"E\"\n")); },
                    {"'variables' must be a list"});
  // Q_e needs AC lines.
  auto inductive = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                          "[solver]\nt_end = 0.1\n[record]\nvariables = [\"Q_e\"]\n"));
  test::ExpectError([&] { Simulate(*inductive); },
                    {"Q_e needs lines with the voltage magnitude E", "kron.line.inductive"});
}

}  // namespace
}  // namespace kron
