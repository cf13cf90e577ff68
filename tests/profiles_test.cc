// Profiles ([[profile]]): node parameters that follow a time series.
//  - Quasi-static primary droop on the IEEE 37 feeder (lossless lines): summing the droop
//    rows, Σ_i D_i θ̇_i = Σ P*(t) − Σ P_e = Σ P*(t) at every instant, and with loads that
//    vary slowly every inverter runs at ω(t) = Σ P*(t) / Σ D (eq. 6 at each t).
//  - A step profile is the events it stands for; "set" is "scale" times the base; a
//    periodic series is its repetition written out.
//  - The integrator steps onto every sample; events scale a profiled parameter's base.
//  - Bad files and blocks are refused naming the file and line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr const char* kSolver = "[solver]\nt_end = {T}\nrtol = 1e-9\natol = 1e-11\n";

std::string Solver(double t_end, const std::string& extra = "") {
  std::string s = kSolver;
  s.replace(s.find("{T}"), 3, std::to_string(t_end));
  return s + extra;
}

std::unique_ptr<Study> Build(const TempDir& dir, const std::string& extra) {
  return test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                              "0.6 * rating", extra));
}

std::string Num17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Profile(const std::string& file, const std::string& extra = "") {
  return "[[profile]]\nselect = \"loaded\"\nparam = \"P_star\"\nfile = \"" + file + "\"\n" +
         extra;
}

// Σ P* of the sources and of the loads, and Σ D, as the study sets them.
struct Totals {
  double p_sources = 0, p_loads = 0, d = 0;
};
Totals Sum(const Study& s) {
  Totals t;
  const Context& c = s.initial();
  for (size_t b = 0; b < s.network().buses.size(); ++b) {
    double p = 0, d = 0;
    if (!c.NodeParam(b, "P_star", &p)) continue;
    if (c.NodeParam(b, "D", &d))
      t.p_sources += p, t.d += d;
    else
      t.p_loads += p;
  }
  return t;
}

TEST(Profiles, FrequencyFollowsTheLoadsQuasiStatically) {
  TempDir dir;
  // Loads +4 % over 2000 s, then down to 97 %, then back: slow beside the feeder's
  // time constants (D_i / a_ij ~ 10 ms), fast enough to move ω by 0.07 rad/s.
  dir.File("loads.csv", "t,value\n0,1.0\n2000,1.04\n4000,0.97\n6000,1.0\n");
  auto study = Build(dir, Profile("loads.csv") + Solver(6000, "max_step = 100\n") +
                              "[record]\ninterval = 10\nbuses = \"sources\"\n");
  const Totals tot = Sum(*study);
  test::Rows rows;
  const SimulationResult r = Simulate(*study, {&rows});
  ASSERT_TRUE(r.ok) << r.error;
  auto s = [](double t) {  // the profile, linear between its samples
    const double ts[] = {0, 2000, 4000, 6000}, v[] = {1.0, 1.04, 0.97, 1.0};
    for (int k = 0; k < 3; ++k)
      if (t <= ts[k + 1]) return v[k] + (v[k + 1] - v[k]) * (t - ts[k]) / (ts[k + 1] - ts[k]);
    return 1.0;
  };
  double lowest = 0, highest = -1e9, worst = 0;
  for (size_t i = 0; i < rows.rows.size(); ++i) {
    const double t = 10.0 * double(i);
    const double omega = (tot.p_sources + s(t) * tot.p_loads) / tot.d;
    lowest = std::min(lowest, omega), highest = std::max(highest, omega);
    for (size_t c = 0; c < rows.columns.size(); ++c)
      if (rows.columns[c].rfind("omega:", 0) == 0)
        worst = std::max(worst, std::abs(rows.rows[i][c] - omega));
  }
  EXPECT_EQ(rows.rows.size(), 601u);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(highest - lowest, 0.05);  // the profile moved the frequency
}

// What a run does at each step's end, and the rows.
struct Steps : test::Rows {
  std::vector<double> ends;
  void Step(const StepReport& s) override { ends.push_back(s.t); }
};

TEST(Profiles, TheIntegratorStepsOntoEverySample) {
  TempDir dir;
  dir.File("loads.csv", "t,value\n0,1.0\n0.37,1.05\n1.13,0.9\n2.71,1.0\n");
  auto study = Build(dir, Profile("loads.csv") + Solver(3));
  Steps steps;
  ASSERT_TRUE(Simulate(*study, {&steps}).ok);
  for (double sample : {0.37, 1.13, 2.71})
    EXPECT_NE(std::find(steps.ends.begin(), steps.ends.end(), sample), steps.ends.end())
        << "no step ends at t = " << sample;
}

// A step profile and the events it stands for give the same run.
TEST(Profiles, AStepProfileIsItsEvents) {
  TempDir dir;
  // Powers of two apart, so that the profile's p · 0.625 is the events' p · 1.25 · 0.5 to
  // the last bit.
  dir.File("steps.csv", "t,value\n0,1.0\n1.5,1.25\n3,0.625\n");
  const std::string record = "[record]\ninterval = 0.01\nbuses = \"sources\"\n";
  auto profiled =
      Build(dir, Profile("steps.csv", "interpolate = \"step\"\n") + Solver(4) + record);
  auto events = Build(dir, "[[event]]\nt = 1.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = "
                           "1.25\n[[event]]\nt = 3\nselect = \"loaded\"\nparam = \"P_star\"\nscale "
                           "= 0.5\n" +
                               Solver(4) + record);
  test::Rows a, b;
  ASSERT_TRUE(Simulate(*profiled, {&a}).ok);
  ASSERT_TRUE(Simulate(*events, {&b}).ok);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  double worst = 0;
  for (size_t i = 0; i < a.rows.size(); ++i)
    for (size_t c = 0; c < a.columns.size(); ++c)
      worst = std::max(worst, std::abs(a.rows[i][c] - b.rows[i][c]));
  EXPECT_EQ(worst, 0.0);
  // ... and moved the frequency: at the end, eq. (6) with the loads at 0.625.
  const Totals tot = Sum(*profiled);
  EXPECT_NEAR(a.At(a.rows.size() - 1, "omega:DG799"),
              (tot.p_sources + 0.625 * tot.p_loads) / tot.d,
              1e-6);
}

// mode = "set" with the values written out per bus equals mode = "scale"; a periodic
// series equals its repetition written out; an offset shifts the series' time.
TEST(Profiles, SetScalePeriodAndOffsetAgree) {
  TempDir dir;
  auto base = Build(dir, Solver(1));
  std::vector<std::string> loaded;
  std::vector<double> p;
  const Network& net = base->network();
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (net.buses[b].p_load != 0) {
      double v = 0;
      base->initial().NodeParam(b, "P_star", &v);
      loaded.push_back(net.buses[b].id), p.push_back(v);
    }
  std::string header = "t", r0 = "0", r1 = "1", r2 = "2";
  for (size_t k = 0; k < loaded.size(); ++k) {
    header += "," + loaded[k];
    r0 += "," + Num17(p[k]);
    r1 += "," + Num17(p[k] * 1.1);
    r2 += "," + Num17(p[k] * 1.0);
  }
  dir.File("set.csv", header + "\n" + r0 + "\n" + r1 + "\n" + r2 + "\n");
  dir.File("scale.csv", "t,value\n0,1\n1,1.1\n2,1\n");
  dir.File("periodic.csv", "t,value\n0,1\n1,1.1\n");
  dir.File("written_out.csv", "t,value\n0,1\n1,1.1\n2,1\n3,1.1\n4,1\n5,1.1\n6,1\n");
  dir.File("shifted.csv", "t,value\n10,1\n11,1.1\n12,1\n13,1.1\n14,1\n15,1.1\n16,1\n");
  const std::string record = "[record]\ninterval = 0.05\nbuses = \"sources\"\n";
  auto run = [&](const std::string& profile) {
    auto s = Build(dir, profile + Solver(6) + record);
    test::Rows rows;
    const SimulationResult r = Simulate(*s, {&rows});
    EXPECT_TRUE(r.ok) << r.error;
    return rows.rows;
  };
  auto distance = [](const auto& a, const auto& b) {
    EXPECT_EQ(a.size(), b.size());
    if (a.size() != b.size()) return HUGE_VAL;
    double worst = 0;
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t c = 0; c < a[i].size(); ++c) worst = std::max(worst, std::abs(a[i][c] - b[i][c]));
    return worst;
  };
  // The same to the integration error (rtol 1e-9): the interpolation rounds differently
  // ((1 − w) p + w 1.1 p against p ((1 − w) + 1.1 w)), and IDA's steps follow.
  const auto scale = run(Profile("written_out.csv"));
  EXPECT_LT(distance(run("[[profile]]\nparam = \"P_star\"\nmode = \"set\"\nfile = \"set.csv\"\n"
                         "period = 2\n"),
                     scale),
            1e-7);
  EXPECT_LT(distance(run(Profile("periodic.csv", "period = 2\n")), scale), 1e-7);
  EXPECT_LT(distance(run(Profile("shifted.csv", "offset = 10\n")), scale), 1e-7);
  EXPECT_LT(distance(run(Profile("scale.csv", "period = 2\n")), scale), 1e-7);
  // ... and all of them differ from the run without a profile: the loads swing by 10 %.
  EXPECT_GT(distance(run(""), scale), 1e-2);
}

// An event on a profiled parameter scales its base: the profile goes on multiplying.
TEST(Profiles, EventsScaleTheBase) {
  TempDir dir;
  dir.File("loads.csv", "t,value\n0,1.0\n1,0.8\n");
  auto study = Build(dir, Profile("loads.csv", "interpolate = \"step\"\n") +
                              "[[event]]\nt = 2\nselect = \"loaded\"\nparam = \"P_star\"\nscale = "
                              "1.5\n" +
                              Solver(6));
  const Totals tot = Sum(*study);
  const SimulationResult r = Simulate(*study, {});
  ASSERT_TRUE(r.ok) << r.error;
  const size_t b = study->network().BusIndex("DG799", "test");
  EXPECT_NEAR(r.omega[b], (tot.p_sources + 0.8 * 1.5 * tot.p_loads) / tot.d, 1e-7);
  // The study's own parameters are what the scenario set, after the run as before.
  EXPECT_EQ(Sum(*study).p_loads, tot.p_loads);
}

TEST(Profiles, BadFilesAndBlocksAreRefusedWithTheirLine) {
  TempDir dir;
  auto refused = [&](const std::string& csv, const std::string& extra,
                     std::initializer_list<std::string> parts) {
    dir.File("bad.csv", csv);
    test::ExpectError([&] { Build(dir, extra.empty() ? Profile("bad.csv") : extra); }, parts);
  };
  refused("t,value\n0,1\n2,1.1\n2,1.2\n", "", {"bad.csv:4", "does not increase"});
  refused("t,value\n0,1\n1,nan\n", "", {"bad.csv:3", "'value'", "not a finite number"});
  refused("t,value\n0,1\n1,1,2\n", "", {"bad.csv:3", "3 fields"});
  refused("time,value\n0,1\n", "", {"bad.csv:1", "header"});
  refused("t,value\n", "", {"bad.csv", "no sample"});
  refused("# a comment\nt,799,701\n0,1,1\n", "", {"bad.csv:2", "no column for bus", "selected by"});
  refused("t,value\n0,1\n", Profile("bad.csv") + "[[profile]]\nselect = \"sources\"\n"
                                                 "param = \"P_nominal\"\nfile = \"bad.csv\"\n",
          {"scenario.toml:", "no device on layer 'electrical' has a parameter 'P_nominal'",
           "parameters of kron.inverter.droop"});
  refused("t,value\n0,1\n1,-1\n",
          "[[profile]]\nselect = \"sources\"\nparam = \"D\"\nfile = \"bad.csv\"\n",
          {"bad.csv:3", "bus DG799", "parameter D = -", "out of bounds"});
  refused("t,value\n0,1\n5,1\n", Profile("bad.csv", "period = 2\n"),
          {"scenario.toml:", "period = 2 s is shorter than the series"});
  refused("t,value\n0,1\n", "[[profile]]\nparam = \"P_star\"\nfile = \"bad.csv\"\n",
          {"scenario.toml:", "needs select"});
  refused("t,value\n0,1\n", Profile("bad.csv", "interpolate = \"cubic\"\n"),
          {"scenario.toml:", "'interpolate' must be"});
  refused("t,value\n0,1\n", Profile("missing.csv"), {"missing.csv", "no such file"});
  // An event on a parameter a set-mode profile replaces would do nothing: refused.
  dir.File("set.csv", "t,value\n0,-0.1\n");
  auto set = Build(dir, "[[profile]]\nselect = [\"701\"]\nparam = \"P_star\"\nmode = \"set\"\n"
                        "file = \"set.csv\"\n[[event]]\nt = 1\nselect = [\"701\"]\nparam = "
                        "\"P_star\"\nscale = 2\n" +
                            Solver(2));
  test::ExpectError([&] { Simulate(*set, {}); },
                    {"scenario.toml:", "P_star of kron.load.constant_power at bus 701",
                     "mode = \"set\""});
}

}  // namespace
}  // namespace kron
