// The rules every network obeys, whatever it was read from or built by.
#include <cmath>
#include <string>

#include "../io/number.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

void Finite(double v, const std::string& where, const std::string& key) {
  if (!std::isfinite(v)) throw Error(where + ": " + key + " = " + io::Num(v) + " is not finite");
}

void FiniteExtras(const Attributes& extra, const std::string& where) {
  for (const auto& [key, v] : extra) {
    if (key.empty()) throw Error(where + ": an attribute has an empty name");
    Finite(v, where, key);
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
  // A reader's index is kept when it is the index of these ids (checked by lookups,
  // cheaper than building it again); otherwise it is built here.
  const bool indexed = net.bus_index.size() == net.buses.size();
  if (!indexed) net.bus_index.Clear();
  for (size_t i = 0; i < net.buses.size(); ++i) {
    const Bus& b = net.buses[i];
    if (b.id.empty()) throw Error(src + ": bus " + std::to_string(i) + " has an empty id");
    const std::string where = src + ": bus '" + b.id + "'";
    const bool unique =
        indexed ? net.bus_index.Find(b.id) == i : net.bus_index.Insert(b.id).second;
    if (!unique) throw Error(src + ": duplicate bus id '" + b.id + "'");
    Finite(b.p_load, where, "p_load");
    Finite(b.q_load, where, "q_load");
    Finite(b.rating, where, "rating");
    if (b.rating < 0) throw Error(where + ": rating must be >= 0, got " + io::Num(b.rating));
    FiniteExtras(b.extra, where);
  }
  for (size_t i = 0; i < net.lines.size(); ++i) {
    const Line& l = net.lines[i];
    if (l.from >= net.buses.size() || l.to >= net.buses.size())
      throw Error(src + ": line " + std::to_string(i) + " names a bus index out of range (" +
                  std::to_string(net.buses.size()) + " buses)");
    const std::string where = src + ": line " + net.LineName(i);
    if (l.from == l.to)
      throw Error(where + ": connects bus '" + net.buses[l.from].id + "' to itself");
    Finite(l.x, where, "x");
    Finite(l.r, where, "r");
    if (!(l.x > 0)) throw Error(where + ": reactance x must be > 0, got " + io::Num(l.x));
    if (l.r < 0) throw Error(where + ": resistance r must be >= 0, got " + io::Num(l.r));
    FiniteExtras(l.extra, where);
  }
}

}  // namespace kron
