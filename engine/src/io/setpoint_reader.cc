// Reads the "bus,P_set" CSV of kron dispatch --setpoint.
#include <cmath>
#include <fstream>

#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"

namespace kron {

std::vector<std::pair<size_t, double>> ReadSetpoint(const std::string& path, const Network& net) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the setpoint file");
  std::vector<std::pair<size_t, double>> out;
  std::string line;
  size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string at = path + ":" + std::to_string(number);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (out.empty() && line == "bus,P_set") continue;
    const size_t comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw Error(at + ": expected \"bus,P_set\", got \"" + line + "\"");
    const std::string id = line.substr(0, comma), value = line.substr(comma + 1);
    size_t used = 0;
    double p = NAN;
    try {
      p = std::stod(value, &used);
    } catch (const std::exception&) {
    }
    if (used != value.size() || !std::isfinite(p))
      throw Error(at + ": P_set \"" + value + "\" is not a finite number");
    out.emplace_back(net.BusIndex(id, at), p);
  }
  if (out.empty()) throw Error(path + ": no setpoint (expected lines \"bus,P_set\")");
  return out;
}

}  // namespace kron
