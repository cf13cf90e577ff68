// kron network info, kron network export.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "kron/engine/network.h"

namespace kron::cli {

namespace {

// Read any supported format; an importer's warnings go to stderr.
Network Read(const std::string& file, bool notes = false) {
  ImportReport report;
  Network net = ReadAnyNetwork(file, &report);
  for (const std::string& w : report.warnings)
    std::fprintf(stderr, "kron: warning: %s\n", w.c_str());
  for (const std::string& n : report.notes)
    if (notes) std::fprintf(stderr, "kron: %s\n", n.c_str());
  return net;
}

}  // namespace

int NetworkImport(const std::string& file, const std::string& out) {
  const Network net = Read(file, true);
  WriteNetwork(net, out);
  const Topology t = AnalyzeTopology(net);
  std::printf(
      "wrote %s: %zu buses, %zu lines, %s, %zu island%s, load %.6g pu + j%.6g pu on %g MVA\n",
      out.c_str(), net.buses.size(), net.lines.size(), t.radial ? "radial" : "meshed", t.n_islands,
      t.n_islands == 1 ? "" : "s", net.TotalLoad(),
      [&] {
        double q = 0;
        for (const Bus& b : net.buses) q += b.q_load;
        return q;
      }(),
      net.base_mva);
  return 0;
}

int NetworkInfo(const std::string& file, bool json) {
  const Network net = Read(file);
  const Topology t = AnalyzeTopology(net);
  double q = 0;
  size_t sources = 0, loaded = 0;
  for (const Bus& b : net.buses) {
    q += b.q_load;
    sources += b.rating > 0;
    loaded += b.p_load != 0;
  }
  // How far the lines are from one R/X ratio (kron.line.uniform_rx needs one φ).
  double phi_lo = HUGE_VAL, phi_hi = -HUGE_VAL;
  for (const Line& l : net.lines) {
    const double phi = std::atan2(l.r, l.x);
    phi_lo = std::min(phi_lo, phi), phi_hi = std::max(phi_hi, phi);
  }
  const bool uniform = !net.lines.empty() && phi_hi - phi_lo <= 1e-6;
  if (json) {
    nlohmann::ordered_json j{{"name", net.name},
                             {"buses", net.buses.size()},
                             {"lines", net.lines.size()},
                             {"radial", t.radial},
                             {"cycles", t.n_cycles},
                             {"islands", t.n_islands},
                             {"island_sizes", t.island_size},
                             {"max_depth", t.max_depth},
                             {"total_p_load", net.TotalLoad()},
                             {"total_q_load", q},
                             {"total_rating", net.TotalRating()},
                             {"sources", sources},
                             {"loaded_buses", loaded},
                             {"phi_min", net.lines.empty() ? 0.0 : phi_lo},
                             {"phi_max", net.lines.empty() ? 0.0 : phi_hi},
                             {"uniform_rx", uniform}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("network      %s (%s)\n", net.name.c_str(), file.c_str());
  std::printf("base         %g MVA, %g kV, %g Hz\n", net.base_mva, net.base_kv, net.frequency_hz);
  std::printf("buses        %zu (%zu loaded, %zu with rating > 0)\n", net.buses.size(), loaded,
              sources);
  std::printf("lines        %zu\n", net.lines.size());
  std::printf("topology     %s", t.radial ? "radial" : "meshed");
  if (!t.radial) std::printf(" (%zu independent cycle%s)", t.n_cycles, t.n_cycles == 1 ? "" : "s");
  std::printf(", %zu island%s", t.n_islands, t.n_islands == 1 ? "" : "s");
  if (t.n_islands > 1) {
    std::printf(" of sizes");
    for (size_t s : t.island_size) std::printf(" %zu", s);
  }
  std::printf(", depth %zu\n", t.max_depth);
  std::printf("total load   %.6g pu + j%.6g pu (%.6g MW)\n", net.TotalLoad(), q,
              net.TotalLoad() * net.base_mva);
  std::printf("total rating %.6g pu\n", net.TotalRating());
  if (!net.lines.empty()) {
    const double deg = 180.0 / M_PI;
    if (uniform)
      std::printf("R/X          uniform: φ = atan2(r, x) = %.6f rad (%.3f°) on every line\n",
                  phi_lo, phi_lo * deg);
    else
      std::printf(
          "R/X          not uniform: φ = atan2(r, x) from %.3f° to %.3f° (r/x %.3g to %.3g)\n",
          phi_lo * deg, phi_hi * deg, std::tan(phi_lo), std::tan(phi_hi));
  }
  if (t.n_islands > 1) std::printf("warning: the network is disconnected\n");
  return 0;
}

int NetworkExport(const std::string& file, const std::string& incidence,
                  const std::string& laplacian) {
  const Network net = Read(file);
  if (!incidence.empty()) ExportIncidence(net, incidence);
  if (!laplacian.empty()) ExportLaplacian(net, laplacian);
  std::printf("wrote %s\n", (incidence.empty() ? laplacian : incidence).c_str());
  return 0;
}

}  // namespace kron::cli
