// DAPI, eq. (27), over a communication layer, against Theorem 4.3 and Corollary 4.5:
// with a connected graph among the participants V_IS the frequency is restored (ω = 0),
// the marginals p_i/D_i agree, and the participants inject P*_i − D_i ω_p with
// ω_p = Σ_V P*_i / Σ_{V_IS} D_i, the others P*_i. With V_IS = every inverter this is the
// primary-droop injection P*_i − D_i ω_sync.
#include <Eigen/Dense>
#include <cmath>

#include "kron/engine/generator.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::string DapiScenario(const TempDir& dir, const std::string& select, const std::string& graph,
                         double k, double w, const std::string& extra = "") {
  return test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                             test::DapiBlocks(select, graph, std::to_string(k), w) + extra);
}

// Σ_V P* and Σ_{V_IS} D.
std::pair<double, double> Sums(const Study& study, const std::vector<size_t>& participants) {
  double sum_p = 0, sum_d = 0, d = 0, p = 0;
  for (size_t b = 0; b < study.network().buses.size(); ++b)
    study.NodeParam(b, "P_star", &p), sum_p += p;
  for (size_t b : participants) study.NodeParam(b, "D", &d), sum_d += d;
  return {sum_p, sum_d};
}

std::vector<size_t> Buses(const Network& net, std::initializer_list<const char*> ids) {
  std::vector<size_t> out;
  for (const char* id : ids) out.push_back(net.BusIndex(id, "test"));
  return out;
}

void ExpectTheorem(const Study& study, const std::vector<size_t>& part,
                   const std::vector<double>& omega, const std::vector<double>& p_e, double tol) {
  const Network& net = study.network();
  const auto [sum_p, sum_d] = Sums(study, part);
  const double omega_p = sum_p / sum_d;
  std::vector<bool> in(net.buses.size(), false);
  for (size_t b : part) in[b] = true;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    double p = 0, d = 0;
    study.NodeParam(b, "P_star", &p);
    const double expected = in[b] && study.NodeParam(b, "D", &d) ? p - d * omega_p : p;
    EXPECT_LE(std::abs(omega[b]), tol) << net.buses[b].id;
    EXPECT_NEAR(p_e[b], expected, tol) << net.buses[b].id;
  }
}

TEST(Dapi, SteadyStateRestoresFrequencyAndKeepsPrimarySharing) {
  TempDir dir;
  auto study = test::BuildStudy(DapiScenario(dir, "\"sources\"", "ring", 1.0, 5.0));
  const SteadyState s = SolveSteadyState(*study);
  std::vector<size_t> all;
  for (size_t b = 0; b < study->network().buses.size(); ++b)
    if (study->network().buses[b].rating > 0) all.push_back(b);
  ExpectTheorem(*study, all, std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
  // The injections are the primary-droop ones: P_e,i / P̄_i equal (Theorem 3.3 kept).
  const Network& net = study->network();
  for (size_t b : all)
    EXPECT_NEAR(s.p_e[b] / net.buses[b].rating, net.TotalLoad() / net.TotalRating(), 1e-10);
}

TEST(Dapi, SimulatedFromAFlatStart) {
  TempDir dir;
  auto study = test::BuildStudy(
      DapiScenario(dir, "\"sources\"", "ring", 0.2, 5.0,
                   "[solver]\nt_end = 40\nrtol = 1e-10\natol = 1e-12\ninit = \"flat\"\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  std::vector<size_t> all;
  for (size_t b = 0; b < study->network().buses.size(); ++b)
    if (study->network().buses[b].rating > 0) all.push_back(b);
  ExpectTheorem(*study, all, r.omega, r.p_e, 1e-8);
}

TEST(Dapi, PartialParticipation) {
  TempDir dir;
  const std::string ids = "[\"DG799\", \"DG701\", \"DG730\", \"DG740\"]";
  for (const char* graph : {"ring", "path", "complete"}) {
    auto study = test::BuildStudy(DapiScenario(dir, ids, graph, 1.0, 2.0));
    const SteadyState s = SolveSteadyState(*study);
    ExpectTheorem(*study, Buses(study->network(), {"DG799", "DG701", "DG730", "DG740"}),
                  std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
  }
}

// λ2 of the generated graphs over the 16 inverters, against their closed forms:
// ring 2w(1 − cos 2π/N), path 2w(1 − cos π/N), complete N w.
TEST(Dapi, AlgebraicConnectivityOfGeneratedLayers) {
  TempDir dir;
  const double w = 2.5, n = 16;
  const std::pair<const char*, double> cases[] = {{"ring", 2 * w * (1 - std::cos(2 * M_PI / n))},
                                                  {"path", 2 * w * (1 - std::cos(M_PI / n))},
                                                  {"complete", n * w}};
  for (const auto& [graph, lambda2] : cases) {
    auto study = test::BuildStudy(DapiScenario(dir, "\"sources\"", graph, 1.0, w));
    const std::vector<LayerSummary> layers = study->Layers(true);
    ASSERT_EQ(layers.size(), 1u);
    EXPECT_EQ(layers[0].nodes, 16u);
    EXPECT_EQ(layers[0].components, 1u);
    EXPECT_NEAR(layers[0].algebraic_connectivity, lambda2, 1e-10) << graph;
  }
}

// Above 2000 nodes λ2 comes from Lanczos on the Laplacian's pseudo-inverse (Spectra):
// a ring and a path over the ~3000 inverters of a generated 10⁴-bus feeder, against
// 2w(1 − cos 2π/N) and 2w(1 − cos π/N) (λ2 ≈ 10⁻⁵: far below the other eigenvalues'
// spread, where a plain Lanczos on L would not resolve it).
TEST(Dapi, AlgebraicConnectivityOfLargeLayers) {
  TempDir dir;
  FeederSpec spec;
  spec.buses = 10000;
  spec.seed = 3;
  const Network net = GenerateFeeder(spec);
  WriteNetwork(net, dir.Path("feeder.json"));
  double n = 0;
  for (const Bus& b : net.buses) n += b.rating > 0;
  ASSERT_GT(n, 2000);
  const double w = 3.0;
  for (const auto& [graph, lambda2] : {std::pair{"ring", 2 * w * (1 - std::cos(2 * M_PI / n))},
                                       std::pair{"path", 2 * w * (1 - std::cos(M_PI / n))}}) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, dir.Path("feeder.json"), "rating / 3.7699111843", "0.6 * rating",
        std::string("[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"") + graph +
            "\"\nmodel = \"kron.link.consensus\"\nw = 3.0\n"
            "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = \"sources\"\n"
            "k = 1.0\nD = \"rating / 3.7699111843\"\n"));
    const LayerSummary l = study->Layers(true).at(0);
    EXPECT_EQ(double(l.nodes), n);
    EXPECT_NEAR(l.algebraic_connectivity / lambda2, 1.0, 1e-8) << graph << " " << l.note;
  }
}

std::string FileLayer(const TempDir& dir, const std::string& csv, const std::string& select) {
  dir.File("links.csv", csv);
  return test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[[layer]]\nname = \"comm\"\ngraph = \"file\"\nfile = \"links.csv\"\n"
      "model = \"kron.link.consensus\"\n"
      "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = " +
          select + "\nk = 1.0\nD = \"rating / 3.7699111843\"\n");
}

// A layer read from an edge list with a weight per link: a path DG799 –(1)– DG701 –(3)–
// DG730, whose Laplacian has λ2 = w1 + w2 − sqrt(w1² − w1 w2 + w2²) = 4 − √7; the three
// take part as in Corollary 4.5.
TEST(Dapi, LayerFromAnEdgeListWithWeights) {
  TempDir dir;
  auto study =
      test::BuildStudy(FileLayer(dir, "# a path\nfrom,to,w\nDG799,DG701,1\n\nDG701, DG730 ,3\n",
                                 "[\"DG799\", \"DG701\", \"DG730\"]"));
  const std::vector<LayerSummary> layers = study->Layers(true);
  ASSERT_EQ(layers.size(), 1u);
  EXPECT_EQ(layers[0].links, 2u);
  EXPECT_NEAR(layers[0].algebraic_connectivity, 4 - std::sqrt(7.0), 1e-12);
  const SteadyState s = SolveSteadyState(*study);
  ExpectTheorem(*study, Buses(study->network(), {"DG799", "DG701", "DG730"}),
                std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
}

TEST(Dapi, BadEdgeListsAreRefusedWithFileAndLine) {
  TempDir dir;
  const std::string three = "[\"DG799\", \"DG701\", \"DG730\"]";
  auto refuse = [&](const std::string& csv, std::initializer_list<std::string> parts) {
    test::ExpectError([&] { test::BuildStudy(FileLayer(dir, csv, three)); }, parts);
  };
  refuse("to,from\nDG799,DG701\n", {"links.csv:1", "header must start with \"from,to\""});
  refuse("from,to,w\nDG799,DG701,1\nDG701,DG999,1\n", {"links.csv:3", "unknown bus 'DG999'"});
  refuse("from,to,w\nDG799,DG701,x\n", {"links.csv:2", "w = 'x' is not a finite number"});
  refuse("from,to,w\nDG799,DG701\n", {"links.csv:2", "2 columns, the header has 3"});
  refuse("from,to\nDG799,DG701\nDG701,DG799\n", {"links.csv:3", "listed twice"});
  refuse("from,to,w\nDG799,DG701,-1\nDG701,DG730,1\n", {"link DG799–DG701", "parameter w = -1"});
  // Two links that leave the participants in two groups.
  test::ExpectError(
      [&] {
        test::BuildStudy(FileLayer(dir, "from,to\nDG799,DG701\nDG730,DG740\n",
                                   "[\"DG799\", \"DG701\", \"DG730\", \"DG740\"]"));
      },
      {"layer 'comm' is disconnected", "2 groups", "Theorem 4.3"});
  test::ExpectError([&] { test::BuildStudy(FileLayer(dir, "from,to\nDG799,DG701\n", three)); },
                    {"is disconnected"});  // DG730 has a controller and no link
}

// "nearest" on a line of buses 0–1–2–3–4–5, participants 0 … 4, two neighbours each:
// 0:{1,2} 1:{0,2} 2:{1,3} 3:{2,4} 4:{3,2}, so the links 01 02 12 23 34 24.
TEST(Dapi, NearestNeighboursAlongTheFeeder) {
  TempDir dir;
  std::string buses, lines;
  for (int i = 0; i < 6; ++i) {
    buses += std::string(i ? ", " : "") + "{\"id\": \"" + std::to_string(i) +
             "\", \"rating\": " + (i < 5 ? "0.2" : "0") + ", \"p_load\": " + (i < 5 ? "0" : "0.5") +
             "}";
    if (i)
      lines += std::string(i > 1 ? ", " : "") + "{\"from\": \"" + std::to_string(i - 1) +
               "\", \"to\": \"" + std::to_string(i) + "\", \"x\": 0.01}";
  }
  const std::string net = dir.File("line.json", "{\"format\": \"kron-network/1\", \"buses\": [" +
                                                    buses + "], \"lines\": [" + lines + "]}");
  auto study = test::BuildStudy(test::DroopScenario(
      dir, net, "rating / 3.7699111843", "0.6 * rating",
      "[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"nearest\"\nneighbours = 2\n"
      "model = \"kron.link.consensus\"\n"
      "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = \"sources\"\n"
      "k = 1.0\nD = \"rating / 3.7699111843\"\n"));
  const LayerSummary l = study->Layers(true).at(0);
  EXPECT_EQ(l.links, 6u);
  // And they are exactly those six: λ2 equals that of the graph written out by hand.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(5, 5);
  for (auto [a, b] : {std::pair{0, 1}, {0, 2}, {1, 2}, {2, 3}, {3, 4}, {2, 4}})
    L(a, a) += 1, L(b, b) += 1, L(a, b) -= 1, L(b, a) -= 1;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L);
  EXPECT_NEAR(l.algebraic_connectivity, eig.eigenvalues()(1), 1e-12);
}

// "tree": each inverter linked to the nearest inverter towards the substation: 15 links
// for 16 inverters, connected, and Theorem 4.3 holds over it.
TEST(Dapi, SpanningTreeAlongTheFeeder) {
  TempDir dir;
  auto study = test::BuildStudy(DapiScenario(dir, "\"sources\"", "tree", 1.0, 2.0));
  const LayerSummary l = study->Layers(true).at(0);
  EXPECT_EQ(l.nodes, 16u);
  EXPECT_EQ(l.links, 15u);
  EXPECT_EQ(l.components, 1u);
  const SteadyState s = SolveSteadyState(*study);
  std::vector<size_t> all;
  for (size_t b = 0; b < study->network().buses.size(); ++b)
    if (study->network().buses[b].rating > 0) all.push_back(b);
  ExpectTheorem(*study, all, std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
}

TEST(Dapi, LayerOfOneBusIsRefused) {
  TempDir dir;
  test::ExpectError([&] { test::BuildStudy(DapiScenario(dir, "[\"DG799\"]", "ring", 1.0, 1.0)); },
                    {"layer 'comm' has fewer than two buses"});
}

}  // namespace
}  // namespace kron
