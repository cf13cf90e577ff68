// MATPOWER case format v2 (.m) to kron-network/1: the case file is run by the MATLAB
// subset of matlab_subset.h, so the unit conversions many distribution cases end with
// (ohms to per unit, kW to MW, kVA at a power factor) are applied as written.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "kron/engine/error.h"
#include "kron/engine/network.h"
#include "lowercase.h"
#include "matlab_subset.h"

namespace kron {
namespace {

std::string Id(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

// Whether any comment of the file speaks of ohms.
bool CommentsMentionOhms(const std::string& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const size_t c = line.find('%');
    if (c != std::string::npos && Lower(line.substr(c)).find("ohm") != std::string::npos)
      return true;
  }
  return false;
}

}  // namespace

Network ReadMatpower(const std::string& path, ImportReport* report) {
  std::vector<std::string>* warnings = report ? &report->warnings : nullptr;
  const matlab::Script mpc = matlab::Run(path);
  auto field = [&](const char* name, size_t min_cols) -> const matlab::Matrix& {
    auto it = mpc.fields.find(name);
    if (it == mpc.fields.end()) throw Error(path + ": no mpc." + name + " (not a MATPOWER case)");
    if (it->second.cols < min_cols)
      throw Error(path + ": mpc." + name + " has " + std::to_string(it->second.cols) +
                  " columns, the format needs at least " + std::to_string(min_cols));
    return it->second;
  };
  auto version = mpc.strings.find("version");
  if (version == mpc.strings.end() || version->second != "2")
    throw Error(path + ": only MATPOWER case format version '2' is read (mpc.version = '2')");
  const matlab::Matrix& base = field("baseMVA", 1);
  const matlab::Matrix& bus = field("bus", 13);
  const matlab::Matrix& branch = field("branch", 11);
  if (!base.scalar() || !(base.v[0] > 0)) throw Error(path + ": mpc.baseMVA must be a number > 0");
  const double mva = base.v[0];

  Network net;
  net.name = mpc.function_name.empty() ? path : mpc.function_name;
  net.source = path;
  net.base_mva = mva;
  net.base_kv = bus.rows ? bus.at(0, 9) : 1.0;
  net.frequency_hz = 60.0;
  size_t shunts = 0;
  for (size_t i = 0; i < bus.rows; ++i) {
    Bus b;
    b.id = Id(bus.at(i, 0));
    b.p_load = bus.at(i, 2) / mva;
    b.q_load = bus.at(i, 3) / mva;
    shunts += bus.at(i, 4) != 0 || bus.at(i, 5) != 0;
    if (!net.bus_index.Insert(b.id).second)
      throw Error(path + ": mpc.bus row " + std::to_string(i + 1) + ": bus " + b.id +
                  " is listed twice");
    net.buses.push_back(std::move(b));
  }
  auto bus_of = [&](double id, const std::string& where) {
    const size_t i = net.bus_index.Find(Id(id));
    if (i == IdIndex::npos)
      throw Error(path + ": " + where + " names bus " + Id(id) + ", which mpc.bus does not have");
    return i;
  };
  // Generators in service mark their bus as a source, rated at Pmax.
  if (auto it = mpc.fields.find("gen"); it != mpc.fields.end() && it->second.cols >= 10) {
    const matlab::Matrix& gen = it->second;
    for (size_t g = 0; g < gen.rows; ++g) {
      if (gen.at(g, 7) <= 0) continue;
      Bus& b = net.buses[bus_of(gen.at(g, 0), "mpc.gen row " + std::to_string(g + 1))];
      b.rating += std::max(0.0, gen.at(g, 8)) / mva;
    }
  }
  size_t open = 0, taps = 0, charging = 0;
  bool converted = false;
  for (const auto& st : mpc.statements) converted |= st.second.find("mpc.branch") == 0;
  for (size_t k = 0; k < branch.rows; ++k) {
    const std::string where = "mpc.branch row " + std::to_string(k + 1);
    if (branch.at(k, 10) <= 0) {
      ++open;
      continue;
    }
    Line l;
    l.from = bus_of(branch.at(k, 0), where);
    l.to = bus_of(branch.at(k, 1), where);
    l.r = branch.at(k, 2);
    l.x = branch.at(k, 3);
    if (!(l.x > 0) || !(l.r >= 0))
      throw Error(path + ": " + where + " (" + net.buses[l.from].id + "–" + net.buses[l.to].id +
                  "): kron needs r ≥ 0 and x > 0, got r = " + Id(l.r) + ", x = " + Id(l.x));
    taps += (branch.at(k, 8) != 0 && branch.at(k, 8) != 1) || branch.at(k, 9) != 0;
    charging += branch.at(k, 4) != 0;
    net.lines.push_back(std::move(l));
  }
  auto warn = [&](size_t n, const std::string& what) {
    if (n && warnings) warnings->push_back(path + ": " + std::to_string(n) + " " + what);
  };
  warn(open, "branches out of service (status 0) left out: open switches or tie lines");
  warn(taps, "transformer branches taken as ideal (tap ratio and phase shift ignored)");
  warn(charging, "branches with line charging b: the shunt is ignored (series r + jx only)");
  warn(shunts, "buses with shunt admittance (Gs, Bs) ignored");
  if (!converted && CommentsMentionOhms(path) && warnings)
    warnings->push_back(path +
                        ": its comments speak of ohms, but no statement converts the branch "
                        "impedances; r and x are read as per unit on baseMVA, as MATPOWER reads "
                        "them: check the source before trusting the result");
  for (const auto& [line, text] : mpc.statements)
    if (report) report->notes.push_back(path + ":" + std::to_string(line) + ": applied " + text);
  return net;
}

}  // namespace kron
