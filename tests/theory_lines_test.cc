// Lossy lines with one R/X ratio (eq. 5): under kron.line.uniform_rx the state is exactly
// the lossless one with a_ij = E_i E_j / |z_ij|, and the real injections at that state,
// computed here from the lossy line equations, rotate (P̃ = sin φ P − cos φ Q) to the
// lossless injections. A network whose ratios differ is refused.
#include <cmath>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr double kRatio = 0.8;  // r / x on every line

// The IEEE 37 network with r = 0.8 x everywhere (uniform), and its lossless twin with
// x' = |z|, r = 0.
std::pair<std::string, std::string> Networks(const TempDir& dir) {
  Network uniform = ReadNetwork(test::Ieee37()), lossless = uniform;
  for (size_t l = 0; l < uniform.lines.size(); ++l) {
    uniform.lines[l].r = kRatio * uniform.lines[l].x;
    lossless.lines[l].x = std::hypot(uniform.lines[l].r, uniform.lines[l].x);
    lossless.lines[l].r = 0;
  }
  WriteNetwork(uniform, dir.Path("uniform.json"));
  WriteNetwork(lossless, dir.Path("lossless.json"));
  return {dir.Path("uniform.json"), dir.Path("lossless.json")};
}

std::string WithLines(const TempDir& dir, const std::string& net, const std::string& model,
                      const std::string& extra = "") {
  return test::DroopScenario(dir, net, "rating / 3.7699111843", "0.6 * rating",
                             "[lines]\nmodel = \"" + model + "\"\n" + extra);
}

TEST(UniformRx, EqualsTheLosslessModelInRotatedCoordinates) {
  TempDir dir;
  const auto [uniform, lossless] = Networks(dir);
  auto a = test::BuildStudy(WithLines(dir, uniform, "kron.line.uniform_rx"));
  const SteadyState sa = SolveSteadyState(*a);
  auto b = test::BuildStudy(WithLines(dir, lossless, "kron.line.inductive"));
  const SteadyState sb = SolveSteadyState(*b);
  EXPECT_NEAR(sa.omega[0], sb.omega[0], 1e-12);
  for (size_t i = 0; i < sa.theta.size(); ++i) EXPECT_NEAR(sa.theta[i], sb.theta[i], 1e-10);

  // The real injections at that state, from the lossy line equations (E = 1):
  //   P_ij = (cos φ − cos(θ_ij + φ)) / |z|,  Q_ij = (sin φ − sin(θ_ij + φ)) / |z|.
  const Network& net = a->network();
  const double phi = std::atan(kRatio);
  std::vector<double> P(net.buses.size(), 0.0), Q(net.buses.size(), 0.0);
  for (const Line& l : net.lines) {
    const double z = std::hypot(l.r, l.x);
    for (int end = 0; end < 2; ++end) {
      const size_t i = end ? l.to : l.from, j = end ? l.from : l.to;
      const double t = sa.theta[i] - sa.theta[j];
      P[i] += (std::cos(phi) - std::cos(t + phi)) / z;
      Q[i] += (std::sin(phi) - std::sin(t + phi)) / z;
    }
  }
  double losses = 0;
  for (size_t i = 0; i < P.size(); ++i) {
    EXPECT_NEAR(std::sin(phi) * P[i] - std::cos(phi) * Q[i], sb.p_e[i], 1e-10) << net.buses[i].id;
    losses += P[i];
  }
  EXPECT_GT(losses, 1e-3);  // the lines are lossy: Σ P_i is what they dissipate
}

TEST(UniformRx, SimulatedLoadStepMatchesTheLosslessTwin) {
  TempDir dir;
  const auto [uniform, lossless] = Networks(dir);
  const std::string run =
      "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
      "[solver]\nt_end = 3\nrtol = 1e-10\natol = 1e-12\n";
  auto a = test::BuildStudy(WithLines(dir, uniform, "kron.line.uniform_rx", run));
  const SimulationResult ra = Simulate(*a);
  auto b = test::BuildStudy(WithLines(dir, lossless, "kron.line.inductive", run));
  const SimulationResult rb = Simulate(*b);
  ASSERT_TRUE(ra.ok && rb.ok);
  for (size_t i = 0; i < ra.theta.size(); ++i) {
    EXPECT_NEAR(ra.theta[i], rb.theta[i], 1e-8);
    EXPECT_NEAR(ra.p_e[i], rb.p_e[i], 1e-8);
  }
}

TEST(UniformRx, NonUniformRatiosAreRefused) {
  TempDir dir;
  test::ExpectError(
      [&] { test::BuildStudy(WithLines(dir, test::Ieee37(), "kron.line.uniform_rx")); },
      {"ieee37.json: line", "kron.line.uniform_rx", "R/X ratio is not uniform",
       "ranges over [0.000000, 1.259"});
}

}  // namespace
}  // namespace kron
