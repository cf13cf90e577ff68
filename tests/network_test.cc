// Network reader, topology (Boost.Graph) and matrices (Eigen) against hand-computed
// values on small examples.
#include "kron/engine/network.h"
#include "network/network_json.h"

#include <Eigen/SparseCore>
#include <unsupported/Eigen/SparseExtra>

#include "test_util.h"

namespace kron {
namespace {

// The bus-id index: the k-th id added is index k, a repeated id is refused with the index
// it has, and copies, moves and clears leave valid tables (the copy's slots hash through
// its own ids).
TEST(IdIndex, NumbersIdsInTheOrderTheyCome) {
  IdIndex index;
  EXPECT_EQ(index.Find("a"), IdIndex::npos);
  const std::vector<std::string> ids = {"a", "b", "a long bus id beyond a slot", std::string("n\0ul", 4),
                                        "", "799"};
  for (size_t k = 0; k < ids.size(); ++k) {
    const auto [at, added] = index.Insert(ids[k]);
    EXPECT_TRUE(added);
    EXPECT_EQ(at, k);
  }
  EXPECT_EQ(index.Insert("b"), std::make_pair(size_t(1), false));
  EXPECT_EQ(index.Insert("a long bus id beyond a slot"), std::make_pair(size_t(2), false));
  EXPECT_EQ(index.size(), ids.size());
  EXPECT_EQ(index.Find(std::string("n\0u", 3)), IdIndex::npos);
  EXPECT_EQ(index.Find("a long bus id beyond a slo"), IdIndex::npos);
  IdIndex copy = index;
  index.Insert("late");
  for (size_t k = 0; k < ids.size(); ++k) EXPECT_EQ(copy.Find(ids[k]), k);
  EXPECT_EQ(copy.Find("late"), IdIndex::npos);
  EXPECT_EQ(index.Find("late"), ids.size());
  IdIndex moved = std::move(copy);
  EXPECT_EQ(moved.Find("799"), 5u);
  EXPECT_EQ(copy.size(), 0u);  // NOLINT(bugprone-use-after-move): a moved-from index is empty
  EXPECT_EQ(copy.Find("799"), IdIndex::npos);
  moved.Clear();
  EXPECT_EQ(moved.Find("a"), IdIndex::npos);
  EXPECT_EQ(moved.Insert("z"), std::make_pair(size_t(0), true));
  // Many ids: the table grows and keeps every one.
  IdIndex many;
  for (size_t k = 0; k < 100000; ++k) ASSERT_TRUE(many.Insert(std::to_string(k * 7919)).second);
  for (size_t k = 0; k < 100000; k += 997) EXPECT_EQ(many.Find(std::to_string(k * 7919)), k);
  EXPECT_EQ(many.Find("7920"), IdIndex::npos);
}

// Ids that count up from the first (found from their number, with no table) behave as
// any others: other spellings of a number are other ids, a repeat is refused, and the
// first id out of sequence (a gap, a repeat, a name) leaves every id found, in copies too.
TEST(IdIndex, IdsCountingUpAreFoundByTheirNumber) {
  IdIndex index;
  for (size_t k = 0; k < 1000; ++k) ASSERT_EQ(index.Insert(std::to_string(5 + k)).first, k);
  EXPECT_EQ(index.Find("5"), 0u);
  EXPECT_EQ(index.Find("1004"), 999u);
  EXPECT_EQ(index.Find("1005"), IdIndex::npos);
  EXPECT_EQ(index.Find("4"), IdIndex::npos);
  EXPECT_EQ(index.Find("05"), IdIndex::npos);
  EXPECT_EQ(index.Find("+5"), IdIndex::npos);
  EXPECT_EQ(index.Find(""), IdIndex::npos);
  EXPECT_EQ(index.Find("7", 999), 2u);
  EXPECT_EQ(index.Id(2), "7");
  const IdIndex dense = index;
  EXPECT_EQ(index.Insert("6"), std::make_pair(size_t(1), false));  // a repeat ends the run
  EXPECT_EQ(index.Insert("bus x"), std::make_pair(size_t(1000), true));
  EXPECT_EQ(index.Insert("1005"), std::make_pair(size_t(1001), true));
  for (size_t k = 0; k < 1000; k += 37) EXPECT_EQ(index.Find(std::to_string(5 + k)), k);
  EXPECT_EQ(index.Find("bus x"), 1000u);
  EXPECT_EQ(index.Find("1005"), 1001u);
  EXPECT_EQ(index.Find("05"), IdIndex::npos);
  const IdIndex copy = index;
  EXPECT_EQ(copy.Find("bus x"), 1000u);
  EXPECT_EQ(copy.Find("500"), 495u);
  EXPECT_EQ(dense.Find("bus x"), IdIndex::npos);
  EXPECT_EQ(dense.Find("500"), 495u);
  // A gap: "0", "1", "3".
  IdIndex gap;
  for (const char* id : {"0", "1", "3"}) gap.Insert(id);
  EXPECT_EQ(gap.Find("3"), 2u);
  EXPECT_EQ(gap.Find("2"), IdIndex::npos);
  // A leading zero is a name, not a number.
  IdIndex named;
  for (const char* id : {"00", "01", "2"}) named.Insert(id);
  EXPECT_EQ(named.Find("2"), 2u);
  EXPECT_EQ(named.Find("0"), IdIndex::npos);
}

using test::ExpectError;
using test::TempDir;

std::string Net(const std::string& buses, const std::string& lines) {
  return "{\"format\": \"kron-network/1\", \"name\": \"t\", \"base_mva\": 1, \"base_kv\": 1,\n"
         "\"frequency_hz\": 60,\n\"buses\": [" +
         buses + "],\n\"lines\": [" + lines + "]}\n";
}

const char* kFourBuses =
    "{\"id\": \"1\", \"rating\": 1}, {\"id\": \"2\"}, {\"id\": \"3\", \"p_load\": 0.5, \"E\": "
    "1.05},"
    "{\"id\": \"4\", \"p_load\": 0.25, \"q_load\": 0.1}";
const char* kFourLines =
    "{\"from\": \"1\", \"to\": \"2\", \"x\": 0.1}, {\"from\": \"2\", \"to\": \"3\", \"x\": 0.2},"
    "{\"from\": \"2\", \"to\": \"4\", \"x\": 0.5, \"r\": 0.1}";

TEST(Network, ReadsBusesLinesAndTotals) {
  TempDir dir;
  const Network net = ReadNetwork(dir.File("n.json", Net(kFourBuses, kFourLines)));
  ASSERT_EQ(net.buses.size(), 4u);
  ASSERT_EQ(net.lines.size(), 3u);
  EXPECT_DOUBLE_EQ(net.TotalLoad(), 0.75);
  EXPECT_DOUBLE_EQ(net.TotalRating(), 1.0);
  EXPECT_EQ(net.LineName(2), "2–4");
  EXPECT_DOUBLE_EQ(net.lines[2].r, 0.1);
  double e = 0;
  ASSERT_TRUE(FindAttribute(net.buses[2], "E", &e));
  EXPECT_DOUBLE_EQ(e, 1.05);
}

TEST(Network, IncidenceAndLaplacianEqualHandComputedMatrices) {
  TempDir dir;
  const Network net = ReadNetwork(dir.File("n.json", Net(kFourBuses, kFourLines)));
  ExportIncidence(net, dir.Path("B.mtx"));
  ExportLaplacian(net, dir.Path("L.mtx"));
  Eigen::SparseMatrix<double> B, L;
  ASSERT_TRUE(Eigen::loadMarket(B, dir.Path("B.mtx")));
  ASSERT_TRUE(Eigen::loadMarket(L, dir.Path("L.mtx")));
  Eigen::MatrixXd B_expected(4, 3);
  B_expected << 1, 0, 0,  //
      -1, 1, 1,           //
      0, -1, 0,           //
      0, 0, -1;
  EXPECT_EQ(Eigen::MatrixXd(B), B_expected);
  // a_12 = 1/0.1 = 10, a_23 = 1.05/0.2 = 5.25 (E_3 = 1.05), a_24 = 1/0.5 = 2.
  Eigen::MatrixXd L_expected(4, 4);
  L_expected << 10, -10, 0, 0,  //
      -10, 17.25, -5.25, -2,    //
      0, -5.25, 5.25, 0,        //
      0, -2, 0, 2;
  EXPECT_LT((Eigen::MatrixXd(L) - L_expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Topology, RadialTreeHasOneIslandAndBfsParents) {
  TempDir dir;
  const Topology t = AnalyzeTopology(ReadNetwork(dir.File("n.json", Net(kFourBuses, kFourLines))));
  EXPECT_TRUE(t.radial);
  EXPECT_EQ(t.n_islands, 1u);
  EXPECT_EQ(t.n_cycles, 0u);
  EXPECT_EQ(t.parent_line[0], -1);
  EXPECT_EQ(t.parent_line[3], 2);
  EXPECT_EQ(t.max_depth, 2u);
  EXPECT_EQ(t.bfs_order.front(), 0u);
}

TEST(Topology, DetectsMeshedNetwork) {
  TempDir dir;
  const Topology t = AnalyzeTopology(ReadNetwork(dir.File(
      "n.json",
      Net("{\"id\": \"a\"}, {\"id\": \"b\"}, {\"id\": \"c\"}",
          "{\"from\": \"a\", \"to\": \"b\", \"x\": 1}, {\"from\": \"b\", \"to\": \"c\", \"x\": 1},"
          "{\"from\": \"c\", \"to\": \"a\", \"x\": 1}"))));
  EXPECT_FALSE(t.radial);
  EXPECT_EQ(t.n_cycles, 1u);
  EXPECT_EQ(t.n_islands, 1u);
}

TEST(Topology, DetectsDisconnectedNetwork) {
  TempDir dir;
  const Topology t = AnalyzeTopology(ReadNetwork(dir.File(
      "n.json",
      Net("{\"id\": \"a\"}, {\"id\": \"b\"}, {\"id\": \"c\"}, {\"id\": \"d\"}, {\"id\": \"e\"}",
          "{\"from\": \"a\", \"to\": \"b\", \"x\": 1}, {\"from\": \"c\", \"to\": \"d\", \"x\": 1},"
          "{\"from\": \"d\", \"to\": \"e\", \"x\": 1}"))));
  EXPECT_EQ(t.n_islands, 2u);
  EXPECT_EQ(t.island[0], t.island[1]);
  EXPECT_NE(t.island[0], t.island[2]);
  EXPECT_EQ(t.island_size[t.island[2]], 3u);
  EXPECT_TRUE(t.radial);  // a forest
}

TEST(NetworkErrors, SyntaxErrorNamesFileAndLine) {
  TempDir dir;
  const std::string p =
      dir.File("bad.json", "{\"format\": \"kron-network/1\",\n\"buses\": [\n{\"id\": \"1\",}\n]}");
  ExpectError([&] { ReadNetwork(p); }, {"bad.json:3:", "syntax error"});
}

TEST(NetworkErrors, NaNIsRefusedWithItsLine) {
  TempDir dir;
  const std::string p =
      dir.File("nan.json", Net("{\"id\": \"1\"},\n{\"id\": \"2\", \"p_load\": NaN}", ""));
  ExpectError([&] { ReadNetwork(p); }, {"nan.json:4:"});
}

TEST(NetworkErrors, UnknownBusInLine) {
  TempDir dir;
  const std::string p = dir.File("n.json", Net("{\"id\": \"1\"}, {\"id\": \"2\"}",
                                               "{\"from\": \"1\", \"to\": \"7\", \"x\": 1}"));
  ExpectError([&] { ReadNetwork(p); }, {"n.json", "lines[0]", "unknown bus '7'"});
}

TEST(NetworkErrors, DuplicateBusId) {
  TempDir dir;
  const std::string p =
      dir.File("n.json", Net("{\"id\": \"1\"}, {\"id\": \"2\"}, {\"id\": \"1\"}", ""));
  ExpectError([&] { ReadNetwork(p); }, {"n.json", "buses[2]", "duplicate bus id '1'"});
}

TEST(NetworkErrors, NonPositiveReactance) {
  TempDir dir;
  for (const char* x : {"0", "-0.1"}) {
    const std::string p =
        dir.File("n.json", Net("{\"id\": \"1\"}, {\"id\": \"2\"}",
                               std::string("{\"from\": \"1\", \"to\": \"2\", \"x\": ") + x + "}"));
    ExpectError([&] { ReadNetwork(p); }, {"n.json", "lines[0] (1–2)", "reactance x must be > 0"});
  }
}

TEST(NetworkErrors, NegativeRatingAndWrongFormat) {
  TempDir dir;
  ExpectError([&] { ReadNetwork(dir.File("a.json", Net("{\"id\": \"1\", \"rating\": -1}", ""))); },
              {"a.json", "bus '1'", "rating must be >= 0"});
  ExpectError(
      [&] {
        ReadNetwork(dir.File("b.json", "{\"format\": \"other\", \"buses\": [{\"id\": \"1\"}]}"));
      },
      {"b.json", "kron-network/1"});
  ExpectError([&] { ReadNetwork(dir.Path("missing.json")); }, {"missing.json", "cannot open"});
}

TEST(Network, WriterRoundTrips) {
  TempDir dir;
  const Network a = ReadNetwork(dir.File("n.json", Net(kFourBuses, kFourLines)));
  WriteNetwork(a, dir.Path("copy.json"));
  const Network b = ReadNetwork(dir.Path("copy.json"));
  ASSERT_EQ(b.buses.size(), a.buses.size());
  ASSERT_EQ(b.lines.size(), a.lines.size());
  for (size_t i = 0; i < a.buses.size(); ++i) {
    EXPECT_EQ(b.buses[i].id, a.buses[i].id);
    EXPECT_EQ(b.buses[i].p_load, a.buses[i].p_load);
    EXPECT_EQ(b.buses[i].extra, a.buses[i].extra);
  }
  for (size_t i = 0; i < a.lines.size(); ++i) EXPECT_EQ(b.lines[i].x, a.lines[i].x);
}

// "load_shapes" of kron-network/1: named multipliers at times "t" or every "interval"
// seconds, before the buses that name them; anything else refused naming the shape.
TEST(Network, LoadShapesAreReadAndCheckedByName) {
  TempDir dir;
  auto net = [&](const std::string& shapes, const std::string& bus_shape) {
    return dir.File("n.json", "{\"format\": \"kron-network/1\", \"load_shapes\": [" + shapes +
                                  "], \"buses\": [{\"id\": \"a\", \"p_load\": 1" + bus_shape +
                                  "}, {\"id\": \"b\"}], \"lines\": [{\"from\": \"a\", \"to\": \"b\", "
                                  "\"x\": 0.1}]}");
  };
  const Network n = ReadNetwork(
      net("{\"name\": \"day\", \"interval\": 3600, \"period\": 86400, \"mult\": [1, 2, 3]}",
          ", \"load_shape\": \"day\""));
  ASSERT_EQ(n.load_shapes.size(), 1u);
  EXPECT_EQ(n.load_shapes[0].t, (std::vector<double>{0, 3600, 7200}));
  EXPECT_EQ(n.buses[0].load_shape, 0);
  EXPECT_EQ(n.buses[1].load_shape, -1);
  auto refused = [&](const std::string& shapes, const std::string& bus_shape,
                     std::initializer_list<std::string> parts) {
    const std::string p = net(shapes, bus_shape);
    test::ExpectError([&] { ReadNetwork(p); }, parts);
  };
  refused("{\"name\": \"s\", \"t\": [0, 1], \"mult\": [1]}", "",
          {"load_shapes[0] ('s')", "'t' has 2 values, 'mult' 1"});
  refused("{\"name\": \"s\", \"t\": [0, 0], \"mult\": [1, 2]}", "",
          {"load_shapes[0] ('s')", "'t' must increase"});
  refused("{\"name\": \"s\", \"t\": [0, 5], \"mult\": [1, 2], \"period\": 2}", "",
          {"load_shapes[0] ('s')", "'period' must"});
  refused("{\"name\": \"s\", \"interval\": 1, \"mult\": [1]}, {\"name\": \"s\", \"interval\": 1, "
          "\"mult\": [1]}",
          "", {"load_shapes[1] ('s')", "duplicate load shape name 's'"});
  refused("{\"name\": \"s\", \"interval\": 1, \"mult\": [1]}", ", \"load_shape\": \"t\"",
          {"buses[0] (bus 'a')", "load_shape 't' is not among the load_shapes"});
}

}  // namespace
}  // namespace kron

// simdjson is the reader's fast path only: on edge cases of numbers, ids, escapes,
// duplicate keys, nesting, a BOM and trailing text it gives the reference parser's network
// bit for bit, or its refusal word for word (tests/fuzz/fuzz_network_json.cc does the
// same on the fuzzer's inputs).
TEST(NetworkJson, SimdjsonReadsWhatTheReferenceParserReads) {
  kron::test::TempDir dir;
  const std::string head = R"({"format": "kron-network/1", "buses": [)";
  const std::vector<std::string> bodies = {
      R"({"id": "a", "p_load": -0, "q_load": -0.0, "rating": 0}]})",
      R"({"id": "a", "p_load": 1e-400, "q_load": 4.9e-324, "rating": 1E400}]})",
      R"({"id": 18446744073709551616, "p_load": 1}]})",
      R"({"id": 123456789012345, "p_load": 99999999999999999999999}]})",
      R"({"id": "a", "id": "b", "p_load": 0.1, "p_load": 0.2}]})",
      R"({"id": "\u0061\u00e9", "x": {"deep": [1, [2, {"a": null}]]}}]})",
      R"({"id": "a"}]} x)",
      R"({"id": "a", "p_load": 0.30000000000000004441, "q_load": 2.2250738585072011e-308}]})",
      R"({"id": "a", "p_load": true}]})",
      R"({"id": "a", "E": 1.05}, {"id": "b"}], "lines": [{"from": "a", "to": "b", "x": 0.1, "z": 2}]})",
      // What simdjson's On-Demand iteration would pass unless every value is consumed (a
      // bus without its brace), and separators out of place.
      R"("id": "a", "p_load": 1}, {"id": "b"}]})",
      R"({"id": "a"} {"id": "b"}]})",
      R"({"id": "a",}]})",
      R"({"id": "a"},]})",
      R"({"id": "a", "p_load" 1}]})",
      // Mantissas of more than 20 digits, which Debian's simdjson misreads on that path.
      R"({"id": "a", "p_load": -0.5682469858603811676486, "rating": 1234567890123456789012e-21}]})",
      R"({"id": "b\"c", "p_load": 1}]})"};
  for (const std::string& body : bodies) {
    for (const std::string& text : {head + body, "\xEF\xBB\xBF" + head + body}) {
      const std::string path = dir.File("n.json", text);
      std::string fast, reference;
      for (bool ref : {false, true}) {
        std::string& out = ref ? reference : fast;
        try {
          const kron::Network n = kron::ReadNetworkJson(path, ref);
          for (const kron::Bus& b : n.buses) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "%s %a %a %a;", b.id.c_str(), b.p_load, b.q_load,
                          b.rating);
            out += buf;
            for (const auto& [k, v] : b.extra) out += k + "=" + std::to_string(v) + ";";
          }
          for (const kron::Line& l : n.lines)
            out += std::to_string(l.from) + "-" + std::to_string(l.to) + std::to_string(l.x) +
                   std::to_string(l.extra.size());
        } catch (const kron::Error& e) {
          out = std::string("refused: ") + e.what();
        }
      }
      EXPECT_EQ(fast, reference) << text;
    }
  }
}
