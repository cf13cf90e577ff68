#include "supervisors.h"

#include <cmath>

#include "../io/number.h"
#include "../plugins/extensions.h"
#include "kron/engine/error.h"
#include "system.h"

namespace kron::assembly {
namespace {

// "parameter 'D'", or "the droop (role)" for a target by role.
std::string TargetName(const kron_target_spec& t) {
  return t.role > 0 ? std::string("the ") + plugins::RoleName(t.role) + " (role)"
                    : "parameter '" + std::string(t.param) + "'";
}

// A target's current value: the first layer at the bus but the supervisor's with it.
bool TargetValue(const Context& context, size_t bus, const kron_target_spec& t,
                 const std::string& own_layer, double* value) {
  if (t.role <= 0) return context.BusParam(bus, t.param, value, own_layer);
  for (const std::string& layer : context.NodeLayers(bus))
    if (layer != own_layer && context.BusRole(bus, Role(t.role), value, layer)) return true;
  return false;
}

}  // namespace

namespace {

bool Due(double t, double period) {
  if (t == 0) return true;
  if (!(period > 0)) return false;
  const double k = std::round(t / period);
  return k >= 1 && std::abs(t - k * period) <= 1e-9 * std::max(1.0, t);
}

}  // namespace

Supervisors::Supervisors(const Context& initial) {
  const auto& nodes = initial.system().nodes();
  const Network& net = initial.network();
  for (size_t i = 0; i < nodes.size(); ++i) {
    const NodeBlock& b = nodes[i];
    if (!b.layout.event) continue;
    const std::string id = b.model->id;
    if (b.layout.period_param < 0 || uint32_t(b.layout.period_param) >= b.np)
      throw Error(id + ": its period parameter index is out of range");
    const double period = b.params[size_t(b.layout.period_param)];
    for (size_t k = 0; k < b.count; ++k) {
      const std::string at = "bus " + net.buses[b.bus[k]].id + ": " + id;
      if (b.params[k * b.np + size_t(b.layout.period_param)] != period)
        throw Error(at + ": every instance of a supervisor must have the same period '" +
                    b.model->params[b.layout.period_param].name + "'");
      for (uint32_t j = 0; j < b.layout.n_targets; ++j) {
        double v = 0;
        if (!TargetValue(initial, b.bus[k], b.layout.targets[j], b.layer, &v))
          throw Error(at + " (layer '" + b.layer + "') sets " + TargetName(b.layout.targets[j]) +
                      ", which no other node at this bus has");
      }
    }
    blocks_.push_back({i, period});
  }
}

double Supervisors::Next(double t) const {
  double next = HUGE_VAL;
  for (const Block& s : blocks_)
    if (s.period > 0) next = std::min(next, (std::floor(t / s.period + 1e-9) + 1) * s.period);
  return next;
}

bool Supervisors::Run(Context& context, double t, const double* y, const double* yp) const {
  System& sys = context.system();
  bool changed = false;
  for (const Block& s : blocks_) {
    if (!Due(t, s.period)) continue;
    NodeBlock& b = sys.nodes()[s.index];
    const size_t nt = b.layout.n_targets;
    // Current values: the first other node at the bus with the parameter.
    std::vector<double> targets(b.count * nt, std::nan(""));
    for (size_t k = 0; k < b.count; ++k)
      for (size_t j = 0; j < nt; ++j)
        TargetValue(context, b.bus[k], b.layout.targets[j], b.layer, &targets[k * nt + j]);
    const std::vector<double> before = targets;
    const kron_batch batch = sys.Batch(b, y, yp);
    char err[512] = {0};
    if (b.layout.event(b.model->model_data, &batch, t, targets.data(), err, sizeof err) != 0)
      throw Error(std::string(b.model->id) + " (layer '" + b.layer + "') at t = " + io::Num(t) +
                  " s: " + err);
    for (size_t k = 0; k < b.count; ++k)
      for (size_t j = 0; j < nt; ++j) {
        const double v = targets[k * nt + j];
        if (v == before[k * nt + j] || (std::isnan(v) && std::isnan(before[k * nt + j]))) continue;
        const kron_target_spec& target = b.layout.targets[j];
        try {
          changed |= (target.role > 0 ? context.SetBusRoleAllLayers(b.bus[k], Role(target.role),
                                                                   v, b.layer)
                                      : context.SetBusParam(b.bus[k], target.param, v, b.layer)) >
                     0;
        } catch (const Error& e) {
          throw Error(std::string(b.model->id) + " at t = " + io::Num(t) + " s set " +
                      TargetName(target) + " = " + io::Num(v) + ": " + e.what());
        }
      }
  }
  return changed;
}

}  // namespace kron::assembly
