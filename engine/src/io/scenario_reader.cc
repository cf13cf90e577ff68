// Reads kron-scenario/1 TOML files with toml++. Every unknown key is refused with its
// line, so a typo never silently falls back to a default.
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "kron/engine/error.h"
#include "kron/engine/scenario.h"
#include "number.h"
#include "regular_file.h"
#include "toml_reader.h"

namespace kron {
namespace {

class Reader : public io::TomlReader {
 public:
  using TomlReader::TomlReader;

  // `text`: the TOML itself, or null to read the file at path_.
  Scenario Read(const std::string* text) {
    const toml::table root = Parse(text);
    Scenario sc;
    sc.path = path_;
    sc.record.buses.kind = Selector::Kind::kSources;
    sc.record.buses.text = "sources";
    bool has_format = false;
    for (auto&& [k, v] : root) {
      const std::string key(k.str());
      if (key == "format") {
        has_format = true;
        if (Text(v, key) != "kron-scenario/1") Fail(v, "'format' must be \"kron-scenario/1\"");
      } else if (key == "name") {
        sc.name = Text(v, key);
      } else if (key == "network") {
        sc.network_path = Resolve(Text(v, key));
      } else if (key == "lines") {
        ReadLines(Table(v, key), &sc.lines);
      } else if (key == "layer") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'layer' must be an array of tables: write [[layer]]");
        for (const toml::node& n : *a) sc.layers.push_back(ReadLayer(Table(n, "layer")));
      } else if (key == "node") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'node' must be an array of tables: write [[node]]");
        for (const toml::node& n : *a) sc.nodes.push_back(ReadNode(Table(n, "node")));
      } else if (key == "event") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'event' must be an array of tables: write [[event]]");
        for (const toml::node& n : *a) sc.events.push_back(ReadEvent(Table(n, "event")));
      } else if (key == "profile") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'profile' must be an array of tables: write [[profile]]");
        for (const toml::node& n : *a) sc.profiles.push_back(ReadProfile(Table(n, "profile")));
      } else if (key == "initial") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'initial' must be an array of tables: write [[initial]]");
        for (const toml::node& n : *a) sc.initial.push_back(ReadInitial(Table(n, "initial")));
      } else if (key == "solver") {
        ReadSolver(Table(v, key), &sc.solver);
      } else if (key == "record") {
        ReadRecord(Table(v, key), &sc.record);
      } else if (key == "dispatch") {
        ReadDispatch(Table(v, key), &sc.dispatch);
      } else {
        Fail(v, "unknown key '" + key + "'");
      }
    }
    if (!has_format) throw Error(path_ + ": missing format = \"kron-scenario/1\"");
    if (sc.nodes.empty()) throw Error(path_ + ": no [[node]] block: every bus needs a node model");
    if (!sc.initial.empty() && sc.solver.init != "flat")
      throw Error(sc.initial[0].where +
                  ": [[initial]] values are for init = \"flat\"; the steady "
                  "start computes every variable");
    for (const EventSpec& e : sc.events)
      if (e.t < 0 || e.t > sc.solver.t_end)
        throw Error(e.where + ": event time " + std::to_string(e.t) +
                    " is outside [0, t_end = " + std::to_string(sc.solver.t_end) + "]");
    return sc;
  }

 private:
  LayerBlock ReadLayer(const toml::table& t) const {
    LayerBlock b;
    b.where = Where(t);
    static const std::set<std::string> kGraphs = {"ring",    "path", "complete", "star",
                                                  "nearest", "tree", "file"};
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "name") {
        b.name = Text(v, key);
      } else if (key == "select") {
        b.select = ReadSelector(v, key);
      } else if (key == "graph") {
        b.graph = Text(v, key);
        if (!kGraphs.count(b.graph))
          Fail(v, "'graph' must be one of ring, path, complete, star, nearest, tree, file; got \"" +
                      b.graph + "\"");
      } else if (key == "hub") {
        b.hub = Text(v, key);
      } else if (key == "neighbours") {
        const double n = Number(v, key);
        if (!(n >= 1) || n != std::floor(n)) Fail(v, "'neighbours' must be a whole number >= 1");
        b.neighbours = size_t(n);
      } else if (key == "file") {
        b.file = Resolve(Text(v, key));
      } else if (key == "model") {
        b.model = Text(v, key);
      } else if (key == "period") {
        b.channel.period = Positive(v, key);
      } else if (key == "delay") {
        b.channel.delay = Number(v, key);
        if (!(b.channel.delay >= 0 && b.channel.delay <= 1e3))
          Fail(v, "'delay' must be from 0 to 1000 s, got " + std::to_string(b.channel.delay));
      } else if (key == "loss") {
        b.channel.loss = Number(v, key);
        if (!(b.channel.loss >= 0 && b.channel.loss <= 1))
          Fail(v, "'loss' must be a probability in [0, 1], got " + std::to_string(b.channel.loss));
      } else if (key == "burst") {
        b.channel.burst = Number(v, key);
        if (!(b.channel.burst >= 1))
          Fail(v, "'burst' (the mean run of lost samples) must be ≥ 1, got " +
                      std::to_string(b.channel.burst));
      } else if (key == "seed") {
        const double seed = Number(v, key);
        if (!(seed >= 0 && seed < 9.0e15 && seed == std::floor(seed)))
          Fail(v, "'seed' must be a whole number ≥ 0");
        b.channel.seed = uint64_t(seed);
      } else if (key == "own_value") {
        const std::string own = Text(v, key);
        if (own != "live" && own != "sent")
          Fail(v, "'own_value' must be \"live\" or \"sent\", got \"" + own + "\"");
        b.channel.own_sent = own == "sent";
      } else {
        b.params.push_back(Rule(key, v));
      }
    }
    const std::string head = b.where + ": [[layer]] ";
    if (b.name.empty() || b.name == "electrical" || b.graph.empty() || b.model.empty())
      throw Error(head + "needs name (not \"electrical\"), graph and model");
    const bool file = b.graph == "file";
    if (file != (b.select.kind == Selector::Kind::kNone))
      throw Error(head + (file ? "with graph = \"file\" takes its buses from the file, not 'select'"
                               : "needs 'select' (the participants)"));
    if (file != !b.file.empty())
      throw Error(head + (file ? "graph = \"file\" needs file = \"<links.csv>\""
                               : "'file' is for graph = \"file\" only"));
    if ((b.graph == "star") != !b.hub.empty())
      throw Error(head + (b.hub.empty() ? "graph = \"star\" needs hub = \"<bus id>\""
                                        : "'hub' is for graph = \"star\" only"));
    if (b.channel.period == 0 && (b.channel.loss > 0 || b.channel.burst > 0))
      throw Error(head + "'loss' and 'burst' are of samples: they need a 'period'");
    if ((b.graph == "nearest") != (b.neighbours > 0))
      throw Error(head + (b.neighbours == 0 ? "graph = \"nearest\" needs neighbours = <count>"
                                            : "'neighbours' is for graph = \"nearest\" only"));
    return b;
  }

  void ReadLines(const toml::table& t, LineBlock* b) const {
    b->where = Where(t);
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "model")
        b->model = Text(v, key);
      else
        b->params.push_back(Rule(key, v));
    }
  }

  NodeBlock ReadNode(const toml::table& t) const {
    NodeBlock b;
    b.where = Where(t);
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "model")
        b.model = Text(v, key);
      else if (key == "layer")
        b.layer = Text(v, key);
      else if (key == "select")
        b.select = ReadSelector(v, key);
      else
        b.params.push_back(Rule(key, v, true));
    }
    if (b.model.empty()) throw Error(b.where + ": [[node]] needs 'model'");
    if (b.layer.empty()) throw Error(b.where + ": [[node]] 'layer' must not be empty");
    if (b.select.kind == Selector::Kind::kNone) throw Error(b.where + ": [[node]] needs 'select'");
    return b;
  }

  EventSpec ReadEvent(const toml::table& t) const {
    using Kind = EventSpec::Kind;
    EventSpec e;
    e.where = Where(t);
    bool has_t = false, has_value = false, has_layer = false, has_replug_key = false;
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "sync") {
        e.sync = Flag(v, key), has_replug_key = true;
      } else if (key == "ramp") {
        e.ramp = Number(v, key), has_replug_key = true;
        if (!(e.ramp >= 0)) Fail(v, "'ramp' must be ≥ 0 s, got " + std::to_string(e.ramp));
      } else if (key == "t") {
        e.t = Number(v, key);
        has_t = true;
      } else if (key == "action") {
        e.action = Text(v, key);
        static const std::pair<const char*, Kind> kActions[] = {
            {"set", Kind::kParam},     {"unplug", Kind::kUnplug},   {"replug", Kind::kReplug},
            {"trip", Kind::kTrip},     {"reclose", Kind::kReclose}, {"link_down", Kind::kLinkDown},
            {"link_up", Kind::kLinkUp}};
        bool known = false;
        for (const auto& [name, kind] : kActions)
          if (e.action == name) e.kind = kind, known = true;
        if (!known)
          Fail(v, "unknown action '" + e.action +
                      "': one of set, unplug, replug, trip, reclose, link_down, link_up");
      } else if (key == "select") {
        e.select = ReadSelector(v, key);
      } else if (key == "layer") {
        e.layer = Text(v, key);
        has_layer = true;
      } else if (key == "line" || key == "link") {
        const toml::array* a = v.as_array();
        if (!a || a->size() != 2) Fail(v, "'" + key + "' must be the two bus ids of its ends");
        for (const toml::node& id : *a) e.ends.push_back(Text(id, key + " end"));
      } else if (key == "param") {
        e.param = Text(v, key);
      } else if (key == "model") {
        e.model = Text(v, key);
      } else if (key == "scale" || key == "set") {
        if (has_value) Fail(v, "give either 'scale' or 'set', not both");
        e.scale = key == "scale";
        e.value = Number(v, key);
        has_value = true;
      } else {
        Fail(v, "unknown key '" + key + "' in [[event]]");
      }
    }
    const std::string head = e.where + ": [[event]] with action = \"" + e.action + "\" ";
    if (!has_t) throw Error(head + "needs t");
    if (has_replug_key && e.kind != Kind::kReplug)
      throw Error(head + "takes no 'sync' or 'ramp' (they are for action = \"replug\")");
    switch (e.kind) {
      case Kind::kParam:
        if (e.param.empty() || !has_value || e.select.kind == Selector::Kind::kNone ||
            !e.ends.empty())
          throw Error(head + "needs select, param and scale or set");
        break;
      case Kind::kUnplug:
      case Kind::kReplug:
        if (e.select.kind == Selector::Kind::kNone || !e.param.empty() || has_value ||
            !e.model.empty() ||
            !e.ends.empty() || has_layer)
          throw Error(head + "takes select (the buses of the units)" +
                      (e.kind == Kind::kReplug ? ", sync and ramp" : "") + " and nothing else");
        break;
      case Kind::kTrip:
      case Kind::kReclose:
        if (e.ends.empty() || t.contains("link") || e.select.kind != Selector::Kind::kNone ||
            !e.param.empty() || has_value || has_layer)
          throw Error(head + "takes line = [from, to] and nothing else");
        break;
      case Kind::kLinkDown:
      case Kind::kLinkUp:
        if (e.ends.empty() || t.contains("line") || !has_layer || e.layer == "electrical" ||
            e.select.kind != Selector::Kind::kNone || !e.param.empty() || has_value)
          throw Error(head +
                      "takes layer (a communication layer) and link = [a, b] and nothing else");
        break;
    }
    return e;
  }

  ProfileSpec ReadProfile(const toml::table& t) const {
    ProfileSpec p;
    p.where = Where(t);
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "select") {
        p.select = ReadSelector(v, key);
      } else if (key == "layer") {
        p.layer = Text(v, key);
      } else if (key == "model") {
        p.model = Text(v, key);
      } else if (key == "param") {
        p.param = Text(v, key);
      } else if (key == "file") {
        p.file = Resolve(Text(v, key));
      } else if (key == "load_shapes") {
        p.load_shapes = Flag(v, key);
      } else if (key == "interpolate") {
        const std::string how = Text(v, key);
        if (how != "linear" && how != "step")
          Fail(v, "'interpolate' must be \"linear\" or \"step\", got \"" + how + "\"");
        p.step = how == "step";
      } else if (key == "mode") {
        const std::string mode = Text(v, key);
        if (mode != "scale" && mode != "set")
          Fail(v, "'mode' must be \"scale\" (multiply the parameter) or \"set\", got \"" + mode +
                      "\"");
        p.scale = mode == "scale";
      } else if (key == "period") {
        p.period = Positive(v, key);
        if (p.period > 1e9) Fail(v, "'period' must be at most 1e9 s (31 years)");
      } else if (key == "offset") {
        p.offset = Number(v, key);
        if (std::abs(p.offset) > 1e9) Fail(v, "'offset' must be within ±1e9 s (31 years)");
      } else {
        Fail(v, "unknown key '" + key + "' in [[profile]]");
      }
    }
    if (p.param.empty() || p.file.empty() == !p.load_shapes)
      throw Error(p.where + ": [[profile]] needs param and either file or load_shapes = true "
                            "(and select, unless the file has a column per bus)");
    if (p.load_shapes && !p.scale)
      throw Error(p.where + ": [[profile]] with load_shapes scales the parameter (its "
                            "multipliers): mode = \"set\" does not apply");
    return p;
  }

  InitialSpec ReadInitial(const toml::table& t) const {
    InitialSpec s;
    s.where = Where(t);
    bool has_value = false;
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "layer")
        s.layer = Text(v, key);
      else if (key == "select")
        s.select = ReadSelector(v, key);
      else if (key == "var")
        s.var = Text(v, key);
      else if (key == "value")
        s.value = Rule(key, v), has_value = true;
      else
        Fail(v, "unknown key '" + key + "' in [[initial]]");
    }
    if (s.var.empty() || !has_value || s.select.kind == Selector::Kind::kNone)
      throw Error(s.where + ": [[initial]] needs select, var and value");
    return s;
  }

  void ReadSolver(const toml::table& t, SolverOptions* s) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "t_end")
        s->t_end = Positive(v, key);
      else if (key == "rtol")
        s->rtol = Positive(v, key);
      else if (key == "atol")
        s->atol = Positive(v, key);
      else if (key == "max_step")
        s->max_step = Positive(v, key);
      else if (key == "init") {
        s->init = Text(v, key);
        if (s->init != "steady" && s->init != "flat")
          Fail(v, "'init' must be \"steady\" or \"flat\"");
      } else if (key == "ordering") {
        s->ordering = Text(v, key);
        if (s->ordering != "auto" && s->ordering != "tree" && s->ordering != "amd")
          Fail(v, "'ordering' must be \"auto\", \"tree\" or \"amd\"");
      } else if (key == "linear_solver") {
        s->linear_solver = Text(v, key);
        if (s->linear_solver != "auto" && s->linear_solver != "klu")
          Fail(v, "'linear_solver' must be \"auto\" or \"klu\"");
      } else if (key == "threads") {
        const double n = Number(v, key);
        if (!(n >= 1 && n <= 256 && n == std::floor(n)))
          Fail(v, "'threads' must be a whole number from 1 to 256, got " + io::Num(n));
        s->threads = int(n);
      } else
        Fail(v, "unknown key '" + key + "' in [solver]");
    }
  }

  void ReadRecord(const toml::table& t, RecordOptions* r) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "interval")
        r->interval = Positive(v, key);
      else if (key == "buses")
        r->buses = ReadSelector(v, key);
      else if (key == "steps")
        r->steps = Flag(v, key);
      else if (key == "variables") {
        const toml::array* list = v.as_array();
        if (!list) Fail(v, "'variables' must be a list of variable names, such as [\"E\", \"z\"]");
        std::set<std::string> seen;
        for (const toml::node& name : *list) {
          const std::string n = Text(name, "variables entry");
          if (n.empty() || n.find(':') != std::string::npos)
            Fail(name, "'" + n + "' is not a variable name (no empty name, no ':')");
          if (n == "omega" || n == "P_e") Fail(name, "'" + n + "' is always recorded");
          if (!seen.insert(n).second) Fail(name, "'" + n + "' is listed twice");
          r->variables.push_back(n);
        }
        r->variables_where = Where(v);
      } else
        Fail(v, "unknown key '" + key + "' in [record]");
    }
  }

  void ReadDispatch(const toml::table& t, DispatchSpec* d) const {
    d->given = true;
    d->where = Where(t);
    d->select.kind = Selector::Kind::kSources;
    d->select.text = "sources";
    bool has_alpha = false;
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "select") {
        d->select = ReadSelector(v, key);
        if (d->select.kind == Selector::Kind::kRest) Fail(v, "'select' cannot be \"rest\" here");
      } else if (key == "alpha") {
        d->alpha = Rule(key, v, true), has_alpha = true;
      } else if (key == "gamma") {
        d->gamma = Number(v, key);
        if (!(d->gamma > 0 && d->gamma < M_PI / 2))
          Fail(v, "'gamma' (the line angle limit, rad) must be in (0, π/2), got " +
                      std::to_string(d->gamma));
      } else if (key == "generation_limits") {
        d->generation_limits = Flag(v, key);
      } else {
        Fail(v, "unknown key '" + key + "' in [dispatch]");
      }
    }
    if (!has_alpha) throw Error(d->where + ": [dispatch] needs alpha (the cost coefficients)");
  }

};

}  // namespace

Scenario ReadScenario(const std::string& path) {
  const std::string why = io::NotARegularFile(path);
  if (why == "no such file") throw Error(path + ": no such scenario file");
  if (!why.empty()) throw Error(path + ": cannot open scenario file: " + why);
  return Reader(path, std::filesystem::path(path).parent_path()).Read(nullptr);
}

Scenario ParseScenario(const std::string& text, const std::string& base_dir,
                       const std::string& name) {
  return Reader(name, base_dir).Read(&text);
}

}  // namespace kron
