// The Python module kron._kron over the engine's public API (kron/__init__.py is the
// package around it). Every kron::Error is raised as kron.Error with its message; a wrong
// argument type or shape as TypeError or ValueError naming the argument. Runs release
// the GIL, so Python threads can run studies at once.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "kron/engine/analysis.h"
#include "kron/engine/context.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"
#include "kron/engine/observer.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/reports.h"
#include "kron/engine/scenario.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/study.h"
#include "kron/engine/sweep.h"

namespace py = pybind11;

namespace kron::python {
namespace {

// The plugins every study of this process binds to: KRON_PLUGIN_PATH, the engine's own
// plugin folder, and what load_plugin adds.
struct Plugins {
  std::recursive_mutex mutex;  // held while the registry is read or changed
  std::unique_ptr<PluginRegistry> registry;
  PluginRegistry& Get() {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    if (!registry) {
      registry = std::make_unique<PluginRegistry>();
      registry->LoadDefault();
    }
    return *registry;
  }
};

Plugins& ThePlugins() {
  static Plugins* p = new Plugins();  // lives as long as any model it loaded may be used
  return *p;
}

py::object JsonToPython(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// An array that owns `v` (no copy of its data), shaped rows × cols (cols = 0: 1-D).
py::array_t<double> Owning(std::vector<double>&& v, size_t rows, size_t cols = 0) {
  auto* heap = new std::vector<double>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  if (cols == 0) return py::array_t<double>({heap->size()}, {sizeof(double)}, heap->data(), owner);
  return py::array_t<double>({rows, cols}, {cols * sizeof(double), sizeof(double)}, heap->data(),
                             owner);
}

// ---- Network from Python: columns (a mapping of name -> sequence) or a list of dicts.

// A column (argument `arg`) as doubles, `n` long.
std::vector<double> NumberColumn(const py::handle& values, const std::string& arg, size_t n) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1)
    throw py::type_error("Network: " + arg + " must be a one-dimensional sequence of numbers");
  if (size_t(a.shape(0)) != n)
    throw py::value_error("Network: " + arg + " has " + std::to_string(a.shape(0)) +
                          " values, expected " + std::to_string(n));
  return std::vector<double>(a.data(), a.data() + n);
}

std::vector<std::string> TextColumn(const py::handle& values, const std::string& arg) {
  if (py::isinstance<py::str>(values) || !py::isinstance<py::iterable>(values))
    throw py::type_error("Network: " + arg + " must be a sequence of ids");
  std::vector<std::string> out;
  for (const py::handle& v : values) {
    if (py::isinstance<py::float_>(v))
      throw py::type_error("Network: " + arg + " holds a float (" + std::string(py::repr(v)) +
                           "); ids are strings or integers");
    out.push_back(py::str(v));
  }
  return out;
}

// A mapping of column -> values (a dict, a DataFrame).
std::vector<std::pair<std::string, py::object>> Columns(const py::object& table,
                                                        const std::string& arg) {
  std::vector<std::pair<std::string, py::object>> cols;
  if (!py::hasattr(table, "items"))
    throw py::type_error("Network: " + arg +
                         " must be a mapping of column -> values (dict, DataFrame) or a list of "
                         "dicts");
  for (const py::handle& item : table.attr("items")()) {
    auto kv = item.cast<py::tuple>();
    cols.emplace_back(py::str(kv[0]), py::reinterpret_borrow<py::object>(kv[1]));
  }
  return cols;
}

const py::object* Find(const std::vector<std::pair<std::string, py::object>>& cols,
                       const std::string& name) {
  for (const auto& [k, v] : cols)
    if (k == name) return &v;
  return nullptr;
}

bool IsRows(const py::object& table) {
  return py::isinstance<py::list>(table) || py::isinstance<py::tuple>(table);
}

double RowNumber(const py::handle& v, const std::string& arg) {
  if (py::isinstance<py::str>(v)) throw py::type_error("Network: " + arg + " must be a number");
  try {
    return v.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error("Network: " + arg + " must be a number");
  }
}

// Rows: calls row(dict, "buses[i]", i) for each dict of the list (one bus or line).
template <class F>
void ForEachRow(const py::object& table, const std::string& arg, F&& row) {
  size_t i = 0;
  for (const py::handle& r : table) {
    const std::string at = arg + "[" + std::to_string(i) + "]";
    if (!py::isinstance<py::dict>(r)) throw py::type_error("Network: " + at + " must be a dict");
    row(r.cast<py::dict>(), at, i++);
  }
}

// A numeric field by its key: one of the fixed ones, else an extra attribute.
void SetNumber(Bus& b, const std::string& key, double v) {
  if (key == "p_load")
    b.p_load = v;
  else if (key == "q_load")
    b.q_load = v;
  else if (key == "rating")
    b.rating = v;
  else
    b.extra.emplace_back(key, v);
}

void SetNumber(Line& l, const std::string& key, double v) {
  if (key == "x")
    l.x = v;
  else if (key == "r")
    l.r = v;
  else
    l.extra.emplace_back(key, v);
}

struct PyNetwork {
  Network net;
  ImportReport report;
};

PyNetwork MakeNetwork(const py::object& buses, const py::object& lines, const std::string& name,
                      double base_mva, double base_kv, double frequency_hz) {
  PyNetwork out;
  Network& net = out.net;
  net.name = name;
  net.source = "network '" + name + "'";
  net.base_mva = base_mva, net.base_kv = base_kv, net.frequency_hz = frequency_hz;
  if (IsRows(buses)) {
    ForEachRow(buses, "buses", [&](const py::dict& row, const std::string& at, size_t) {
      Bus& b = net.buses.emplace_back();
      if (!row.contains("id")) throw py::value_error("Network: " + at + " has no 'id'");
      for (const auto& [k, v] : row) {
        const std::string key = py::str(k), arg = at + "['" + key + "']";
        if (key == "id")
          b.id = TextColumn(py::make_tuple(v), arg).front();
        else
          SetNumber(b, key, RowNumber(v, arg));
      }
    });
  } else {
    const auto bc = Columns(buses, "buses");
    const py::object* ids = Find(bc, "id");
    if (!ids) throw py::value_error("Network: buses has no 'id' column");
    const std::vector<std::string> bus_ids = TextColumn(*ids, "buses['id']");
    const size_t n = bus_ids.size();
    net.buses.resize(n);
    for (size_t i = 0; i < n; ++i) net.buses[i].id = bus_ids[i];
    for (const auto& [key, values] : bc) {
      if (key == "id") continue;
      const std::vector<double> v = NumberColumn(values, "buses['" + key + "']", n);
      for (size_t i = 0; i < n; ++i) SetNumber(net.buses[i], key, v[i]);
    }
  }
  const size_t n = net.buses.size();
  for (size_t i = 0; i < n; ++i)
    if (!net.bus_index.Insert(net.buses[i].id).second)
      throw Error(net.source + ": duplicate bus id '" + net.buses[i].id + "'");
  auto end_bus = [&](const std::string& id, const std::string& arg) {
    const size_t i = net.bus_index.Find(id);
    if (i == IdIndex::npos)
      throw py::value_error("Network: " + arg + " = '" + id + "' is not a bus id");
    return i;
  };
  if (!lines.is_none() && IsRows(lines)) {
    ForEachRow(lines, "lines", [&](const py::dict& row, const std::string& at, size_t) {
      Line& l = net.lines.emplace_back();
      if (!row.contains("from") || !row.contains("to"))
        throw py::value_error("Network: " + at + " needs 'from' and 'to'");
      if (!row.contains("x")) throw py::value_error("Network: " + at + " has no reactance 'x'");
      for (const auto& [k, v] : row) {
        const std::string key = py::str(k), arg = at + "['" + key + "']";
        if (key == "from" || key == "to")
          (key == "from" ? l.from : l.to) =
              end_bus(TextColumn(py::make_tuple(v), arg).front(), arg);
        else
          SetNumber(l, key, RowNumber(v, arg));
      }
    });
  } else if (!lines.is_none()) {
    const auto lc = Columns(lines, "lines");
    const py::object* from = Find(lc, "from");
    const py::object* to = Find(lc, "to");
    if (!from || !to) throw py::value_error("Network: lines needs 'from' and 'to' columns");
    if (!Find(lc, "x")) throw py::value_error("Network: lines has no reactance column 'x'");
    const std::vector<std::string> f = TextColumn(*from, "lines['from']");
    const std::vector<std::string> t = TextColumn(*to, "lines['to']");
    if (f.size() != t.size())
      throw py::value_error("Network: lines['from'] and lines['to'] differ in length");
    const size_t m = f.size();
    net.lines.resize(m);
    for (size_t l = 0; l < m; ++l) {
      net.lines[l].from = end_bus(f[l], "lines['from'][" + std::to_string(l) + "]");
      net.lines[l].to = end_bus(t[l], "lines['to'][" + std::to_string(l) + "]");
    }
    for (const auto& [key, values] : lc) {
      if (key == "from" || key == "to") continue;
      const std::vector<double> v = NumberColumn(values, "lines['" + key + "']", m);
      for (size_t l = 0; l < m; ++l) SetNumber(net.lines[l], key, v[l]);
    }
  }
  CheckNetwork(net);
  return out;
}

py::dict BusColumns(const Network& net) {
  py::dict d;
  std::vector<std::string> ids;
  std::vector<double> p, q, r;
  for (const Bus& b : net.buses)
    ids.push_back(b.id), p.push_back(b.p_load), q.push_back(b.q_load), r.push_back(b.rating);
  const size_t n = net.buses.size();
  d["id"] = ids;
  d["p_load"] = Owning(std::move(p), n);
  d["q_load"] = Owning(std::move(q), n);
  d["rating"] = Owning(std::move(r), n);
  return d;
}

py::dict LineColumns(const Network& net) {
  py::dict d;
  std::vector<std::string> from, to;
  std::vector<double> r, x;
  for (const Line& l : net.lines)
    from.push_back(net.buses[l.from].id), to.push_back(net.buses[l.to].id), r.push_back(l.r),
        x.push_back(l.x);
  const size_t m = net.lines.size();
  d["from"] = from;
  d["to"] = to;
  d["r"] = Owning(std::move(r), m);
  d["x"] = Owning(std::move(x), m);
  return d;
}

// ---- Studies and runs.

struct PyStudy {
  std::unique_ptr<Study> study;
};

// A fresh context of the study with the overrides {bus id: {parameter: value}} applied
// to every node at the bus that has the parameter (an inverter and its controller alike).
Context WithParams(const Study& study, const py::object& params) {
  Context context(study);
  if (params.is_none()) return context;
  if (!py::isinstance<py::dict>(params))
    throw py::type_error("params must be a dict {bus id: {parameter: value}}");
  for (const auto& [bus_key, values] : params.cast<py::dict>()) {
    const std::string bus_id = py::str(bus_key);
    if (!py::isinstance<py::dict>(values))
      throw py::type_error("params['" + bus_id + "'] must be a dict {parameter: value}");
    const size_t bus = study.network().BusIndex(bus_id, "params");
    for (const auto& [name_key, value] : values.cast<py::dict>()) {
      const std::string name = py::str(name_key);
      double v = 0;
      try {
        v = value.cast<double>();
      } catch (const py::cast_error&) {
        throw py::type_error("params['" + bus_id + "']['" + name + "'] must be a number");
      }
      if (context.SetBusParam(bus, name, v) == 0)
        throw Error("params: no node at bus " + bus_id + " has a parameter '" + name + "'");
    }
  }
  context.StartSupervisors();  // what they set follows the changed parameters
  return context;
}

// Keeps the rows of a run in memory.
class Series : public Observer {
 public:
  void Start(const Study&, const RecordLayout& layout) override {
    columns_ = layout.columns;
    buses_ = layout.buses;
  }
  void Row(double t, const std::vector<double>& values) override {
    t_.push_back(t);
    values_.insert(values_.end(), values.begin(), values.end());
  }
  std::vector<std::string> columns_;
  std::vector<size_t> buses_;
  std::vector<double> t_, values_;
};

py::dict RunSimulation(const PyStudy& s, const py::object& params, bool check) {
  const Study& study = *s.study;
  Context context = WithParams(study, params);
  Series series;
  SimulationResult r;
  {
    py::gil_scoped_release release;
    r = kron::Simulate(study, context, {&series});
  }
  if (!r.ok && check)
    throw Error(r.error + " (the rows up to t = " + std::to_string(r.t_reached) +
                " s are in the result of simulate(check=False))");
  py::dict out;
  const size_t rows = series.t_.size(), cols = series.columns_.size();
  out["t"] = Owning(std::move(series.t_), rows);
  out["values"] = Owning(std::move(series.values_), rows, cols);
  out["columns"] = series.columns_;
  std::vector<std::string> ids;
  for (size_t b : series.buses_) ids.push_back(study.network().buses[b].id);
  out["buses"] = ids;
  out["ok"] = r.ok;
  out["error"] = r.error;
  out["warnings"] = r.warnings;
  out["summary"] = JsonToPython(SummaryJson(study, r));
  const size_t n = r.y.size();
  out["y"] = Owning(std::move(r.y), n);
  return out;
}

template <class F>
auto Released(F&& f) {
  py::gil_scoped_release release;
  return f();
}

py::list PluginList() {
  py::list out;
  std::lock_guard<std::recursive_mutex> lock(ThePlugins().mutex);
  PluginRegistry& registry = ThePlugins().Get();
  for (const ModelInfo& info : registry.models()) {
    const kron_model& m = *info.model;
    py::list params;
    for (uint32_t k = 0; k < m.n_params; ++k) {
      const kron_param_spec& p = m.params[k];
      py::dict d;
      d["name"] = p.name, d["unit"] = p.unit, d["doc"] = p.doc;
      d["required"] = (p.flags & KRON_PARAM_REQUIRED) != 0;
      d["default"] = p.default_value, d["min"] = p.min_value, d["max"] = p.max_value;
      params.append(d);
    }
    py::dict d;
    d["id"] = m.id, d["version"] = m.version, d["doc"] = m.doc;
    d["kind"] = m.kind == KRON_MODEL_NODE ? "node" : "edge";
    d["library"] = info.library;
    d["params"] = params;
    // What it declares when bound: its variables and outputs (with their formulas).
    py::list vars, outputs;
    try {
      const BoundModel bound(m, "bind");
      const kron_layout& l = bound.layout();
      for (uint32_t k = 0; k < l.n_vars; ++k) vars.append(l.vars[k].name);
      for (uint32_t k = 0; k < l.n_outputs; ++k) {
        py::dict o;
        o["name"] = l.outputs[k].name, o["unit"] = l.outputs[k].unit;
        o["formula"] = OutputFormula(m, l, l.outputs[k]);
        outputs.append(o);
      }
    } catch (const Error& e) {
      d["bind_error"] = e.what();
    }
    d["variables"] = vars;
    d["outputs"] = outputs;
    out.append(d);
  }
  return out;
}

}  // namespace
}  // namespace kron::python

PYBIND11_MODULE(_kron, m) {
  using namespace kron;
  using namespace kron::python;
  m.doc() = "kron's engine: networks, scenarios, studies and their runs";
  py::register_exception<Error>(m, "Error");

  m.def("plugins", &PluginList, "Every model the loaded plugins provide, with its parameters.");
  m.def(
      "plugin_failures",
      [] {
        py::list out;
        for (const LoadFailure& f : ThePlugins().Get().failures())
          out.append(py::make_tuple(f.path, f.reason));
        return out;
      },
      "(path, reason) of every plugin library that could not be loaded.");
  m.def(
      "load_plugin",
      [](const std::string& path) {
        std::lock_guard<std::recursive_mutex> lock(ThePlugins().mutex);
        PluginRegistry& registry = ThePlugins().Get();
        if (!registry.LoadFile(path))
          throw Error(path + ": cannot load the plugin: " + registry.failures().back().reason);
      },
      py::arg("path"), "Load one more plugin library; its models serve the studies built after.");

  m.def(
      "_sweep",
      [](const std::string& source, bool is_text, const std::string& base_dir, int jobs,
         double case_timeout) {
        std::unique_ptr<Sweep> sweep;
        {
          std::lock_guard<std::recursive_mutex> lock(ThePlugins().mutex);
          const PluginRegistry& registry = ThePlugins().Get();
          sweep = is_text ? Sweep::Parse(source, base_dir, "<sweep>", registry)
                          : Sweep::Read(source, registry);
        }
        std::vector<std::string> rows(sweep->size());
        {
          py::gil_scoped_release release;
          std::vector<size_t> all(sweep->size());
          for (size_t k = 0; k < all.size(); ++k) all[k] = k;
          SweepOptions options;
          options.jobs = jobs;
          options.case_timeout = case_timeout;
          sweep->Run(all, options, [&](const SweepRow& r) { rows[r.index] = SweepCsvRow(r); });
        }
        return py::make_tuple(SweepCsvHeader(*sweep), rows);
      },
      py::arg("source"), py::arg("is_text"), py::arg("base_dir"), py::arg("jobs"),
      py::arg("case_timeout"), "Every case of a sweep: (the table's header, its rows).");

  py::class_<PyNetwork>(m, "Network")
      .def(py::init(&MakeNetwork), py::arg("buses"), py::arg("lines") = py::none(),
           py::arg("name") = "network", py::arg("base_mva") = 1.0, py::arg("base_kv") = 1.0,
           py::arg("frequency_hz") = 60.0,
           "A network from columns (a dict or DataFrame of id, p_load, q_load, rating and any "
           "attribute; lines: from, to, x, r and any attribute) or lists of dicts.")
      .def_static(
          "read",
          [](const std::string& path) {
            PyNetwork n;
            n.net = ReadAnyNetwork(path, &n.report);
            return n;
          },
          py::arg("path"), "Read kron-network/1 JSON, MATPOWER (.m), GraphML or OpenDSS (.dss).")
      .def_property_readonly("name", [](const PyNetwork& n) { return n.net.name; })
      .def_property_readonly("num_buses", [](const PyNetwork& n) { return n.net.buses.size(); })
      .def_property_readonly("num_lines", [](const PyNetwork& n) { return n.net.lines.size(); })
      .def_property_readonly("bus_ids",
                             [](const PyNetwork& n) {
                               std::vector<std::string> ids;
                               for (const Bus& b : n.net.buses) ids.push_back(b.id);
                               return ids;
                             })
      .def_property_readonly("buses", [](const PyNetwork& n) { return BusColumns(n.net); })
      .def_property_readonly("lines", [](const PyNetwork& n) { return LineColumns(n.net); })
      .def_property_readonly("total_load", [](const PyNetwork& n) { return n.net.TotalLoad(); })
      .def_property_readonly("total_rating", [](const PyNetwork& n) { return n.net.TotalRating(); })
      .def_property_readonly("import_warnings",
                             [](const PyNetwork& n) { return n.report.warnings; })
      .def(
          "write", [](const PyNetwork& n, const std::string& path) { WriteNetwork(n.net, path); },
          py::arg("path"), "Write kron-network/1 JSON.")
      .def("__repr__", [](const PyNetwork& n) {
        return "<kron.Network '" + n.net.name + "': " + std::to_string(n.net.buses.size()) +
               " buses, " + std::to_string(n.net.lines.size()) + " lines>";
      });

  py::class_<Scenario>(m, "Scenario")
      .def_static("parse", &ParseScenario, py::arg("text"), py::arg("base_dir") = ".",
                  py::arg("name") = "<scenario>",
                  "A scenario from TOML text; its relative paths resolve against base_dir.")
      .def_static("read", &ReadScenario, py::arg("path"), "Read a scenario file.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("path", &Scenario::path)
      .def_readonly("network_path", &Scenario::network_path)
      .def_property_readonly("t_end", [](const Scenario& s) { return s.solver.t_end; })
      .def("__repr__",
           [](const Scenario& s) { return "<kron.Scenario '" + s.name + "' (" + s.path + ")>"; });

  py::class_<PyStudy>(m, "Study")
      .def(
          py::init([](const Scenario& sc, const PyNetwork* net) {
            std::lock_guard<std::recursive_mutex> lock(ThePlugins().mutex);
            PluginRegistry& registry = ThePlugins().Get();
            return PyStudy{net ? Study::Build(net->net, sc, registry) : Study::Build(sc, registry)};
          }),
          py::arg("scenario"), py::arg("network") = nullptr,
          "Bind a scenario to its network (the scenario's, or the one given) and plugins.")
      .def(py::init([](const PyNetwork& net, const Scenario& sc) {
             std::lock_guard<std::recursive_mutex> lock(ThePlugins().mutex);
             return PyStudy{Study::Build(net.net, sc, ThePlugins().Get())};
           }),
           py::arg("network"), py::arg("scenario"))
      .def_property_readonly("network",
                             [](const PyStudy& s) {
                               return PyNetwork{s.study->network(), s.study->import_report()};
                             })
      .def_property_readonly("scenario", [](const PyStudy& s) { return s.study->scenario(); })
      .def_property_readonly("num_variables", [](const PyStudy& s) { return s.study->size(); })
      .def_property_readonly(
          "variable_names",
          [](const PyStudy& s) {
            std::vector<std::string> names;
            for (size_t k = 0; k < s.study->size(); ++k) names.push_back(s.study->VariableName(k));
            return names;
          },
          "What each entry of a result's y is: \"theta of kron.inverter.droop at bus 712\".")
      .def_property_readonly(
          "angle_variables",
          [](const PyStudy& s) {
            std::vector<bool> angle;
            for (size_t k = 0; k < s.study->size(); ++k) angle.push_back(s.study->IsAngle(k));
            return angle;
          },
          "Whether each entry of y is a phase angle (defined up to a rotation of its island).")
      .def("_simulate", &RunSimulation, py::arg("params") = py::none(), py::arg("check") = true)
      .def(
          "steady",
          [](const PyStudy& s, const py::object& params) {
            Context c = WithParams(*s.study, params);
            const SteadyState st = Released([&] { return SolveSteadyState(c); });
            return JsonToPython(SteadyStateJson(*s.study, st));
          },
          py::arg("params") = py::none(),
          "The synchronized steady state: the keys of kron steady --json.")
      .def(
          "analyze",
          [](const PyStudy& s, const py::object& params) {
            Context c = WithParams(*s.study, params);
            const Analysis a = Released([&] { return Analyze(c); });
            return JsonToPython(AnalysisJson(s.study->network(), a));
          },
          py::arg("params") = py::none(), "What kron analyze --json reports.")
      .def(
          "dispatch",
          [](const PyStudy& s, const std::string& problem, const py::object& params) {
            Context c = WithParams(*s.study, params);
            const DispatchReport r = Released([&] { return SolveDispatchProblems(c, problem); });
            return JsonToPython(DispatchJson(s.study->network(), r));
          },
          py::arg("problem") = "both", py::arg("params") = py::none(),
          "The economic dispatch of [dispatch]: the keys of kron dispatch --json.");
}
