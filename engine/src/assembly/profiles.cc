#include "profiles.h"

#include <map>
#include <memory>

#include "kron/engine/error.h"
#include "kron/engine/study.h"
#include "param_check.h"

namespace kron::assembly {

void BindProfiles(const std::vector<ProfileSpec>& profiles, const Network& net,
                  const DevicesAt& devices, System& sys) {
  for (const ProfileSpec& p : profiles) {
    auto series = std::make_shared<TimeSeries>(ReadTimeSeries(p.file));
    series->step = p.step;
    series->period = p.period;
    series->offset = p.offset;
    const std::string header = p.file + ":" + std::to_string(series->header_line);
    const double span = series->t.back() - series->t[0];
    if (p.period > 0 && p.period < span)
      throw Error(p.where + ": period = " + io::Num(p.period) + " s is shorter than the series in " +
                  p.file + " (" + io::Num(span) + " s from its first sample to its last)");
    // One column for all, or one per bus.
    const bool shared = series->columns.size() == 1 && series->columns[0] == "value";
    std::map<std::string, size_t> column;
    for (size_t c = 0; c < series->columns.size(); ++c) column[series->columns[c]] = c;
    std::vector<size_t> buses;
    if (p.select.kind != Selector::Kind::kNone) {
      buses = SelectBuses(net, p.select, p.where);
    } else if (shared) {
      throw Error(p.where + ": [[profile]] needs select: " + p.file +
                  " has one column 'value' for the buses it applies to");
    } else {
      for (const std::string& id : series->columns) buses.push_back(net.BusIndex(id, header));
    }
    for (size_t b : buses) {
      const std::string& id = net.buses[b].id;
      size_t c = 0;
      if (!shared) {
        auto it = column.find(id);
        if (it == column.end())
          throw Error(header + ": no column for bus " + id + " (selected by " + p.where +
                      "); the header needs \"t,value\" or a column per selected bus");
        c = it->second;
      }
      bool found = false;
      for (const auto& [bi, k] : devices(b, p.layer)) {
        NodeBlock& blk = sys.nodes()[bi];
        const long pi = ParamIndex(*blk.model, p.param);
        if (pi < 0 || (!p.model.empty() && p.model != blk.model->id)) continue;
        found = true;
        const size_t index = k * blk.np + size_t(pi);
        const double base = blk.params[index];
        for (size_t r = 0; r < series->t.size(); ++r) {
          const double x = series->values[r * series->columns.size() + c];
          CheckParam(blk.model->params[pi], p.scale ? base * x : x, [&] {
            return p.file + ":" + std::to_string(series->lines[r]) + ": bus " + id + " (" +
                   p.where + ", mode = \"" + (p.scale ? "scale" : "set") + "\")";
          });
        }
        sys.schedule().Drive(sys.nodes(), {bi, index, false}, series, c, p.scale, false);
      }
      if (!found) {
        const auto at = devices(b, p.layer);
        throw Error(p.where + ": bus " + id +
                    (at.empty() ? " has no node on layer '" + p.layer + "'"
                                : ": no device on layer '" + p.layer + "' has a parameter '" +
                                      p.param + "'" +
                                      (p.model.empty() ? "" : " in a device of model " + p.model) +
                                      " (parameters of " + sys.nodes()[at[0].first].model->id +
                                      ": " + KnownParams(*sys.nodes()[at[0].first].model) + ")"));
      }
    }
  }
}

}  // namespace kron::assembly
