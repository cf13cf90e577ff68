#include "profiles.h"

#include <map>
#include <memory>

#include "kron/engine/error.h"
#include "kron/engine/study.h"
#include "param_check.h"

namespace kron::assembly {

namespace {

// The devices at bus b with the profile's parameter, as schedule targets; refused when
// there is none.
std::vector<Schedule::Target> Targets(const ProfileSpec& p, const Network& net,
                                      const DevicesAt& devices, System& sys, size_t b) {
  std::vector<Schedule::Target> out;
  for (const auto& [bi, k] : devices(b, p.layer)) {
    NodeBlock& blk = sys.nodes()[bi];
    const long pi = ParamIndex(*blk.model, p.param);
    if (pi >= 0 && (p.model.empty() || p.model == blk.model->id))
      out.push_back({bi, k * blk.np + size_t(pi), false});
  }
  if (!out.empty()) return out;
  const auto at = devices(b, p.layer);
  throw Error(p.where + ": bus " + net.buses[b].id +
              (at.empty() ? " has no node on layer '" + p.layer + "'"
                          : ": no device on layer '" + p.layer + "' has a parameter '" + p.param +
                                "'" + (p.model.empty() ? "" : " in a device of model " + p.model) +
                                " (parameters of " + sys.nodes()[at[0].first].model->id + ": " +
                                KnownParams(*sys.nodes()[at[0].first].model) + ")"));
}

// Every sample of column c of `series` times the base (scale) or as it is (set) must be a
// value the parameter may take.
void CheckSamples(const ProfileSpec& p, const TimeSeries& series, size_t c, const NodeBlock& blk,
                  size_t index, const std::string& origin, const std::string& bus) {
  const kron_param_spec& spec = blk.model->params[index % blk.np];
  const double base = blk.params[index];
  for (size_t r = 0; r < series.t.size(); ++r) {
    const double x = series.values[r * series.columns.size() + c];
    CheckParam(spec, p.scale ? base * x : x, [&] {
      std::string at = origin;  // appended to: GCC 12 warns wrongly of "…" + std::string
      at += series.lines.empty() ? " sample " : ":";
      at += std::to_string(series.lines.empty() ? r + 1 : series.lines[r]);
      return at + ": bus " + bus + " (" + p.where + ", mode = \"" + (p.scale ? "scale" : "set") +
             "\")";
    });
  }
}

void BindLoadShapes(const ProfileSpec& p, const Network& net, const DevicesAt& devices,
                    System& sys) {
  if (p.select.kind == Selector::Kind::kNone)
    throw Error(p.where + ": [[profile]] with load_shapes needs select (\"loaded\", say)");
  std::vector<std::shared_ptr<TimeSeries>> series(net.load_shapes.size());
  size_t driven = 0;
  for (size_t b : SelectBuses(net, p.select, p.where)) {
    const long shape = net.buses[b].load_shape;
    if (shape < 0) continue;  // a constant load
    const LoadShape& ls = net.load_shapes[size_t(shape)];
    std::shared_ptr<TimeSeries>& s = series[size_t(shape)];
    if (!s) {
      s = std::make_shared<TimeSeries>();
      s->columns = {"mult"};
      s->t = ls.t;
      s->values = ls.mult;
      s->step = p.step;
      s->period = p.period > 0 ? p.period : ls.period;
      s->offset = p.offset;
      if (s->period > 0 && s->period < ls.t.back() - ls.t[0])
        throw Error(p.where + ": period = " + io::Num(s->period) +
                    " s is shorter than load shape " + ls.name);
    }
    for (const Schedule::Target& t : Targets(p, net, devices, sys, b)) {
      CheckSamples(p, *s, 0, sys.nodes()[t.block], t.index, net.source + ": load shape " + ls.name,
                   net.buses[b].id);
      sys.schedule().Drive(sys.nodes(), t, s, 0, true, false);
    }
    ++driven;
  }
  if (driven == 0)
    throw Error(p.where + ": no bus it selects (" + p.select.text + ") has a load shape in " +
                net.source);
}

}  // namespace

void BindProfiles(const std::vector<ProfileSpec>& profiles, const Network& net,
                  const DevicesAt& devices, System& sys) {
  for (const ProfileSpec& p : profiles) {
    if (p.load_shapes) {
      BindLoadShapes(p, net, devices, sys);
      continue;
    }
    auto series = std::make_shared<TimeSeries>(ReadTimeSeries(p.file));
    series->step = p.step;
    series->period = p.period;
    series->offset = p.offset;
    const std::string header = p.file + ":" + std::to_string(series->header_line);
    const double span = series->t.back() - series->t[0];
    if (p.period > 0 && p.period < span)
      throw Error(p.where + ": period = " + io::Num(p.period) +
                  " s is shorter than the series in " + p.file + " (" + io::Num(span) +
                  " s from its first sample to its last)");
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
      for (const Schedule::Target& t : Targets(p, net, devices, sys, b)) {
        CheckSamples(p, *series, c, sys.nodes()[t.block], t.index, p.file, id);
        sys.schedule().Drive(sys.nodes(), t, series, c, p.scale, false);
      }
    }
  }
}

}  // namespace kron::assembly
