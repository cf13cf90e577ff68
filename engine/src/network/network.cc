// Network accessors and the kron-network/1 writer.
#include "kron/engine/network.h"

#include <cstdio>
#include <memory>

#include "kron/engine/error.h"

namespace kron {

size_t Network::BusIndex(const std::string& id, const std::string& context) const {
  const size_t i = bus_index.Find(id);
  if (i == IdIndex::npos) throw Error(context + ": unknown bus '" + id + "'");
  return i;
}

std::string Network::LineName(size_t line) const {
  return buses[lines[line].from].id + "–" + buses[lines[line].to].id;
}

double Network::TotalLoad() const {
  double s = 0;
  for (const Bus& b : buses) s += b.p_load;
  return s;
}

double Network::TotalRating() const {
  double s = 0;
  for (const Bus& b : buses) s += b.rating;
  return s;
}

namespace {
bool FindExtra(const Attributes& extra, const std::string& key, double* value) {
  for (const auto& [k, v] : extra) {
    if (k == key) {
      *value = v;
      return true;
    }
  }
  return false;
}
}  // namespace

bool FindAttribute(const Bus& bus, const std::string& key, double* value) {
  if (key == "p_load") return *value = bus.p_load, true;
  if (key == "q_load") return *value = bus.q_load, true;
  if (key == "rating") return *value = bus.rating, true;
  return FindExtra(bus.extra, key, value);
}

bool FindAttribute(const Line& line, const std::string& key, double* value) {
  if (key == "r") return *value = line.r, true;
  if (key == "x") return *value = line.x, true;
  return FindExtra(line.extra, key, value);
}

void WriteNetwork(const Network& net, const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw Error(path + ": cannot write network file");
  FILE* o = f.get();
  std::fprintf(o, "{\"format\": \"kron-network/1\", \"name\": \"%s\",\n", net.name.c_str());
  std::fprintf(o, " \"base_mva\": %.12g, \"base_kv\": %.12g, \"frequency_hz\": %.12g,\n",
               net.base_mva, net.base_kv, net.frequency_hz);
  if (!net.load_shapes.empty()) {
    std::fprintf(o, " \"load_shapes\": [\n");
    for (size_t i = 0; i < net.load_shapes.size(); ++i) {
      const LoadShape& s = net.load_shapes[i];
      std::fprintf(o, "  {\"name\": \"%s\", \"period\": %.12g,\n   \"t\": [", s.name.c_str(),
                   s.period);
      for (size_t k = 0; k < s.t.size(); ++k) std::fprintf(o, "%s%.12g", k ? ", " : "", s.t[k]);
      std::fprintf(o, "],\n   \"mult\": [");
      for (size_t k = 0; k < s.mult.size(); ++k)
        std::fprintf(o, "%s%.12g", k ? ", " : "", s.mult[k]);
      std::fprintf(o, "]}%s\n", i + 1 < net.load_shapes.size() ? "," : "");
    }
    std::fprintf(o, " ],\n");
  }
  std::fprintf(o, " \"buses\": [\n");
  for (size_t i = 0; i < net.buses.size(); ++i) {
    const Bus& b = net.buses[i];
    std::fprintf(o, "  {\"id\": \"%s\", \"p_load\": %.12g, \"q_load\": %.12g, \"rating\": %.12g",
                 b.id.c_str(), b.p_load, b.q_load, b.rating);
    if (b.load_shape >= 0)
      std::fprintf(o, ", \"load_shape\": \"%s\"", net.load_shapes[size_t(b.load_shape)].name.c_str());
    for (const auto& [k, v] : b.extra) std::fprintf(o, ", \"%s\": %.12g", k.c_str(), v);
    std::fprintf(o, "}%s\n", i + 1 < net.buses.size() ? "," : "");
  }
  std::fprintf(o, " ],\n \"lines\": [\n");
  for (size_t i = 0; i < net.lines.size(); ++i) {
    const Line& l = net.lines[i];
    std::fprintf(o, "  {\"from\": \"%s\", \"to\": \"%s\", \"r\": %.12g, \"x\": %.12g",
                 net.buses[l.from].id.c_str(), net.buses[l.to].id.c_str(), l.r, l.x);
    for (const auto& [k, v] : l.extra) std::fprintf(o, ", \"%s\": %.12g", k.c_str(), v);
    std::fprintf(o, "}%s\n", i + 1 < net.lines.size() ? "," : "");
  }
  std::fprintf(o, " ]}\n");
  if (std::ferror(o)) throw Error(path + ": write failed");
}

}  // namespace kron
