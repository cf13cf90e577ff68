// Golden scenarios (tests/golden/<case>/): a run compared signal by signal with its
// reference trajectory, plus the paper's invariants. See each case's README.
#include <fstream>
#include <sstream>

#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Table ReadCsv(const std::string& path) {
  std::ifstream in(path);
  Table t;
  std::string line, cell;
  std::getline(in, line);
  for (std::stringstream ss(line); std::getline(ss, cell, ',');) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::stringstream ss(line); std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

TEST(Golden, Ieee37PrimaryTransient) {
  test::TempDir dir;
  const std::string folder = std::string(KRON_TEST_SOURCE_DIR) + "/tests/golden/ieee37_primary";
  auto study = test::BuildStudy(folder + "/scenario.toml");
  Context context(*study);
  ResultFiles files(dir.Path("out"));
  const SimulationResult r = Simulate(*study, context, {&files});
  ASSERT_TRUE(r.ok) << r.error;
  const Table run = ReadCsv(dir.Path("out/timeseries.csv"));
  const Table ref = ReadCsv(folder + "/reference.csv");
  ASSERT_EQ(run.header, ref.header);
  ASSERT_EQ(run.rows.size(), ref.rows.size());
  double worst = 0;
  std::string where;
  for (size_t i = 0; i < ref.rows.size(); ++i)
    for (size_t j = 0; j < ref.header.size(); ++j) {
      const double err =
          std::abs(run.rows[i][j] - ref.rows[i][j]) / (1e-6 + 1e-6 * std::abs(ref.rows[i][j]));
      if (err > worst)
        worst = err, where = ref.header[j] + " at t = " + std::to_string(ref.rows[i][0]);
    }
  EXPECT_LE(worst, 1.0) << "worst relative deviation at " << where;

  // Invariants at the end: one frequency Σ P* / Σ D, equal loading of every inverter.
  const Network& net = study->network();
  double sum_p = 0, sum_d = 0, load = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    double p = 0, d = 0;
    context.NodeParam(b, "P_star", &p);  // as the load step left it
    sum_p += p;
    if (context.NodeParam(b, "D", &d)) {
      sum_d += d;
    } else {
      load -= p;
    }
  }
  for (size_t b = 0; b < net.buses.size(); ++b) {
    EXPECT_NEAR(r.omega[b], sum_p / sum_d, 1e-7) << net.buses[b].id;
    if (net.buses[b].rating > 0) {
      EXPECT_NEAR(r.p_e[b] / net.buses[b].rating, load / net.TotalRating(), 1e-7)
          << net.buses[b].id;
    }
  }
}

}  // namespace
}  // namespace kron
