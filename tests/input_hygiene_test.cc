// One standard for every reader (docs/formats.md, "Refusals"): the network rules hold
// whatever format a network came from, and numbers are whole and finite.
#include "io/expression.h"
#include "kron/engine/network.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

const std::string kMatpowerHead =
    "function mpc = bad\nmpc.version = '2';\nmpc.baseMVA = 10;\nmpc.bus = [\n"
    "1 3 0 0 0 0 1 1 0 12.66 1 1 1;\n2 1 100 60 0 0 1 1 0 12.66 1 1.1 0.9;\n];\n"
    "mpc.gen = [\n1 0 0 10 -10 1 100 1 10 0;\n];\n";

std::string Graphml(const std::string& body) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n"
         "<key id=\"x\" for=\"edge\" attr.name=\"x\" attr.type=\"double\"/>\n"
         "<graph id=\"G\" edgedefault=\"undirected\">\n" +
         body + "</graph></graphml>\n";
}

TEST(InputHygiene, SelfLoopsAreRefusedInEveryFormat) {
  TempDir dir;
  test::ExpectError(
      [&] {
        ReadAnyNetwork(dir.File(
            "loop.m", kMatpowerHead + "mpc.branch = [\n1 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n"
                                      "2 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n];\n"));
      },
      {"loop.m", "line 2–2", "connects bus '2' to itself"});
  test::ExpectError(
      [&] {
        ReadAnyNetwork(dir.File(
            "loop.graphml",
            Graphml("<node id=\"a\"/><node id=\"b\"/>\n"
                    "<edge source=\"a\" target=\"b\"><data key=\"x\">0.1</data></edge>\n"
                    "<edge source=\"b\" target=\"b\"><data key=\"x\">0.1</data></edge>\n")));
      },
      {"loop.graphml", "line b–b", "connects bus 'b' to itself"});
}

TEST(InputHygiene, EmptyNetworksAreRefusedInEveryFormat) {
  TempDir dir;
  test::ExpectError([&] { ReadAnyNetwork(dir.File("empty.graphml", Graphml(""))); },
                    {"empty.graphml", "network has no buses"});
  test::ExpectError(
      [&] { ReadAnyNetwork(dir.File("only.dss", "Clear\nNew Circuit.t basekv=12.47 bus1=src\n")); },
      {"only.dss", "network has no buses"});
}

TEST(InputHygiene, NumbersAreWholeAndFinite) {
  TempDir dir;
  test::ExpectError(
      [&] {
        ReadAnyNetwork(dir.File(
            "inf.m",
            kMatpowerHead + "mpc.branch = [\n1 2 0.09 1e999 0 0 0 0 0 0 1 -360 360;\n];\n"));
      },
      {"inf.m", "not a finite number", "1e999"});
  const auto none = [](const std::string&, double*) { return false; };
  test::ExpectError([&] { io::Expression("1e999", "s.toml:3").Evaluate(none); },
                    {"s.toml:3", "'1e999' is not a finite number"});
  test::ExpectError([&] { io::Expression("2 * 0.5x", "s.toml:4").Evaluate(none); }, {"s.toml:4"});
  EXPECT_DOUBLE_EQ(io::Expression("2 * .25 + 1e-1", "s.toml:5").Evaluate(none), 0.6);
}

// Inputs nested or chained deeper than any real file are refused with a message; each of
// these crashed kron with a stack overflow before.
TEST(InputHygiene, DeepNestingIsRefusedNotACrash) {
  TempDir dir;
  const auto none = [](const std::string&, double*) { return false; };
  const std::string parens = std::string(100000, '(') + "1" + std::string(100000, ')');
  const std::string signs = std::string(100000, '-') + "1";
  std::string terms = "1";
  for (int k = 0; k < 1000000; ++k) terms += "+1";
  for (const std::string& rule : {parens, signs, terms})
    test::ExpectError([&] { io::Expression(rule, "s.toml:9").Evaluate(none); },
                      {"s.toml:9", "nested or chained deeper than 1000 levels"});
  for (const std::string& value : {parens, signs})
    test::ExpectError(
        [&] {
          std::string head = kMatpowerHead;
          head.replace(head.find("mpc.baseMVA = 10"), 16, "mpc.baseMVA = " + value);
          ReadAnyNetwork(dir.File(
              "deep.m", head + "mpc.branch = [\n1 2 0.09 0.05 0 0 0 0 0 0 1 -360 360;\n];\n"));
        },
        {"deep.m:3", "nested deeper than 1000 levels"});
  std::string xml;
  for (int k = 0; k < 100000; ++k) xml += "<data key=\"x\">";
  for (int k = 0; k < 100000; ++k) xml += "</data>";
  test::ExpectError([&] { ReadAnyNetwork(dir.File("deep.graphml", Graphml(xml))); },
                    {"deep.graphml:", "elements nested deeper than 64 levels"});
  // A Redirect that comes back: to itself, or through another file.
  test::ExpectError(
      [&] {
        ReadAnyNetwork(dir.File("self.dss",
                                "Clear\nNew Circuit.t basekv=12.47 bus1=src\n"
                                "Redirect self.dss\n"));
      },
      {"self.dss:3", "which is already being read: a cycle"});
  dir.File("b.dss", "Redirect a.dss\n");
  test::ExpectError([&] { ReadAnyNetwork(dir.File("a.dss", "Redirect b.dss\n")); },
                    {"b.dss:1", "a cycle", "a.dss:1"});
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// Found by tests/fuzz/fuzz_network_dss: phases = 3333…3 (3e42) was cast to size_t
// (undefined behaviour, then an n × n matrix). A count is a whole number from 1 to 64.
TEST(InputHygiene, OpenDssCountsAreBounded) {
  test::TempDir dir;
  const std::string head =
      "Clear\nNew Circuit.t basekv=4.8 bus1=src\n"
      "New Line.l1 Bus1=src Bus2=a r1=0.1 x1=0.3 length=1 units=km phases=";
  for (const char* bad : {"3333333333333333333333333333333333333333333", "0", "2.5", "65"})
    test::ExpectError([&] { ReadAnyNetwork(dir.File("p.dss", head + bad + "\n")); },
                      {"p.dss:3", "line.l1: phases = '" + std::string(bad) + "'",
                       "is not a count (a whole number from 1 to 64)"});
  EXPECT_EQ(ReadAnyNetwork(dir.File("ok.dss", head + "3\n")).lines.size(), 1u);
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// Found by tests/fuzz/fuzz_network_json: a numeric bus id 666…6 (6.7e66) was cast to long.
TEST(InputHygiene, NumericBusIdsAreWholeAndExact) {
  test::TempDir dir;
  auto net = [&](const std::string& id) {
    return dir.File("n.json",
                    "{\"format\": \"kron-network/1\", \"name\": \"n\", \"base_mva\": 1, "
                    "\"base_kv\": 4.8, \"buses\": [{\"id\": " +
                        id + "}, {\"id\": \"b\"}], \"lines\": [{\"from\": " + id +
                        ", \"to\": \"b\", \"r\": 0.01, \"x\": 0.1}]}");
  };
  for (const char* bad :
       {"6666666666666666666666666666666666666666666666666666666666666666666", "1.5", "1e15"})
    test::ExpectError([&] { ReadAnyNetwork(net(bad)); },
                      {"n.json", "'id'",
                       "is not a bus id (a string, or a whole number of at "
                       "most 15 digits)"});
  EXPECT_EQ(ReadAnyNetwork(net("701")).buses[0].id, "701");
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// Found by tests/fuzz/fuzz_network_dss: a Redirect to a name the system refuses (longer
// than NAME_MAX) threw std::filesystem's own exception past the reader.
TEST(InputHygiene, OpenDssRedirectToAnImpossibleName) {
  test::TempDir dir;
  test::ExpectError(
      [&] {
        ReadAnyNetwork(dir.File("r.dss", "Clear\nNew Circuit.t basekv=4.8 bus1=src\nRedirect " +
                                             std::string(5000, 'x') + ".dss\n"));
      },
      {"r.dss:3", "Redirect to a missing file", "File name too long"});
}

}  // namespace
}  // namespace kron
