// A case's metrics: frequencies from the recorded rows, line loading from every step's
// angles, sharing from the final state (docs/formats.md, "kron sweep").
#include "sweep_metrics.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "../assembly/system.h"
#include "kron/engine/simulation.h"

namespace kron::sweep {

Metrics::Metrics(const Context& context, const MetricsSpec& spec, double last_event, double timeout)
    : context_(context),
      spec_(spec),
      last_event_(last_event),
      deadline_(std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(timeout > 0 ? timeout : 0))),
      has_deadline_(timeout > 0) {}

void Metrics::Start(const Study&, const RecordLayout& layout) {
  n_omega_ = layout.buses.size();  // the first columns: omega:<bus>
}

void Metrics::Row(double t, const std::vector<double>& values) {
  t_.push_back(t);
  omega_.emplace_back(values.begin(), values.begin() + long(n_omega_));
}

void Metrics::Step(const StepReport& step) {
  if (!step.y) return;
  const assembly::System& sys = context_.system();
  const Network& net = context_.network();
  const std::vector<int32_t>& pot = sys.bus_potential();
  double worst = out_.line_loading_max;
  for (size_t l = 0; l < net.lines.size(); ++l) {
    if (!sys.LineInService(l)) continue;
    const double d = std::abs(step.y[pot[net.lines[l].from]] - step.y[pot[net.lines[l].to]]);
    worst = std::max(worst, d);
  }
  out_.line_loading_max = worst;
}

bool Metrics::Interrupted() const {
  if (has_deadline_ && std::chrono::steady_clock::now() > deadline_) timed_out_ = true;
  return timed_out_;
}

void Metrics::FromRows(const std::vector<double>& t, const std::vector<std::vector<double>>& omega,
                       const MetricsSpec& spec, double last_event, SweepMetrics* out) {
  const double to_hz = 1.0 / (2.0 * M_PI);
  if (t.empty() || omega[0].empty()) {  // nothing recorded: no frequency to measure
    out->f_final_hz = out->f_nadir_hz = out->t_nadir_s = out->rocof_max_hz_s =
        out->settling_time_s = std::nan("");
    return;
  }
  const size_t n = omega[0].size(), rows = t.size();
  const std::vector<double>& last = omega.back();
  double mean = 0;
  for (double w : last) mean += w;
  out->f_final_hz = mean / double(n) * to_hz;
  // Nadir: the lowest frequency of any recorded bus, and its first time.
  out->f_nadir_hz = HUGE_VAL;
  for (size_t k = 0; k < rows; ++k)
    for (double w : omega[k])
      if (w * to_hz < out->f_nadir_hz) out->f_nadir_hz = w * to_hz, out->t_nadir_s = t[k];
  // RoCoF over a window W: from each row back to the latest row at least W before it.
  out->rocof_max_hz_s = 0;
  for (size_t k = 1, j = 0; k < rows; ++k) {
    while (j + 1 < k && t[k] - t[j + 1] >= spec.rocof_window * (1 - 1e-9)) ++j;
    if (t[k] - t[j] < spec.rocof_window * (1 - 1e-9)) continue;
    for (size_t i = 0; i < n; ++i)
      out->rocof_max_hz_s = std::max(out->rocof_max_hz_s,
                                     std::abs(omega[k][i] - omega[j][i]) / (t[k] - t[j]) * to_hz);
  }
  // Settling: the first row after the last one with a frequency outside the band.
  const double band = spec.band_hz * 2.0 * M_PI;
  double settled = 0;
  for (size_t k = rows; k-- > 0;) {
    bool outside = false;
    for (size_t i = 0; i < n && !outside; ++i) outside = std::abs(omega[k][i] - last[i]) > band;
    if (outside) {
      settled = t[k + 1];  // k < rows - 1: the last row is inside by definition
      break;
    }
  }
  out->settling_time_s = std::max(0.0, settled - last_event);
}

void Metrics::Finish(const Study&, const SimulationResult& result) {
  FromRows(t_, omega_, spec_, last_event_, &out_);
  out_.line_loading_max /= spec_.gamma;
  out_.gamma_initial = result.feasibility.gamma;
  out_.steps = result.stats.steps;
  // Sharing: u_i / D_i = ω_i + (P_e,i − P*_i) / D_i of each unit in service (the secondary
  // input of D_i θ̇_i = P*_i − P_e,i + u_i), spread within each island.
  std::map<int, std::pair<double, double>> range;  // island: min, max
  for (size_t b = 0; b < result.p_e.size(); ++b) {
    double d = 0, p_star = 0;
    if (!context_.BusInService(b) || !context_.BusRole(b, Role::kDroop, &d) || !(d > 0) ||
        !context_.BusRole(b, Role::kPowerSetpoint, &p_star))
      continue;
    const double s = result.omega[b] + (result.p_e[b] - p_star) / d;
    auto [it, fresh] = range.try_emplace(result.island.empty() ? 0 : result.island[b], s, s);
    if (!fresh) it->second = {std::min(it->second.first, s), std::max(it->second.second, s)};
  }
  out_.sharing_error_max = 0;
  for (const auto& [island, r] : range)
    out_.sharing_error_max = std::max(out_.sharing_error_max, r.second - r.first);
}

}  // namespace kron::sweep
