// OpenDSS import: the IEEE 37 feeder (the upstream file with its Redirect chain) reduces
// to the balanced positive-sequence network of networks/ieee37/derived/ (the CSVs of the
// shared data, written with 8 decimals for r, x, b and 4 for the per-phase kW, so equal to
// half their last digit); units convert; malformed input is refused with file and line.
#include <cctype>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <sstream>

#include "kron/engine/steady_state.h"
#include "network/line_constants.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const std::string kIeee37Dss =
    std::string(KRON_TEST_SOURCE_DIR) + "/networks/opendss/IEEETestCases/37Bus/ieee37.dss";
const std::string kDerived = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/derived/";

std::vector<std::map<std::string, std::string>> Csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  auto next = [&] {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  next();
  std::vector<std::string> head;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) head.push_back(c);
  std::vector<std::map<std::string, std::string>> rows;
  while (next()) {
    if (line.empty()) continue;
    std::stringstream r(line);
    std::map<std::string, std::string> row;
    size_t i = 0;
    for (std::string c; std::getline(r, c, ',');) row[head[i++]] = c;
    rows.push_back(row);
  }
  return rows;
}

// The steady state with droop inverters (P* = −p_load, D = total_load / d) on the
// `count` most loaded buses of `network`, constant-power loads elsewhere.
SteadyState DroopAtMostLoaded(const std::string& network, int count, const std::string& d) {
  TempDir dir;
  auto study = test::BuildStudy(dir.File(
      "s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + network +
                    "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = {most_loaded = " +
                    std::to_string(count) + "}\nD = \"total_load / " + d +
                    "\"\nP_star = \"-p_load\"\n[[node]]\nmodel = \"kron.load.constant_power\"\n"
                    "select = \"rest\"\nP_star = \"-p_load\"\n"));
  return SolveSteadyState(*study);
}

// Σ kW of the "New Load" lines of some files, read directly.
double LoadKw(const std::string& folder, std::initializer_list<const char*> files) {
  double kw = 0;
  for (const char* file : files) {
    std::ifstream in(folder + file);
    for (std::string line; std::getline(in, line);) {
      const size_t at = Lower(line).find("kw=");
      if (Lower(line).rfind("new load", 0) == 0 && at != std::string::npos)
        kw += std::stod(line.substr(at + 3));
    }
  }
  return kw;
}

TEST(OpenDss, Ieee37ReducesToTheDerivedPositiveSequenceData) {
  ImportReport report;
  const Network net = ReadAnyNetwork(kIeee37Dss, &report);
  EXPECT_EQ(net.buses.size(), 37u);
  EXPECT_EQ(net.lines.size(), 36u);
  EXPECT_TRUE(AnalyzeTopology(net).radial);
  EXPECT_EQ(net.base_kv, 4.8);
  EXPECT_EQ(net.base_mva, 1.0);
  std::map<std::pair<std::string, std::string>, const Line*> by_ends;
  for (const Line& l : net.lines) {
    by_ends[{net.buses[l.from].id, net.buses[l.to].id}] = &l;
    by_ends[{net.buses[l.to].id, net.buses[l.from].id}] = &l;
  }
  const auto rows = Csv(kDerived + "ieee37_positive_sequence_pu.csv");
  ASSERT_EQ(rows.size(), 36u);
  for (const auto& row : rows) {
    const Line* l = by_ends[{row.at("from"), row.at("to")}];
    ASSERT_NE(l, nullptr) << row.at("from") << "–" << row.at("to");
    double b = 0;
    FindAttribute(*l, "b", &b);
    EXPECT_NEAR(l->r, std::stod(row.at("r_pu")), 5e-9) << row.at("from") << "–" << row.at("to");
    EXPECT_NEAR(l->x, std::stod(row.at("x_pu")), 5e-9) << row.at("from") << "–" << row.at("to");
    EXPECT_NEAR(b, std::stod(row.at("b_pu")), 5e-9) << row.at("from") << "–" << row.at("to");
  }
  // Loads: the CSV holds per-phase averages in kW; p_load is three-phase pu on 1 MVA.
  std::map<std::string, std::pair<double, double>> loads;
  for (const auto& row : Csv(kDerived + "ieee37_loads.csv"))
    loads[row.at("bus")] = {std::stod(row.at("p_kw")), std::stod(row.at("q_kvar"))};
  for (const Bus& b : net.buses) {
    const auto [p, q] = loads.count(b.id) ? loads[b.id] : std::pair{0.0, 0.0};
    EXPECT_NEAR(b.p_load, 3 * p / 1000, 1.5e-7) << b.id;
    EXPECT_NEAR(b.q_load, 3 * q / 1000, 1.5e-7) << b.id;
  }
  EXPECT_NEAR(net.TotalLoad(), 2.457, 1e-12);
  // It says what it did: source transformer out, regulator ideal, XFM1 kept, reduction.
  std::string all;
  for (const std::string& s : report.notes) all += s + "\n";
  for (const std::string& s : report.warnings) all += s + "\n";
  for (const char* part :
       {"transformer.subxf is upstream", "799r merged into 799", "xfm1 kept as a branch 709–775",
        "balanced positive-sequence equivalent"})
    EXPECT_NE(all.find(part), std::string::npos) << part;
}

// The project's networks/ieee37/ieee37.json holds the same feeder (plus its DG buses).
TEST(OpenDss, ProjectFeederEqualsTheImport) {
  const Network dss = ReadOpenDss(kIeee37Dss);
  const Network json = ReadNetwork(test::Ieee37());
  for (const Line& l : dss.lines) {
    bool found = false;
    for (const Line& m : json.lines) {
      const bool same = (json.buses[m.from].id == dss.buses[l.from].id &&
                         json.buses[m.to].id == dss.buses[l.to].id) ||
                        (json.buses[m.to].id == dss.buses[l.from].id &&
                         json.buses[m.from].id == dss.buses[l.to].id);
      if (!same) continue;
      found = true;
      EXPECT_NEAR(m.r, l.r, 5e-9);
      EXPECT_NEAR(m.x, l.x, 5e-9);
    }
    EXPECT_TRUE(found) << dss.LineName(&l - dss.lines.data());
  }
}

// IEEE 123: the upstream graph's 132 buses less the 4 regulator dummies (150r, 9r, 25r,
// 160r) merged by the ideal regulators and the 8 buses behind switches (149, 152, 135,
// 160, 197, 61s, 300_OPEN, 94_OPEN); 3490 kW + j1920 kvar; and a droop steady state with
// inverters on its ten most loaded buses.
TEST(OpenDss, Ieee123ImportsAndSolves) {
  const std::string dss = std::string(KRON_TEST_SOURCE_DIR) +
                          "/networks/opendss/IEEETestCases/123Bus/IEEE123Master.dss";
  const Network net = ReadAnyNetwork(dss);
  EXPECT_EQ(net.buses.size(), 120u);
  EXPECT_EQ(net.lines.size(), 119u);
  EXPECT_TRUE(AnalyzeTopology(net).radial);
  EXPECT_NEAR(net.TotalLoad(), 3.490, 1e-12);
  double q = 0;
  for (const Bus& b : net.buses) q += b.q_load;
  EXPECT_NEAR(q, 1.920, 1e-12);
  const SteadyState s = DroopAtMostLoaded(dss, 10, "0.1");
  EXPECT_LT(s.feasibility.gamma, 1.0);
  EXPECT_NEAR(s.omega[0], -3.49 / (10 * 3.49 / 0.1), 1e-12);  // ω_sync = Σ P* / Σ D
}

// European LV test feeder: 906 buses and 905 lines behind the 11/0.416 kV transformer
// (left out, upstream of the feeder), 55 loads of 1 kW at pf 0.95, 50 Hz, lines in m
// against line codes in Ω/km.
TEST(OpenDss, EuropeanLvFeeder) {
  const std::string dss =
      std::string(KRON_TEST_SOURCE_DIR) + "/networks/opendss/IEEETestCases/LVTestCase/Master.dss";
  const Network net = ReadAnyNetwork(dss);
  EXPECT_EQ(net.buses.size(), 906u);
  EXPECT_EQ(net.lines.size(), 905u);
  EXPECT_TRUE(AnalyzeTopology(net).radial);
  EXPECT_EQ(net.frequency_hz, 50.0);
  EXPECT_EQ(net.base_kv, 0.416);
  EXPECT_NEAR(net.TotalLoad(), 0.055, 1e-15);
  double q = 0;
  for (const Bus& b : net.buses) q += b.q_load;
  EXPECT_NEAR(q, 0.055 * std::tan(std::acos(0.95)), 1e-15);
  // LINE1 (1–2): line code 4c_70, R1 = 0.446 Ω/km, X1 = 0.071 Ω/km, 1.098 m.
  const Line& l = net.lines[0];
  EXPECT_EQ(net.LineName(0), "1–2");
  EXPECT_NEAR(l.r, 0.446 * 1.098e-3 / (0.416 * 0.416), 1e-15);
  EXPECT_NEAR(l.x, 0.071 * 1.098e-3 / (0.416 * 0.416), 1e-15);
  // And a droop steady state with inverters at the ten most loaded buses.
  const SteadyState s = DroopAtMostLoaded(dss, 10, "0.1");
  EXPECT_LT(s.feasibility.gamma, 1.0);
  EXPECT_LT(s.residual_norm, 1e-9);
  // Its load shapes: LOADk has Yearly=Shape_k, 1440 samples a minute apart from
  // Daily_1min_100profiles/load_profile_k.txt (load_profile_1.txt starts 0.036, 0.036).
  ASSERT_EQ(net.load_shapes.size(), 55u);
  size_t shaped = 0;
  for (const Bus& b : net.buses) shaped += b.load_shape >= 0;
  EXPECT_EQ(shaped, 55u);
  const LoadShape& first = net.load_shapes[0];
  EXPECT_EQ(first.name, "shape_1");
  ASSERT_EQ(first.t.size(), 1440u);
  EXPECT_EQ(first.t[0], 60.0);  // OpenDSS: sample k (from 1) at k · interval
  EXPECT_EQ(first.t[1], 120.0);
  EXPECT_EQ(first.period, 86400.0);
  EXPECT_EQ(first.mult[0], 0.036);
  EXPECT_EQ(net.buses[net.BusIndex("34", "test")].load_shape, 0);  // LOAD1 at bus 34
  // Written as kron-network/1 and read back, the same shapes.
  TempDir dir;
  WriteNetwork(net, dir.Path("lv.json"));
  const Network back = ReadNetwork(dir.Path("lv.json"));
  ASSERT_EQ(back.load_shapes.size(), 55u);
  for (size_t k = 0; k < 55; ++k) {
    EXPECT_EQ(back.load_shapes[k].name, net.load_shapes[k].name);
    EXPECT_EQ(back.load_shapes[k].t, net.load_shapes[k].t);
    EXPECT_EQ(back.load_shapes[k].mult, net.load_shapes[k].mult);
    EXPECT_EQ(back.load_shapes[k].period, net.load_shapes[k].period);
  }
  for (size_t b = 0; b < net.buses.size(); ++b)
    EXPECT_EQ(back.buses[b].load_shape, net.buses[b].load_shape);
}

// IEEE 8500-node: the reactor and substation transformer upstream, 4 regulator banks
// ideal, 38 closed switches merged and 5 disabled ties left out, split-phase service
// transformers to their secondaries, per-phase runs joined, 2 branches under 1e-6 pu
// contracted: a radial 4830-bus network
// carrying the 1177 loads of Loads.dss (their kW summed here from the file, 1177 loaded
// buses), which
// solves a droop steady state.
TEST(OpenDss, Ieee8500ImportsAndSolves) {
  const std::string folder =
      std::string(KRON_TEST_SOURCE_DIR) + "/networks/opendss/IEEETestCases/8500-Node/";
  ImportReport report;
  const Network net = ReadAnyNetwork(folder + "Master.dss", &report);
  EXPECT_EQ(net.buses.size(), 4830u);
  EXPECT_EQ(net.lines.size(), 4829u);
  const Topology t = AnalyzeTopology(net);
  EXPECT_TRUE(t.radial);
  EXPECT_EQ(t.n_islands, 1u);
  EXPECT_NEAR(net.TotalLoad(), LoadKw(folder, {"Loads.dss"}) / 1000, 1e-9);
  size_t loaded = 0;
  for (const Bus& b : net.buses) loaded += b.p_load != 0;
  EXPECT_EQ(loaded, 1177u);
  const SteadyState s = DroopAtMostLoaded(folder + "Master.dss", 40, "0.4");
  EXPECT_LT(s.feasibility.gamma, 1.0);
  EXPECT_LT(s.residual_norm, 1e-9);
}

// The modified Carson equations against Kersting's Example 4.1 (Distribution System
// Modeling and Analysis): 336,400 26/7 ACSR phases (GMR 0.0244 ft, 0.306 Ω/mile) at
// (0, 29), (2.5, 29), (7, 29) ft, a 4/0 6/1 ACSR neutral (GMR 0.00814 ft, 0.592 Ω/mile)
// at (4, 25) ft; his Z_abc in Ω/mile, to its 4 decimals.
TEST(OpenDss, CarsonEquationsReproduceKerstingsExample) {
  constexpr double ft = 0.3048, mile = 1609.344;
  std::vector<Conductor> c(4);
  const double xs[4] = {0, 2.5, 7, 4}, hs[4] = {29, 29, 29, 25};
  for (int i = 0; i < 4; ++i) {
    c[i].x_m = xs[i] * ft;
    c[i].h_m = hs[i] * ft;
    c[i].gmr_m = (i < 3 ? 0.0244 : 0.00814) * ft;
    c[i].r_ohm_per_m = (i < 3 ? 0.306 : 0.592) / mile;
  }
  const std::vector<std::complex<double>> z = PhaseImpedance(c, 3, 60, 100);
  const std::complex<double> kersting[9] = {{0.4576, 1.0780}, {0.1560, 0.5017}, {0.1535, 0.3849},
                                            {0.1560, 0.5017}, {0.4666, 1.0482}, {0.1580, 0.4236},
                                            {0.1535, 0.3849}, {0.1580, 0.4236}, {0.4615, 1.0651}};
  for (int k = 0; k < 9; ++k) {
    EXPECT_NEAR(z[k].real() * mile, kersting[k].real(), 1e-4) << k;
    EXPECT_NEAR(z[k].imag() * mile, kersting[k].imag(), 1e-4) << k;
  }
}

// EPRI ckt5: geometry lines through Carson's equations, the substation transformer with
// RPN-valued %r upstream, banks of single-phase service transformers combined: the
// upstream graph's 2998 buses less the source side (2), the 67 switches and 62 busbar
// or connector branches under 1e-6 pu merged, radial, with the loads of its two load
// files, and a droop steady state.
TEST(OpenDss, EpriCkt5ImportsAndSolves) {
  const std::string folder =
      std::string(KRON_TEST_SOURCE_DIR) + "/networks/opendss/EPRITestCircuits/ckt5/";
  ImportReport report;
  const Network net = ReadAnyNetwork(folder + "Master_ckt5.dss", &report);
  const Topology t = AnalyzeTopology(net);
  EXPECT_EQ(net.buses.size(), 2998u - 2 - 67 - 62);
  EXPECT_TRUE(t.radial);
  EXPECT_EQ(t.n_islands, 1u);
  EXPECT_EQ(net.base_kv, 12.47);
  bool carson = false;
  for (const std::string& n : report.notes)
    carson |= n.find("modified Carson equations") != std::string::npos;
  EXPECT_TRUE(carson);
  EXPECT_NEAR(net.TotalLoad(), LoadKw(folder, {"Loads_ckt5.dss", "XFR_Loads_ckt5.dss"}) / 1000,
              1e-9);
  const SteadyState s = DroopAtMostLoaded(folder + "Master_ckt5.dss", 40, "0.4");
  EXPECT_LT(s.feasibility.gamma, 1.0);
  EXPECT_LT(s.residual_norm, 1e-9);
}

std::string Circuit(const std::string& body) {
  return "Clear\nNew Circuit.t basekv=12.47 bus1=src\n"
         "New Transformer.sub Phases=3 Windings=2 Xhl=6\n"
         "~ wdg=1 bus=src kv=115 kva=5000 %r=0.5\n~ wdg=2 bus=head kv=4.16 kva=5000 %r=0.5\n"
         "New Linecode.c nphases=3 units=kft\n"
         "~ rmatrix=[0.3 | 0.1 0.3 | 0.1 0.1 0.3] xmatrix=[0.6 | 0.2 0.6 | 0.2 0.2 0.6]\n" +
         body;
}

TEST(OpenDss, LengthUnitsAreConverted) {
  TempDir dir;
  const std::string p = dir.File(
      "u.dss", Circuit("New Line.a Bus1=head.1.2.3 Bus2=a LineCode=c Length=1000 units=ft\n"
                       "New Line.b Bus1=a Bus2=b LineCode=c Length=0.3048 units=km\n"
                       "New Line.m Bus1=b Bus2=m LineCode=c Length=1 units=mi\n"
                       "New Line.s Bus1=m Bus2=s Phases=3 r1=0.2 x1=0.4 c1=0 Length=2\n"
                       "New Load.l Bus1=s.1 kW=30 kvar=10\nNew Load.l2 Bus1=s.2 kW=30 pf=0.9\n"));
  const Network net = ReadOpenDss(p);
  const double zbase = 4.16 * 4.16, z1r = 0.3 - 0.1, z1x = 0.6 - 0.2;  // Ω/kft
  ASSERT_EQ(net.lines.size(), 4u);
  EXPECT_NEAR(net.lines[0].r, z1r * 1.0 / zbase, 1e-15);   // 1000 ft = 1 kft
  EXPECT_NEAR(net.lines[1].r, z1r * 1.0 / zbase, 1e-15);   // 0.3048 km = 1 kft
  EXPECT_NEAR(net.lines[2].x, z1x * 5.28 / zbase, 1e-14);  // 1 mi = 5.28 kft
  EXPECT_NEAR(net.lines[3].r, 0.2 * 2 / zbase, 1e-15);     // inline r1, no units
  const Bus& s = net.buses[net.BusIndex("s", "test")];
  EXPECT_NEAR(s.p_load, 0.060, 1e-15);
  EXPECT_NEAR(s.q_load, 0.010 + 0.030 * std::tan(std::acos(0.9)), 1e-15);
}

// Below a transformer inside the feeder, lines are per-unitized on that level's kV:
// 4.16 kV at the head, 0.48 kV behind a 4.16/0.48 kV transformer.
TEST(OpenDss, VoltageLevelsFollowTheTransformers) {
  TempDir dir;
  const std::string p = dir.File(
      "v.dss",
      Circuit("New Line.mv Bus1=head Bus2=t LineCode=c Length=1\n"
              "New Transformer.x Phases=3 Windings=2 Xhl=2\n"
              "~ wdg=1 bus=t kv=4.16 kva=500 %r=0.5\n~ wdg=2 bus=lv kv=0.48 kva=500 %r=0.5\n"
              "New Line.lv Bus1=lv Bus2=end Phases=3 r1=0.01 x1=0.02 c1=0 Length=1\n"));
  const Network net = ReadOpenDss(p);
  ASSERT_EQ(net.lines.size(), 3u);  // the lines in file order, then the transformer
  EXPECT_NEAR(net.lines[0].r, 0.2 / (4.16 * 4.16), 1e-15);
  EXPECT_NEAR(net.lines[1].r, 0.01 / (0.48 * 0.48), 1e-15);
  EXPECT_NEAR(net.lines[2].x, 0.02 * (1.0 / 0.5), 1e-15);  // 2 % on 500 kVA, 1 MVA base
  EXPECT_NEAR(net.lines[2].r, 0.01 * (1.0 / 0.5), 1e-15);
  double kv = 0;
  EXPECT_TRUE(FindAttribute(net.lines[1], "base_kv", &kv));
  EXPECT_NEAR(kv, 0.48, 1e-15);
}

// A LoadShape from csvfile=: "hour, mult" lines with interval = 0, or one value per line
// (sample k at k · interval, k from 1, as OpenDSS places them).
TEST(OpenDss, LoadShapesFromCsvFiles) {
  TempDir dir;
  dir.File("pts.csv", "0, 0.5\n6, 1.0\n18, 0.8\n");
  dir.File("vals.csv", "0.2\n0.4\n0.6\n");
  const Network net = ReadOpenDss(dir.File(
      "s.dss", Circuit("New Loadshape.a interval=0 csvfile=pts.csv\n"
                       "New Loadshape.b npts=3 minterval=30 csvfile=vals.csv\n"
                       "New Load.l1 Bus1=head kW=1 daily=a\nNew Load.l2 Bus1=a kW=2 yearly=b\n")));
  ASSERT_EQ(net.load_shapes.size(), 2u);
  EXPECT_EQ(net.load_shapes[0].t, (std::vector<double>{0, 6 * 3600, 18 * 3600}));
  EXPECT_EQ(net.load_shapes[0].mult, (std::vector<double>{0.5, 1.0, 0.8}));
  EXPECT_EQ(net.load_shapes[0].period, 18 * 3600.0);  // repeating after its last hour
  EXPECT_EQ(net.load_shapes[1].t, (std::vector<double>{1800, 3600, 5400}));
  EXPECT_EQ(net.load_shapes[1].period, 5400.0);
}

TEST(OpenDss, MalformedInputIsRefusedWithFileAndLine) {
  TempDir dir;
  auto refuse = [&](const std::string& body, std::initializer_list<std::string> parts) {
    const std::string p = dir.File("bad.dss", Circuit(body));
    test::ExpectError([&] { ReadOpenDss(p); }, parts);
  };
  refuse("New Line.a Bus1=head Bus2=a LineCode=nope Length=1\n",
         {"bad.dss:8", "line.a names linecode nope, which is not defined"});
  refuse("New Widget.w Bus1=head\n",
         {"bad.dss:8", "unknown or unsupported OpenDSS element widget.w"});
  refuse("New Line.a Bus1=head Bus2=a LineCode=c Length=1 units=furlong\n",
         {"bad.dss:8", "unknown length unit 'furlong'"});
  refuse("Redirect missing.dss\n", {"bad.dss:8", "Redirect to a missing file", "missing.dss"});
  refuse("Frobnicate now\n", {"bad.dss:8", "unknown OpenDSS command 'Frobnicate'"});
  refuse("New Load.l Bus1=head kW=abc\n", {"bad.dss:8", "load.l: kw = 'abc' is not a number"});
  refuse(
      "New Linecode.d nphases=3 rmatrix=[0.3 | 0.1 0.3]\nNew Line.a Bus1=head Bus2=a LineCode=d\n",
      {"bad.dss:8", "rmatrix has 2 rows for 3 phases"});
  // Numbers are whole tokens, finite, and refused naming the file, the line and the token.
  refuse("New Load.l Bus1=head kW=0.0899x\n", {"bad.dss:8", "kw = '0.0899x' is not a number"});
  refuse("New Load.l Bus1=head kW=1e999\n", {"bad.dss:8", "kw = '1e999' is not a number"});
  refuse("New Linecode.d nphases=1 rmatrix=[abc]\nNew Line.a Bus1=head.1 Bus2=a.1 LineCode=d\n",
         {"bad.dss:8", "rmatrix entry 'abc' is not a number"});
  refuse("New Linecode.d nphases=1 rmatrix=[1e999]\nNew Line.a Bus1=head.1 Bus2=a.1 LineCode=d\n",
         {"bad.dss:8", "rmatrix entry '1e999' is not a number"});
  refuse("New Line.a Bus1=head.99999999999 Bus2=a LineCode=c Length=1\n",
         {"bad.dss:8", "node '99999999999' is not a node number"});
  // Load shapes: the one a load names must exist, its samples be numbers, as many as npts.
  refuse("New Load.l Bus1=head kW=1 daily=nope\n",
         {"bad.dss:8", "load.l: daily = nope names no LoadShape defined before"});
  refuse("New Loadshape.s npts=3 interval=1 mult=(1 2)\nNew Load.l Bus1=head kW=1 yearly=s\n",
         {"bad.dss:8", "loadshape.s: npts = 3", "mult has 2 values"});
  refuse("New Loadshape.s npts=2 interval=1 mult=(1 x)\nNew Load.l Bus1=head kW=1 daily=s\n",
         {"bad.dss:8", "loadshape.s: mult", "'x' is not a number"});
  refuse("New Loadshape.s npts=2 mult=(file=nowhere.txt)\nNew Load.l Bus1=head kW=1 daily=s\n",
         {"bad.dss:8", "cannot open", "nowhere.txt", "no such file"});
  refuse("New Loadshape.s npts=2 interval=0 mult=(1 2)\nNew Load.l Bus1=head kW=1 daily=s\n",
         {"bad.dss:8", "interval = 0 needs hour="});
  dir.File("pts.csv", "0, 1.0\n1.5, abc\n");
  refuse("New Loadshape.s interval=0 csvfile=pts.csv\nNew Load.l Bus1=head kW=1 daily=s\n",
         {"pts.csv:2", "'abc' is not a number"});
  for (const char* f : {"abc", "1e999", "-60"})
    test::ExpectError(
        [&] {
          ReadOpenDss(
              dir.File("f.dss", "Set DefaultBaseFrequency=" + std::string(f) + "\n" + Circuit("")));
        },
        {"f.dss:1", "DefaultBaseFrequency = '" + std::string(f) + "' is not a frequency"});
}

}  // namespace
}  // namespace kron
