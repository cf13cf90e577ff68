#include "kron/engine/analysis.h"

#include <algorithm>
#include <cmath>

#include "kron/engine/error.h"
#include "kron/engine/study.h"

namespace kron {

double Analysis::Loading(size_t l) const { return std::abs(dc.flows[l]) / dc.capacities[l]; }

Analysis Analyze(Context& context) {
  const Network& net = context.network();
  Analysis a;
  SteadySolver solver(context);
  a.margin = solver.Margin();
  a.steady = solver.Solve();
  a.dc = solver.Dc();
  const SteadyState& s = a.steady;
  a.share_min = HUGE_VAL, a.share_max = -HUGE_VAL;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (net.buses[b].rating <= 0) continue;
    const double share = s.p_e[b] / net.buses[b].rating;
    a.share_min = std::min(a.share_min, share), a.share_max = std::max(a.share_max, share);
    if (s.p_e[b] < 0 || s.p_e[b] > net.buses[b].rating) a.outside_limits.push_back(net.buses[b].id);
  }
  a.layers = context.Layers(true);
  try {
    Spectrum spectrum = SmallSignalSpectrum(context, s);
    a.eigenvalues = std::move(spectrum.eigenvalues);
    a.eigenvalues_complete = spectrum.complete;
  } catch (const Error& e) {
    a.eigenvalues_note = e.what();
  }
  a.rotation_zeros = std::min(a.eigenvalues.size(), s.omega.size());
  a.small_signal_stable =
      a.eigenvalues.size() > a.rotation_zeros && a.eigenvalues[a.rotation_zeros].real() < 0;
  return a;
}

}  // namespace kron
