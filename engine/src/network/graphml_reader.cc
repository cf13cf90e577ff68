// GraphML to kron-network/1 with Boost.Graph's read_graphml. Attribute names (declared
// with <key ... attr.name="..." attr.type="double|string">, see docs/formats.md):
//   graph  name, base_mva, base_kv, frequency_hz
//   node   p_load, q_load, rating, E         (the node id is the bus id)
//   edge   r, x
// Other attributes are ignored and reported. Boost's reader does not expose the node ids,
// so they are read from the same file with Boost.PropertyTree, in document order (the
// order in which read_graphml creates the vertices).
#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphml.hpp>
#include <boost/property_map/dynamic_property_map.hpp>
#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>

#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

struct VertexData {
  std::string id;
  double p_load = 0, q_load = 0, rating = 0, E = std::nan("");
};
struct EdgeData {
  double r = 0, x = std::nan("");
};
struct GraphData {
  std::string name;
  double base_mva = 1, base_kv = 1, frequency_hz = 60;
};
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, VertexData,
                                    EdgeData, GraphData>;

// Boost's XML reader recurses once per nested element: a file nested deeper than any
// GraphML needs is refused before it runs (GraphML itself is 4 levels deep, data
// included). Comments, CDATA, declarations and quoted attribute values are skipped.
constexpr int kMaxXmlDepth = 64;

void CheckXmlDepth(const std::string& path, std::istream& in) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.clear();
  in.seekg(0);
  int depth = 0, line = 1;
  auto skip_to = [&](size_t& i, const char* end) {
    const size_t at = text.find(end, i);
    for (size_t k = i; k < std::min(at, text.size()); ++k) line += text[k] == '\n';
    i = at == std::string::npos ? text.size() : at + std::strlen(end) - 1;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') ++line;
    if (text[i] != '<') continue;
    if (text.compare(i, 4, "<!--") == 0) {
      skip_to(i, "-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      skip_to(i, "]]>");
    } else if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
      skip_to(i, ">");
    } else if (text.compare(i, 2, "</") == 0) {
      --depth;
      skip_to(i, ">");
    } else {
      // An opening tag: to its '>' outside quotes; "/>" closes it at once.
      char quote = 0;
      size_t k = i + 1;
      for (; k < text.size() && (quote || text[k] != '>'); ++k) {
        if (text[k] == '\n') ++line;
        if (quote ? text[k] == quote : (text[k] == '"' || text[k] == '\''))
          quote = quote ? 0 : text[k];
      }
      if (k >= text.size() || text[k - 1] != '/') ++depth;
      if (depth > kMaxXmlDepth)
        throw Error(path + ":" + std::to_string(line) + ": elements nested deeper than " +
                    std::to_string(kMaxXmlDepth) + " levels (GraphML needs 4)");
      i = k;
    }
  }
}

}  // namespace

Network ReadGraphml(const std::string& path, ImportReport* report) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the file");
  CheckXmlDepth(path, in);
  Graph g;
  std::set<std::string> ignored;
  boost::dynamic_properties dp([&](const std::string& name, const boost::any&, const boost::any&) {
    ignored.insert(name);
    return boost::shared_ptr<boost::dynamic_property_map>();
  });
  dp.property("p_load", boost::get(&VertexData::p_load, g));
  dp.property("q_load", boost::get(&VertexData::q_load, g));
  dp.property("rating", boost::get(&VertexData::rating, g));
  dp.property("E", boost::get(&VertexData::E, g));
  dp.property("r", boost::get(&EdgeData::r, g));
  dp.property("x", boost::get(&EdgeData::x, g));
  boost::ref_property_map<Graph*, std::string> name(g[boost::graph_bundle].name);
  boost::ref_property_map<Graph*, double> mva(g[boost::graph_bundle].base_mva);
  boost::ref_property_map<Graph*, double> kv(g[boost::graph_bundle].base_kv);
  boost::ref_property_map<Graph*, double> hz(g[boost::graph_bundle].frequency_hz);
  dp.property("name", name);
  dp.property("base_mva", mva);
  dp.property("base_kv", kv);
  dp.property("frequency_hz", hz);
  try {
    boost::read_graphml(in, g, dp);
  } catch (const std::exception& e) {
    throw Error(path + ": not a GraphML network: " + e.what());
  }

  // Node ids in document order, and the ends every edge names.
  std::vector<std::string> ids;
  std::vector<std::pair<std::string, std::string>> ends;
  try {
    boost::property_tree::ptree doc;
    std::ifstream again(path);
    boost::property_tree::read_xml(again, doc);
    for (const auto& [tag, graph] : doc.get_child("graphml")) {
      if (tag != "graph") continue;
      for (const auto& [kind, element] : graph) {
        if (kind == "node") ids.push_back(element.get<std::string>("<xmlattr>.id"));
        if (kind == "edge")
          ends.emplace_back(element.get<std::string>("<xmlattr>.source"),
                            element.get<std::string>("<xmlattr>.target"));
      }
    }
  } catch (const std::exception& e) {
    throw Error(path + ": not a GraphML network: " + e.what());
  }
  std::set<std::string> declared;
  for (const std::string& id : ids)
    if (!declared.insert(id).second) throw Error(path + ": node " + id + " is declared twice");
  for (const auto& [a, b] : ends)
    for (const std::string& end : {a, b})
      if (!declared.count(end))
        throw Error(path + ": edge " + a + "–" + b + " names node '" + end +
                    "', which no <node> declares");
  if (ids.size() != boost::num_vertices(g))
    throw Error(path + ": " + std::to_string(ids.size()) +
                " nodes declared, but the reader built " + std::to_string(boost::num_vertices(g)));
  for (size_t v = 0; v < ids.size(); ++v) g[v].id = ids[v];

  Network net;
  net.name = g[boost::graph_bundle].name.empty() ? path : g[boost::graph_bundle].name;
  net.source = path;
  net.base_mva = g[boost::graph_bundle].base_mva;
  net.base_kv = g[boost::graph_bundle].base_kv;
  net.frequency_hz = g[boost::graph_bundle].frequency_hz;
  if (!(net.base_mva > 0) || !(net.base_kv > 0))
    throw Error(path + ": base_mva and base_kv must be > 0");
  for (auto v : boost::make_iterator_range(boost::vertices(g))) {
    const VertexData& d = g[v];
    Bus b;
    b.id = d.id;
    b.p_load = d.p_load;
    b.q_load = d.q_load;
    b.rating = d.rating;
    const std::string where = path + ": node " + b.id;
    if (!std::isfinite(b.p_load) || !std::isfinite(b.q_load) || !(b.rating >= 0))
      throw Error(where + ": p_load and q_load must be finite and rating >= 0");
    if (!std::isnan(d.E)) {
      if (!(d.E > 0)) throw Error(where + ": E must be > 0");
      b.extra.emplace_back("E", d.E);
    }
    if (!net.bus_index.Insert(b.id).second)
      throw Error(where + " is declared twice");
    net.buses.push_back(std::move(b));
  }
  for (auto e : boost::make_iterator_range(boost::edges(g))) {
    Line l;
    l.from = boost::source(e, g);
    l.to = boost::target(e, g);
    l.r = g[e].r;
    l.x = g[e].x;
    const std::string where = path + ": edge " + net.buses[l.from].id + "–" + net.buses[l.to].id;
    if (std::isnan(l.x)) throw Error(where + " has no reactance x");
    if (!(l.x > 0) || !(l.r >= 0)) throw Error(where + ": needs r >= 0 and x > 0");
    net.lines.push_back(std::move(l));
  }
  for (const std::string& a : ignored)
    if (report)
      report->warnings.push_back(path + ": attribute '" + a + "' is not read by kron (ignored)");
  return net;
}

}  // namespace kron
