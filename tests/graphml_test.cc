// GraphML import with Boost.Graph's reader: the documented attributes land in the
// network, the IEEE 37 feeder written as GraphML gives the same steady state as its
// kron-network/1 file, and bad input is refused naming the file and the element.
#include <cmath>
#include <fstream>
#include <sstream>

#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::string Keys() {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n"
         "<key id=\"n\" for=\"graph\" attr.name=\"name\" attr.type=\"string\"/>\n"
         "<key id=\"mva\" for=\"graph\" attr.name=\"base_mva\" attr.type=\"double\"/>\n"
         "<key id=\"kv\" for=\"graph\" attr.name=\"base_kv\" attr.type=\"double\"/>\n"
         "<key id=\"p\" for=\"node\" attr.name=\"p_load\" attr.type=\"double\"/>\n"
         "<key id=\"q\" for=\"node\" attr.name=\"q_load\" attr.type=\"double\"/>\n"
         "<key id=\"g\" for=\"node\" attr.name=\"rating\" attr.type=\"double\"/>\n"
         "<key id=\"c\" for=\"node\" attr.name=\"color\" attr.type=\"string\"/>\n"
         "<key id=\"r\" for=\"edge\" attr.name=\"r\" attr.type=\"double\"/>\n"
         "<key id=\"x\" for=\"edge\" attr.name=\"x\" attr.type=\"double\"/>\n"
         "<graph id=\"G\" edgedefault=\"undirected\">\n";
}

std::string AsGraphml(const Network& net) {
  std::ostringstream s;
  s.precision(17);
  s << Keys() << "<data key=\"n\">" << net.name << "</data><data key=\"mva\">" << net.base_mva
    << "</data><data key=\"kv\">" << net.base_kv << "</data>\n";
  for (const Bus& b : net.buses)
    s << "<node id=\"" << b.id << "\"><data key=\"p\">" << b.p_load << "</data><data key=\"q\">"
      << b.q_load << "</data><data key=\"g\">" << b.rating << "</data></node>\n";
  for (const Line& l : net.lines)
    s << "<edge source=\"" << net.buses[l.from].id << "\" target=\"" << net.buses[l.to].id
      << "\"><data key=\"r\">" << l.r << "</data><data key=\"x\">" << l.x << "</data></edge>\n";
  s << "</graph>\n</graphml>\n";
  return s.str();
}

TEST(Graphml, AttributesAndIgnoredOnes) {
  TempDir dir;
  const std::string p = dir.File(
      "t.graphml", Keys() +
                       "<data key=\"n\">tiny</data><data key=\"mva\">2.5</data>\n"
                       "<node id=\"s\"><data key=\"g\">1.0</data></node>\n"
                       "<node id=\"a\"><data key=\"p\">0.3</data><data key=\"q\">0.1</data>"
                       "<data key=\"c\">red</data></node>\n"
                       "<edge source=\"s\" target=\"a\"><data key=\"r\">0.01</data><data "
                       "key=\"x\">0.05</data></edge>\n"
                       "</graph></graphml>\n");
  ImportReport report;
  const Network net = ReadAnyNetwork(p, &report);
  EXPECT_EQ(net.name, "tiny");
  EXPECT_EQ(net.base_mva, 2.5);
  ASSERT_EQ(net.buses.size(), 2u);
  EXPECT_EQ(net.buses[1].id, "a");
  EXPECT_EQ(net.buses[1].p_load, 0.3);
  EXPECT_EQ(net.buses[1].q_load, 0.1);
  EXPECT_EQ(net.buses[0].rating, 1.0);
  ASSERT_EQ(net.lines.size(), 1u);
  EXPECT_EQ(net.lines[0].r, 0.01);
  EXPECT_EQ(net.lines[0].x, 0.05);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("attribute 'color' is not read"), std::string::npos);
}

TEST(Graphml, Ieee37AsGraphmlGivesTheSameSteadyState) {
  TempDir dir;
  const Network json = ReadNetwork(test::Ieee37());
  std::ofstream(dir.Path("ieee37.graphml")) << AsGraphml(json);
  auto a = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  auto b = test::BuildStudy(test::DroopScenario(dir, dir.Path("ieee37.graphml")));
  const SteadyState sa = SolveSteadyState(*a), sb = SolveSteadyState(*b);
  EXPECT_EQ(sa.omega[0], sb.omega[0]);
  for (size_t i = 0; i < sa.theta.size(); ++i) EXPECT_NEAR(sa.theta[i], sb.theta[i], 1e-14);
}

TEST(Graphml, BadInputIsRefusedNamingTheElement) {
  TempDir dir;
  auto refuse = [&](const std::string& body, std::initializer_list<std::string> parts) {
    const std::string p = dir.File("bad.graphml", Keys() + body + "</graph></graphml>\n");
    test::ExpectError([&] { ReadAnyNetwork(p); }, parts);
  };
  const std::string nodes = "<node id=\"s\"/><node id=\"a\"><data key=\"p\">0.3</data></node>\n";
  refuse(nodes + "<edge source=\"s\" target=\"zz\"><data key=\"x\">0.1</data></edge>",
         {"bad.graphml", "edge s–zz names node 'zz', which no <node> declares"});
  refuse(nodes + "<edge source=\"s\" target=\"a\"/>", {"bad.graphml: edge s–a has no reactance x"});
  refuse(nodes + "<edge source=\"s\" target=\"a\"><data key=\"x\">-0.1</data></edge>",
         {"edge s–a: needs r >= 0 and x > 0"});
  refuse(nodes + "<node id=\"a\"/>", {"node a is declared twice"});
  refuse(nodes + "<edge source=\"s\" target=\"a\"><data key=\"x\">abc</data></edge>",
         {"bad.graphml", "not a GraphML network"});
  const std::string truncated = dir.File("cut.graphml", Keys() + nodes);
  test::ExpectError([&] { ReadAnyNetwork(truncated); }, {"cut.graphml", "not a GraphML network"});
}

}  // namespace
}  // namespace kron
