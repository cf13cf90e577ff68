// MATPOWER case import: every radial distribution case of networks/matpower
// imports with the bus and in-service branch counts, topology and total load (after the
// files' own unit conversions) of that folder's README; a branch's per-unit impedance is
// checked by hand; malformed files are refused with file and line; and every case solves
// a primary-droop steady state with droop units placed by a selector.
#include <cmath>

#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

const std::string kCases = std::string(KRON_TEST_SOURCE_DIR) + "/networks/matpower/";

struct Case {
  const char* name;
  size_t buses, lines, islands;
  double p_mw, q_mvar;  // total load after conversion, from the upstream README
};

// The README's table (buses / branches in service / islands / load MW + j Mvar);
// case533mt_* are per phase, case15nbr and case18nbr as the files give them.
const Case kTable[] = {
    {"case4_dist", 4, 3, 1, 1.2, 0.6},        {"case10ba", 10, 9, 1, 12.37, 4.19},
    {"case12da", 12, 11, 1, 0.435, 0.405},    {"case15da", 15, 14, 1, 1.226, 1.251},
    {"case15nbr", 15, 14, 1, 1.226, 1.251},   {"case16am", 15, 14, 1, 28.7, 5.9},
    {"case16ci", 16, 13, 3, 28.7, 5.9},       {"case17me", 17, 16, 1, 13.88, 5.64},
    {"case18", 18, 17, 1, 11.6, 7.59},        {"case18nbr", 18, 17, 1, 1.411, 1.439},
    {"case22", 22, 21, 1, 0.662, 0.657},      {"case28da", 28, 27, 1, 0.761, 0.776},
    {"case33bw", 33, 32, 1, 3.715, 2.30},     {"case33mg", 33, 32, 1, 3.715, 2.30},
    {"case34sa", 34, 33, 1, 2.873, 4.636},    {"case38si", 38, 37, 1, 3.715, 2.30},
    {"case51ga", 51, 50, 1, 2.463, 1.569},    {"case51he", 51, 50, 1, 1.924, 1.06},
    {"case69", 69, 68, 1, 3.802, 2.695},      {"case70da", 70, 68, 2, 5.385, 3.688},
    {"case74ds", 74, 73, 1, 6.617, 4.447},    {"case85", 85, 84, 1, 2.514, 2.565},
    {"case94pi", 94, 93, 1, 4.797, 2.324},    {"case118zh", 118, 117, 1, 22.71, 17.04},
    {"case136ma", 136, 135, 1, 18.31, 7.93},  {"case141", 141, 140, 1, 11.94, 7.40},
    {"case533mt_hi", 533, 532, 1, 14.87, -1}, {"case1197", 1197, 1196, 1, 1.749, 0.575},
};

double TotalQ(const Network& net) {
  double q = 0;
  for (const Bus& b : net.buses) q += b.q_load;
  return q;
}

// The README rounds to 3 or 4 significant digits.
void ExpectRounded(double got, double table, const std::string& what) {
  const double digits = std::abs(table) >= 10 ? 0.01 : std::abs(table) >= 1 ? 0.001 : 0.0005;
  EXPECT_NEAR(got, table, std::max(digits, 1e-3 * std::abs(table))) << what;
}

TEST(Matpower, EveryDistributionCaseMatchesTheUpstreamTable) {
  for (const Case& c : kTable) {
    ImportReport report;
    const Network net = ReadAnyNetwork(kCases + c.name + ".m", &report);
    const Topology t = AnalyzeTopology(net);
    EXPECT_EQ(net.buses.size(), c.buses) << c.name;
    EXPECT_EQ(net.lines.size(), c.lines) << c.name;
    EXPECT_TRUE(t.radial) << c.name;
    EXPECT_EQ(t.n_islands, c.islands) << c.name;
    ExpectRounded(net.TotalLoad() * net.base_mva, c.p_mw, std::string(c.name) + " P");
    if (c.q_mvar >= 0)
      ExpectRounded(TotalQ(net) * net.base_mva, c.q_mvar, std::string(c.name) + " Q");
  }
}

TEST(Matpower, OhmsAndKilowattsAreConvertedAsTheFileSays) {
  ImportReport report;
  const Network net = ReadMatpower(kCases + "case33bw.m", &report);
  // Branch 1–2: r = 0.0922 Ω, x = 0.0470 Ω on Z_base = 12.66² / 10 Ω; bus 2: 100 kW + j60 kvar.
  const double zbase = 12.66 * 12.66 / 10;
  EXPECT_EQ(net.LineName(0), "1–2");
  EXPECT_NEAR(net.lines[0].r, 0.0922 / zbase, 1e-15);
  EXPECT_NEAR(net.lines[0].x, 0.0470 / zbase, 1e-15);
  EXPECT_NEAR(net.buses[1].p_load, 0.100 / 10, 1e-15);
  EXPECT_NEAR(net.buses[1].q_load, 0.060 / 10, 1e-15);
  EXPECT_NEAR(net.base_kv, 12.66, 0);
  EXPECT_EQ(net.buses[0].rating > 0, true);  // the substation's generator
  // The report says what was applied and what was left out.
  ASSERT_EQ(report.notes.size(), 4u);
  EXPECT_NE(report.notes[2].find("mpc.branch(:, [BR_R BR_X])"), std::string::npos)
      << report.notes[2];
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("5 branches out of service"), std::string::npos);
  // case141 turns kVA into P and Q at pf 0.85: Q/P = tan(acos 0.85) at every loaded bus.
  const Network c141 = ReadMatpower(kCases + "case141.m");
  size_t loaded = 0;
  for (const Bus& b : c141.buses) {
    if (b.p_load == 0) continue;
    ++loaded;
    EXPECT_NEAR(b.q_load / b.p_load, std::tan(std::acos(0.85)), 1e-12) << b.id;
  }
  EXPECT_GT(loaded, 80u);
}

TEST(Matpower, OhmsWithoutAConversionAreReported) {
  ImportReport report;
  ReadMatpower(kCases + "case15nbr.m", &report);
  bool said = false;
  for (const std::string& w : report.warnings) said |= w.find("speak of ohms") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(Matpower, MalformedFilesAreRefusedWithFileAndLine) {
  TempDir dir;
  const std::string head =
      "function mpc = bad\nmpc.version = '2';\nmpc.baseMVA = 10;\nmpc.bus = [\n"
      "1 3 0 0 0 0 1 1 0 12.66 1 1 1;\n2 1 100 60 0 0 1 1 0 12.66 1 1.1 0.9;\n];\n";
  const std::string gen = "mpc.gen = [\n1 0 0 10 -10 1 100 1 10 0;\n];\n";
  const std::string branch = "mpc.branch = [\n1 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n];\n";
  auto refuse = [&](const std::string& text, std::initializer_list<std::string> parts) {
    const std::string p = dir.File("bad.m", text);
    test::ExpectError([&] { ReadMatpower(p); }, parts);
  };
  refuse(head + gen + "mpc.branch = [\n1 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n",
         {"bad.m:", "unbalanced brackets"});
  refuse(head + gen + "mpc.branch = [\n1 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n1 2 3;\n];\n",
         {"bad.m:13", "matrix row 2 has 3 entries, the first row 13"});
  refuse(head + gen + branch + "mpc.branch(:, 3) = convert_ohms(mpc.branch);\n",
         {"bad.m:14", "'convert_ohms' is not defined"});
  refuse(head + gen + "mpc.branch = [\n1 7 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n];\n",
         {"bad.m", "mpc.branch row 1 names bus 7"});
  refuse(head + gen + branch + "if true\n", {"bad.m:14", "cannot follow this statement"});
  refuse("function mpc = bad\nmpc.version = '1';\n", {"only MATPOWER case format version '2'"});
  refuse(head + gen, {"no mpc.branch"});
}

// Each case, with droop units on its generator buses (one per feeder) and on its two
// most loaded buses (one in the 4-bus toy case), solves a synchronized state (Γ < 1).
TEST(Matpower, EveryCaseSolvesAPrimaryDroopSteadyState) {
  TempDir dir;
  for (const Case& c : kTable) {
    const std::string scenario = dir.File(
        "s.toml", std::string("format = \"kron-scenario/1\"\nnetwork = \"") + kCases + c.name +
                      ".m\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                      "D = \"total_load / 0.1\"\nP_star = \"-p_load\"\n"
                      "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = {most_loaded = " +
                      (c.buses > 4 ? "2" : "1") +
                      "}\n"
                      "D = \"total_load / 0.1\"\nP_star = \"-p_load\"\n"
                      "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star = "
                      "\"-p_load\"\n");
    try {
      auto study = test::BuildStudy(scenario);
      const SteadyState s = SolveSteadyState(*study);
      EXPECT_LT(s.feasibility.gamma, 1.0) << c.name;
      EXPECT_LT(s.residual_norm, 1e-9) << c.name;
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace kron
