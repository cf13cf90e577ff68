// The rules every network obeys, whatever it was read from or built by.
#include <cmath>
#include <string>

#include "../io/number.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

// `where()` names the element: built only for a message, as these run once per bus and
// line.
template <class Where>
void Finite(double v, const Where& where, const char* key) {
  if (!std::isfinite(v)) throw Error(where() + ": " + key + " = " + io::Num(v) + " is not finite");
}

template <class Where>
void FiniteExtras(const Attributes& extra, const Where& where) {
  for (const auto& [key, v] : extra) {
    if (key.empty()) throw Error(where() + ": an attribute has an empty name");
    Finite(v, where, key.c_str());
  }
}

}  // namespace

void CheckNetwork(Network& net) {
  const std::string src = net.source.empty() ? "network" : net.source;
  if (net.buses.empty()) throw Error(src + ": network has no buses");
  for (const auto& [key, v] : {std::pair<const char*, double>{"base_mva", net.base_mva},
                               {"base_kv", net.base_kv},
                               {"frequency_hz", net.frequency_hz}})
    if (!(v > 0) || !std::isfinite(v))
      throw Error(src + ": " + key + " must be a finite number > 0, got " + io::Num(v));
  // A reader's index is kept when it is the index of these ids, bus k's id its k-th
  // (one pass over both in order: each found at its own index first, or from its number);
  // otherwise it is built here.
  bool indexed = net.bus_index.size() == net.buses.size();
  for (size_t i = 0; indexed && i < net.buses.size(); ++i)
    indexed = net.bus_index.Find(net.buses[i].id, i) == i;
  if (!indexed) {
    net.bus_index.Clear();
    net.bus_index.Reserve(net.buses.size());
  }
  for (size_t i = 0; i < net.buses.size(); ++i) {
    const Bus& b = net.buses[i];
    if (b.id.empty()) throw Error(src + ": bus " + std::to_string(i) + " has an empty id");
    if (!indexed && !net.bus_index.Insert(b.id).second)
      throw Error(src + ": duplicate bus id '" + b.id + "'");
    auto where = [&] { return src + ": bus '" + b.id + "'"; };
    Finite(b.p_load, where, "p_load");
    Finite(b.q_load, where, "q_load");
    Finite(b.rating, where, "rating");
    if (b.rating < 0) throw Error(where() + ": rating must be >= 0, got " + io::Num(b.rating));
    FiniteExtras(b.extra, where);
  }
  for (size_t i = 0; i < net.lines.size(); ++i) {
    const Line& l = net.lines[i];
    if (l.from >= net.buses.size() || l.to >= net.buses.size())
      throw Error(src + ": line " + std::to_string(i) + " names a bus index out of range (" +
                  std::to_string(net.buses.size()) + " buses)");
    auto where = [&] { return src + ": line " + net.LineName(i); };
    if (l.from == l.to)
      throw Error(where() + ": connects bus '" + net.buses[l.from].id + "' to itself");
    Finite(l.x, where, "x");
    Finite(l.r, where, "r");
    if (!(l.x > 0)) throw Error(where() + ": reactance x must be > 0, got " + io::Num(l.x));
    if (l.r < 0) throw Error(where() + ": resistance r must be >= 0, got " + io::Num(l.r));
    FiniteExtras(l.extra, where);
  }
}

}  // namespace kron
