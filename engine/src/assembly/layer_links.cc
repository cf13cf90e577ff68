#include "layer_links.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <set>
#include <sstream>

#include "../io/number.h"
#include "kron/engine/error.h"
#include "kron/engine/study.h"

namespace kron::assembly {
namespace {

Line Link(size_t a, size_t b) {
  Line l;
  l.from = a;
  l.to = b;
  return l;
}

std::vector<std::string> SplitCsv(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string cell; std::getline(in, cell, ',');) {
    const size_t a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return out;
}

std::vector<Line> ReadLinkFile(const LayerBlock& lb, const Network& net) {
  std::ifstream f(lb.file);
  if (!f) throw Error(lb.where + ": cannot read the link file " + lb.file);
  std::vector<Line> links;
  std::vector<std::string> header;
  std::set<std::pair<size_t, size_t>> seen;
  size_t line_no = 0;
  for (std::string text; std::getline(f, text);) {
    ++line_no;
    const std::string where = lb.file + ":" + std::to_string(line_no);
    if (text.find_first_not_of(" \t\r") == std::string::npos ||
        text[text.find_first_not_of(" \t")] == '#')
      continue;
    const std::vector<std::string> cells = SplitCsv(text);
    if (header.empty()) {
      header = cells;
      if (header.size() < 2 || header[0] != "from" || header[1] != "to")
        throw Error(where + ": the header must start with \"from,to\" (then link parameters)");
      continue;
    }
    if (cells.size() != header.size())
      throw Error(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                  std::to_string(header.size()));
    Line l = Link(net.BusIndex(cells[0], where), net.BusIndex(cells[1], where));
    if (l.from == l.to) throw Error(where + ": a link from bus " + cells[0] + " to itself");
    if (!seen.insert({std::min(l.from, l.to), std::max(l.from, l.to)}).second)
      throw Error(where + ": the link " + cells[0] + "–" + cells[1] + " is listed twice");
    for (size_t c = 2; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v))
        throw Error(where + ": " + header[c] + " = '" + cells[c] + "' is not a finite number");
      l.extra.emplace_back(header[c], v);
    }
    links.push_back(std::move(l));
  }
  if (links.empty()) throw Error(lb.file + ": no links");
  return links;
}

// Each participant to its k nearest others by number of lines (breadth-first, stopping
// once k are found at a completed distance).
std::vector<Line> Nearest(const std::vector<size_t>& part, size_t k, const Network& net,
                          const Topology& topo) {
  std::vector<std::vector<size_t>> adj(net.buses.size());
  for (const Line& l : net.lines) adj[l.from].push_back(l.to), adj[l.to].push_back(l.from);
  std::vector<uint8_t> is_part(net.buses.size(), 0);
  for (size_t b : part) is_part[b] = 1;
  std::vector<long> dist(net.buses.size(), -1);
  std::set<std::pair<size_t, size_t>> edges;
  for (size_t src : part) {
    std::vector<size_t> touched{src}, found;
    std::deque<size_t> queue{src};
    dist[src] = 0;
    long stop_at = -1;  // the distance at which k had been found
    while (!queue.empty()) {
      const size_t v = queue.front();
      queue.pop_front();
      if (stop_at >= 0 && dist[v] > stop_at) break;
      if (v != src && is_part[v]) {
        found.push_back(v);
        if (found.size() >= k && stop_at < 0) stop_at = dist[v];
      }
      for (size_t w : adj[v])
        if (dist[w] < 0) dist[w] = dist[v] + 1, touched.push_back(w), queue.push_back(w);
    }
    std::stable_sort(found.begin(), found.end(), [&](size_t a, size_t b) {
      return dist[a] != dist[b] ? dist[a] < dist[b] : topo.dfs_position[a] < topo.dfs_position[b];
    });
    for (size_t i = 0; i < std::min(k, found.size()); ++i)
      edges.insert({std::min(src, found[i]), std::max(src, found[i])});
    for (size_t v : touched) dist[v] = -1;
  }
  std::vector<Line> links;
  for (const auto& [a, b] : edges) links.push_back(Link(a, b));
  return links;
}

// Each participant to the nearest participant among its ancestors in the feeder's
// breadth-first tree; the ones without link to the first participant in DFS order.
std::vector<Line> FeederTree(const std::vector<size_t>& part, const Network& net,
                             const Topology& topo) {
  std::vector<uint8_t> is_part(net.buses.size(), 0);
  for (size_t b : part) is_part[b] = 1;
  // Nearest participant ancestor of every bus, in breadth-first order (parents first).
  std::vector<long> up(net.buses.size(), -1);
  for (size_t b : topo.bfs_order) {
    const long l = topo.parent_line[b];
    if (l < 0) continue;
    const size_t parent = net.lines[l].from == b ? net.lines[l].to : net.lines[l].from;
    up[b] = is_part[parent] ? long(parent) : up[parent];
  }
  const size_t root = part.front();  // part is in DFS order
  std::vector<Line> links;
  for (size_t b : part)
    if (b != root) links.push_back(Link(up[b] >= 0 ? size_t(up[b]) : root, b));
  return links;
}

}  // namespace

std::vector<Line> LayerLinks(const LayerBlock& lb, const Network& net, const Topology& topo) {
  if (lb.graph == "file") return ReadLinkFile(lb, net);
  std::vector<size_t> part = SelectBuses(net, lb.select, lb.where);
  const auto& dfs = topo.dfs_position;
  std::sort(part.begin(), part.end(), [&](size_t a, size_t b) { return dfs[a] < dfs[b]; });
  if (part.size() < 2 && lb.graph != "star")
    throw Error(lb.where + ": layer '" + lb.name + "' has fewer than two buses");
  std::vector<Line> links;
  if (lb.graph == "star") {
    const size_t hub = net.BusIndex(lb.hub, lb.where + ": hub");
    for (size_t b : part) {
      if (b == hub)
        throw Error(lb.where + ": the hub bus " + lb.hub +
                    " is also selected as a participant; place the hub on a bus of its own");
      links.push_back(Link(hub, b));
    }
  } else if (lb.graph == "complete") {
    for (size_t i = 0; i < part.size(); ++i)
      for (size_t j = i + 1; j < part.size(); ++j) links.push_back(Link(part[i], part[j]));
  } else if (lb.graph == "nearest") {
    links = Nearest(part, lb.neighbours, net, topo);
  } else if (lb.graph == "tree") {
    links = FeederTree(part, net, topo);
  } else {
    for (size_t i = 0; i + 1 < part.size(); ++i) links.push_back(Link(part[i], part[i + 1]));
    if (lb.graph == "ring" && part.size() > 2) links.push_back(Link(part.back(), part.front()));
  }
  return links;
}

}  // namespace kron::assembly
