// The synthetic feeder generator: a tree of the requested size, deterministic, with
// sources and loads in the requested proportion and Γ below its target.
#include "kron/engine/generator.h"

#include "kron/engine/network.h"
#include "test_util.h"

namespace kron {
namespace {

TEST(Generator, RadialConnectedAndDeterministic) {
  FeederSpec spec;
  spec.buses = 5000;
  spec.seed = 7;
  const Network a = GenerateFeeder(spec), b = GenerateFeeder(spec);
  ASSERT_EQ(a.buses.size(), 5000u);
  EXPECT_EQ(a.lines.size(), 4999u);
  const Topology t = AnalyzeTopology(a);
  EXPECT_TRUE(t.radial);
  EXPECT_EQ(t.n_islands, 1u);
  EXPECT_GT(t.max_depth, 20u);  // laterals, not a star
  for (size_t i = 0; i < a.buses.size(); ++i) EXPECT_EQ(a.buses[i].p_load, b.buses[i].p_load);
  spec.seed = 8;
  EXPECT_NE(GenerateFeeder(spec).buses[10].p_load + GenerateFeeder(spec).buses[11].rating,
            a.buses[10].p_load + a.buses[11].rating);
}

TEST(Generator, SourcesShareAndRatingMargin) {
  FeederSpec spec;
  spec.buses = 20000;
  const Network net = GenerateFeeder(spec);
  size_t sources = 0;
  for (const Bus& b : net.buses) {
    sources += b.rating > 0;
    EXPECT_TRUE(b.rating == 0 || b.p_load == 0);
  }
  EXPECT_NEAR(double(sources) / net.buses.size(), 0.3, 0.02);
  EXPECT_NEAR(net.TotalRating() / net.TotalLoad(), 1.5, 1e-9);
}

TEST(Generator, RefusesTooFewBuses) {
  FeederSpec spec;
  spec.buses = 1;
  test::ExpectError([&] { GenerateFeeder(spec); }, {"at least 2"});
}

}  // namespace
}  // namespace kron
