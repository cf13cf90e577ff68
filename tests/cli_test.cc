// The kron program as a user runs it: exit codes and what it prints.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "test_util.h"

namespace kron {
namespace {

struct KronRun {
  int code;
  std::string out;  // stdout and stderr
};

// A shell command, its stdout and stderr together.
KronRun Shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

KronRun Kron(const std::string& args) { return Shell(std::string(KRON_TEST_BINARY) + " " + args); }

const std::string kPrimary = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/primary.toml";

TEST(Cli, NetworkImportFromMatpower) {
  test::TempDir dir;
  const std::string m = std::string(KRON_TEST_SOURCE_DIR) + "/networks/matpower/case33bw.m";
  const KronRun r = Kron("network import " + m + " --out " + dir.Path("c33.json"));
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* s :
       {"applied mpc.branch(:, [BR_R BR_X])", "warning:", "5 branches out of service",
        "33 buses, 32 lines, radial, 1 island, load 0.3715 pu + j0.23 pu on 10 MVA"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  // The converted file (12 significant digits) and the case itself give the same facts.
  const KronRun a = Kron("network info " + dir.Path("c33.json") + " --json");
  const KronRun b = Kron("network info " + m + " --json");
  EXPECT_EQ(a.code, 0);
  auto facts = [](const std::string& out) {
    const size_t from = out.find("\"buses\""), to = out.find("\"phi_min\"");
    return out.substr(from, to - from);
  };
  EXPECT_EQ(facts(a.out), facts(b.out));
  // A bad file fails with its line and a non-zero exit.
  const std::string bad =
      dir.File("bad.m", "function mpc = bad\nmpc.version = '2';\nmpc.baseMVA = foo;\n");
  const KronRun e = Kron("network import " + bad + " --out " + dir.Path("x.json"));
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.out.find("bad.m:3: 'foo' is not defined"), std::string::npos) << e.out;
}

TEST(Cli, Analyze) {
  const KronRun r = Kron("analyze " + kPrimary);
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* s :
       {"ω_sync = -0.1755984946 rad/s", "Γ = 0.0646579 (binding line 701–DG701",
        "loading margin: every load × 15.466", "(equal: Theorem 3.3)", "met at every source"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const KronRun j = Kron("analyze " + kPrimary + " --json");
  EXPECT_EQ(j.code, 0);
  EXPECT_NE(j.out.find("\"loading_margin_line\": \"701–DG701\""), std::string::npos) << j.out;
  // Theorem 3.2's shifted injections P̃_i = P*_i − D_i ω_sync and flows with B ξ = P̃.
  const auto a = nlohmann::json::parse(j.out);
  const double omega = a["omega_sync"][0].get<double>();
  std::map<std::string, double> p_shifted;
  for (const auto& e : a["shifted_injections"]) p_shifted[e["bus"]] = e["p"].get<double>();
  EXPECT_NEAR(p_shifted["DG701"], 0.6 * 0.35 - 0.35 / 3.7699111843 * omega, 1e-10);
  EXPECT_NEAR(p_shifted["701"], -0.63, 1e-10);
  for (const auto& f : a["branch_flows"])
    if (f["line"] == "701–DG701") {
      EXPECT_NEAR(f["xi"].get<double>(), -p_shifted["DG701"], 1e-10);
      EXPECT_NEAR(f["theta_difference"].get<double>(),
                  std::asin(f["xi"].get<double>() / f["a"].get<double>()), 1e-10);
    }
  EXPECT_NE(r.out.find("most loaded lines"), std::string::npos) << r.out;
}

TEST(Cli, Dispatch) {
  test::TempDir dir;
  const std::string econ = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/economic.toml";
  const KronRun r = Kron("dispatch " + econ + " --write " + dir.Path("opt.toml") + " --beta 0.3");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* s :
       {"λ = -0.02515033229", "DC dispatch (31)", "AC dispatch (9)", "(equal)",
        "Theorem 5.1 (tree: the two agree)", "D_i = β / α_i (Theorem 5.2), β = 0.3"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  const KronRun s = Kron("steady " + dir.Path("opt.toml"));
  EXPECT_EQ(s.code, 0) << s.out;
  EXPECT_EQ(Kron("dispatch " + econ + " --setpoint x.csv").code, 1);
  // Droop units without a cost share the load too: said when the design is written.
  const std::string partial = dir.File(
      "partial.toml", "format = \"kron-scenario/1\"\nname = \"p\"\nnetwork = \"" + test::Ieee37() +
                          "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                          "D = 0.05\nP_star = \"0.6 * rating\"\n[[node]]\nmodel = "
                          "\"kron.load.constant_power\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
                          "[dispatch]\nselect = [\"DG799\", \"DG701\"]\nalpha = 1.0\n"
                          "generation_limits = false\n");
  const KronRun p = Kron("dispatch " + partial + " --write " + dir.Path("p.toml"));
  EXPECT_EQ(p.code, 0) << p.out;
  EXPECT_NE(p.out.find("warning: bus DG712 has droop (D = 0.05) but no cost"), std::string::npos)
      << p.out;
  EXPECT_EQ(Kron("dispatch " + kPrimary).code, 1);  // no [dispatch]

  // A meshed network: the two problems differ in the loop flows, and kron says so.
  const std::string net = dir.File("mesh.json",
                                   R"({"format": "kron-network/1", "name": "mesh", "buses": [
  {"id": "A", "p_load": 0, "rating": 1.0}, {"id": "B", "p_load": 0, "rating": 1.0},
  {"id": "C", "p_load": 1.2, "rating": 0}, {"id": "D", "p_load": 0.3, "rating": 0}],
 "lines": [{"from": "A", "to": "C", "r": 0, "x": 0.5}, {"from": "B", "to": "C", "r": 0, "x": 0.5},
  {"from": "A", "to": "B", "r": 0, "x": 1.0}, {"from": "C", "to": "D", "r": 0, "x": 0.5}]})");
  const std::string mesh = test::DroopScenario(dir, net, "rating", "0.5 * rating",
                                               "[dispatch]\nalpha = { A = 1.0, B = 3.0 }\n");
  const KronRun m = Kron("dispatch " + mesh + " --json");
  ASSERT_EQ(m.code, 0) << m.out;
  const auto j = nlohmann::json::parse(m.out);
  EXPECT_FALSE(j["radial"].get<bool>());
  EXPECT_LT(j["max_u_difference"].get<double>(), 1e-7);     // u is set by the balance alone
  EXPECT_GT(j["max_flow_difference"].get<double>(), 1e-4);  // the loop flows are not
  const KronRun t = Kron("dispatch " + mesh);
  EXPECT_NE(t.out.find("meshed network (Theorem 5.1 does not apply)"), std::string::npos) << t.out;
}

TEST(Cli, NetworkInfo) {
  const KronRun r = Kron("network info " + test::Ieee37());
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* s :
       {"buses        53", "lines        52", "radial, 1 island", "total load   2.457",
        "R/X          not uniform: φ = atan2(r, x) from 0.000° to 72.178°"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(Cli, NetworkExport) {
  test::TempDir dir;
  const KronRun r = Kron("network export " + test::Ieee37() + " --laplacian " + dir.Path("L.mtx"));
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir.Path("L.mtx"));
  std::string head;
  std::getline(in, head);
  EXPECT_NE(head.find("MatrixMarket"), std::string::npos);
}

TEST(Cli, PluginsListAndCheck) {
  const KronRun list = Kron("plugins list");
  EXPECT_EQ(list.code, 0) << list.out;
  for (const char* s :
       {"kron.inverter.droop 1.0.0", "kron.load.constant_power", "kron.line.inductive", "pu*s/rad"})
    EXPECT_NE(list.out.find(s), std::string::npos) << s;
  // Outputs with their gains: the integral controller's u = −p, DAPI's u = −D z.
  for (const char* s : {"output   u [pu] = −p\n", "output   u [pu] = −D·z\n",
                        "output   omega [rad/s] = d/dt theta\n"})
    EXPECT_NE(list.out.find(s), std::string::npos) << s;
  const KronRun ok = Kron("plugins check kron.line.inductive");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("worst entry error"), std::string::npos);
  const KronRun bad = Kron("plugins check acme.none");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("unknown model id 'acme.none'"), std::string::npos);
}

TEST(Cli, PluginsCheckFailsOnAWrongJacobian) {
  const KronRun r = Kron("--plugin " + std::string(KRON_TEST_BAD_PLUGIN_DIR) +
                         "/libbad_wrong_jacobian.so plugins check test.droop_wrong_jacobian");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("MISMATCH"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("d res[0] / d yp[0]"), std::string::npos) << r.out;
}

TEST(Cli, ExplicitPluginFileAndItsFailure) {
  const KronRun r = Kron("--plugin " + std::string(KRON_TEST_BAD_PLUGIN_DIR) +
                         "/libbad_ramping_load.so --plugin "
                         "/nonexistent.so plugins list");
  // The list is printed, with the one that failed; a library the user named that cannot
  // load is an error, here as on every command.
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("test.ramping_load"), std::string::npos);
  EXPECT_NE(r.out.find("not loaded: /nonexistent.so: no such file"), std::string::npos);
  EXPECT_NE(r.out.find("kron: error: --plugin /nonexistent.so: cannot load the plugin: no such "
                       "file"),
            std::string::npos);
}

TEST(Cli, ANamedPluginThatCannotLoadIsAnErrorOnEveryCommand) {
  const std::vector<std::string> commands{"steady " + kPrimary, "analyze " + kPrimary,
                                          "plugins check kron.inverter.droop"};
  for (const std::string& command : commands) {
    const KronRun notelf = Kron("--plugin /etc/passwd " + command);
    EXPECT_EQ(notelf.code, 1) << command;
    EXPECT_NE(notelf.out.find("--plugin /etc/passwd: cannot load the plugin"), std::string::npos)
        << notelf.out;
    const KronRun dir = Kron("--plugin /tmp " + command);
    EXPECT_EQ(dir.code, 1) << command;
    EXPECT_NE(dir.out.find("--plugin /tmp: cannot load the plugin: is a directory"),
              std::string::npos)
        << dir.out;
  }
  const KronRun dev = Kron("--plugin /dev/zero plugins list");
  EXPECT_EQ(dev.code, 1);
  EXPECT_NE(dev.out.find("/dev/zero: cannot load the plugin: is not a regular file"),
            std::string::npos)
      << dev.out;
}

TEST(Cli, ANetworkOrScenarioPathThatIsNotAFileIsRefused) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.Path("dir.m"));
  for (const std::string& path : {dir.Path("dir.m"), std::string("/dev/zero"),
                                  std::string("/dev/null"), dir.Path("none.json")}) {
    const KronRun r = Kron("network info " + path);
    EXPECT_EQ(r.code, 1) << path;
    EXPECT_NE(r.out.find(path + ": cannot open network file: "), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  }
  EXPECT_NE(Kron("network info " + dir.Path("dir.m")).out.find("is a directory"),
            std::string::npos);
  EXPECT_NE(Kron("network info /dev/zero").out.find("is not a regular file"), std::string::npos);
  const KronRun s = Kron("steady /dev/zero");
  EXPECT_EQ(s.code, 1);
  EXPECT_NE(s.out.find("/dev/zero: cannot open scenario file: is not a regular file"),
            std::string::npos)
      << s.out;
}

TEST(Cli, SteadyJson) {
  const KronRun r = Kron("steady " + kPrimary + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // Σ P* = 0.6 · 3.8 − 2.457, Σ D = 3.8 / 3.7699111843.
  EXPECT_NEAR(j["omega_sync"][0].get<double>(), (0.6 * 3.8 - 2.456999) / (3.8 / 3.7699111843),
              1e-6);
  EXPECT_EQ(j["binding_line"], "701–DG701");
}

TEST(Cli, SimulateWritesResults) {
  test::TempDir dir;
  const KronRun r = Kron("simulate " + kPrimary + " --out " + dir.Path("res"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("P_e/rating"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.Path("res/timeseries.csv")));
  EXPECT_TRUE(std::filesystem::exists(dir.Path("res/summary.json")));
}

TEST(Cli, RefusedInputExitsNonZeroWithMessage) {
  test::TempDir dir;
  const std::string s =
      dir.File("bad.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                               "\"\n[[node]]\nmodel = \"kron.nope\"\nselect = \"all\"\n");
  const KronRun r = Kron("simulate " + s + " --out " + dir.Path("res"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("kron: error: "), std::string::npos);
  EXPECT_NE(r.out.find("bad.toml:3: unknown model id 'kron.nope'"), std::string::npos) << r.out;
  EXPECT_EQ(Kron("network info /nonexistent.json").code, 1);
  EXPECT_NE(Kron("steady").code, 0);  // usage error
}

TEST(Cli, InfeasibleOperatingPointRefused) {
  test::TempDir dir;
  const std::string net =
      dir.File("two.json",
               "{\"format\": \"kron-network/1\", \"buses\": ["
               "{\"id\": \"g\", \"rating\": 3}, {\"id\": \"l\", \"p_load\": 2.5}],"
               "\"lines\": [{\"from\": \"g\", \"to\": \"l\", \"x\": 0.5}]}");
  const std::string s = test::DroopScenario(dir, net, "1", "0.3");
  for (const std::string& cmd : {"steady " + s, "simulate " + s + " --out " + dir.Path("res")}) {
    const KronRun r = Kron(cmd);
    EXPECT_EQ(r.code, 1) << cmd;
    EXPECT_NE(r.out.find("Γ = 1.25"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("binding line g–l"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.Path("res/timeseries.csv")));
}

TEST(Cli, SolverFailureKeepsOutputAndExitsNonZero) {
  test::TempDir dir;
  const std::string s = dir.File(
      "s.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
          "\"\n"
          "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nD = \"rating\"\nP_star "
          "= \"rating\"\n"
          "[[node]]\nmodel = \"test.ramping_load\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
          "[solver]\nt_end = 10\n[record]\ninterval = 0.1\n");
  const KronRun r = Kron("--plugin " + std::string(KRON_TEST_BAD_PLUGIN_DIR) +
                         "/libbad_ramping_load.so simulate " + s + " --out " + dir.Path("res"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("solver failed at t = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"failed\""), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir.Path("res/timeseries.csv")));
}

TEST(Cli, GenerateFeeder) {
  test::TempDir dir;
  const KronRun g = Kron("generate feeder --buses 2000 --seed 3 --out " + dir.Path("f.json"));
  ASSERT_EQ(g.code, 0) << g.out;
  const KronRun i = Kron("network info " + dir.Path("f.json") + " --json");
  ASSERT_EQ(i.code, 0) << i.out;
  const auto j = nlohmann::json::parse(i.out);
  EXPECT_EQ(j["buses"], 2000);
  EXPECT_EQ(j["lines"], 1999);
  EXPECT_EQ(j["radial"], true);
}

// A long run (max_step forces 10^5 steps) on a generated feeder.
std::string LongRun(const test::TempDir& dir) {
  const KronRun gen =
      Kron("generate feeder --buses 2000 --seed 1 --out " + dir.Path("feeder.json"));
  EXPECT_EQ(gen.code, 0) << gen.out;
  return test::DroopScenario(
      dir, dir.Path("feeder.json"), "rating", "0.5 * rating",
      "[solver]\nt_end = 100\nmax_step = 0.001\n[record]\ninterval = 0.01\n");
}

// SIGINT and SIGTERM stop kron simulate at its next step: the rows so far, summary.json
// with "status": "interrupted" and t_reached, exit 128 + the signal.
TEST(Cli, ASignalStopsTheRunAndKeepsItsOutput) {
  test::TempDir dir;
  const std::string scenario = LongRun(dir);
  for (const auto& [name, code] : {std::pair{"INT", 130}, std::pair{"TERM", 143}}) {
    const std::string out = dir.Path(std::string("out-") + name);
    const std::string cmd = std::string("bash -c '") + KRON_TEST_BINARY + " simulate " + scenario +
                            " --out " + out + " --quiet & pid=$!; sleep 1.5; kill -" + name +
                            " $pid; wait $pid; echo code=$?'";
    const std::string text = Shell(cmd).out;
    EXPECT_NE(text.find("code=" + std::to_string(code)), std::string::npos) << text;
    EXPECT_NE(text.find("interrupted at t = "), std::string::npos) << text;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    EXPECT_EQ(j["status"], "interrupted");
    const double t = j["t_reached"].get<double>();
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, 100.0);
    std::ifstream csv(out + "/timeseries.csv");
    int rows = 0;
    for (std::string l; std::getline(csv, l);) ++rows;
    EXPECT_GT(rows, 2);
    EXPECT_FALSE(std::filesystem::exists(out + "/summary.json.part"));
  }
}

// A write that fails (a full disk: the rows go to /dev/full) stops the run naming the file;
// the summary says so.
TEST(Cli, AFullDiskStopsTheRunNamingTheFile) {
  test::TempDir dir;
  const std::string out = dir.Path("out");
  std::filesystem::create_directories(out);
  std::filesystem::create_symlink("/dev/full", out + "/timeseries.csv");
  const KronRun r = Kron("simulate " + kPrimary + " --out " + out + " --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(out + "/timeseries.csv: write failed: No space left on device"),
            std::string::npos)
      << r.out;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(j["status"], "failed");
}

}  // namespace
}  // namespace kron
