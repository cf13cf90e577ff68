// Reads kron-sweep/1 files with toml++ (the helpers of the scenario reader): every
// unknown key, empty axis or ill-formed range is refused with its line.
#include <set>

#include "../io/toml_reader.h"
#include "sweep_spec.h"

namespace kron::sweep {
namespace {

class Reader : public io::TomlReader {
 public:
  using TomlReader::TomlReader;

  Spec Read(const std::string& text) {
    Spec s;
    s.path = path_;
    s.text = text;
    const toml::table root = Parse(&s.text);
    bool has_format = false;
    for (auto&& [k, v] : root) {
      const std::string key(k.str());
      if (key == "format") {
        has_format = true;
        if (Text(v, key) != "kron-sweep/1") Fail(v, "'format' must be \"kron-sweep/1\"");
      } else if (key == "name") {
        s.name = Text(v, key);
      } else if (key == "scenario") {
        s.scenario_path = Resolve(Text(v, key));
        s.scenario_where = Where(v);
      } else if (key == "combine") {
        const std::string c = Text(v, key);
        if (c != "product" && c != "zip") Fail(v, "'combine' must be \"product\" or \"zip\"");
        s.zip = c == "zip";
      } else if (key == "seed") {
        s.seed = Count(v, key, 0);
      } else if (key == "metrics") {
        ReadMetrics(Table(v, key), &s.metrics);
      } else if (key == "vary") {
        const toml::array* a = v.as_array();
        if (!a) Fail(v, "'vary' must be an array of tables: write [[vary]]");
        for (const toml::node& n : *a) s.axes.push_back(ReadAxis(Table(n, "vary")));
      } else {
        Fail(v, "unknown key '" + key + "'");
      }
    }
    if (!has_format) throw Error(path_ + ": missing format = \"kron-sweep/1\"");
    if (s.scenario_path.empty()) throw Error(path_ + ": missing scenario = \"<base scenario>\"");
    if (s.axes.empty()) throw Error(path_ + ": no [[vary]] axis: a sweep varies something");
    if (s.name.empty()) s.name = std::filesystem::path(path_).stem().string();
    std::set<std::string> names;
    for (const Axis& a : s.axes)
      if (!names.insert(a.name).second)
        throw Error(a.where + ": two axes are named '" + a.name + "': give one a name = \"...\"");
    return s;
  }

 private:
  void ReadMetrics(const toml::table& t, MetricsSpec* m) const {
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "band_hz")
        m->band_hz = Positive(v, key);
      else if (key == "rocof_window")
        m->rocof_window = Positive(v, key);
      else if (key == "gamma")
        m->gamma = Positive(v, key);
      else
        Fail(v, "unknown key '" + key + "' in [metrics] (band_hz, rocof_window, gamma)");
    }
  }

  // values = [...], range = {from, to, steps} or random = {...} with draws.
  void ReadValues(const toml::table& t, Axis* a) const {
    int sources = 0;
    if (const toml::node* v = t.get("values")) {
      ++sources;
      const toml::array* list = v->as_array();
      if (!list) Fail(*v, "'values' must be a list of numbers");
      if (list->empty()) Fail(*v, "'values' is empty: an axis needs at least one value");
      for (const toml::node& x : *list) a->values.push_back(Number(x, "values entry"));
    }
    if (const toml::node* v = t.get("range")) {
      ++sources;
      const toml::table& r = Table(*v, "range");
      const toml::node *from = r.get("from"), *to = r.get("to"), *steps = r.get("steps");
      if (!from || !to || !steps || r.size() != 3)
        Fail(*v, "'range' must be {from = <number>, to = <number>, steps = <intervals ≥ 1>}");
      const double f = Number(*from, "from"), e = Number(*to, "to");
      const double n = Number(*steps, "steps");
      if (!(n >= 1 && n <= 1e6 && n == std::floor(n)))
        Fail(*steps,
             "'steps' (the intervals between from and to) must be a whole number from 1 to "
             "10^6, got " +
                 io::Num(n));
      for (size_t k = 0; k <= size_t(n); ++k)
        a->values.push_back(k == size_t(n) ? e : f + (e - f) * double(k) / n);
    }
    if (const toml::node* v = t.get("random")) {
      ++sources;
      a->random = true;
      a->distribution = ReadDistribution(Table(*v, "random"));
      const toml::node* d = t.get("draws");
      if (!d) Fail(*v, "'random' needs draws = <how many cases>");
      a->draws = Count(*d, "draws");
    } else if (const toml::node* d = t.get("draws"); d && a->kind != Axis::Kind::kPlace) {
      Fail(*d, "'draws' is for random = {...} (or a placement)");
    }
    if (sources != 1)
      Fail(t, "[[vary]] needs exactly one of values = [...], range = {...} or random = {...}");
  }

  Distribution ReadDistribution(const toml::table& t) const {
    Distribution d;
    const toml::node* kind = t.get("distribution");
    if (!kind) Fail(t, "'random' needs distribution = \"uniform\", \"normal\" or \"lognormal\"");
    const std::string name = Text(*kind, "distribution");
    std::set<std::string> keys;
    if (name == "uniform") {
      d.kind = Distribution::Kind::kUniform, keys = {"low", "high"};
    } else if (name == "normal") {
      d.kind = Distribution::Kind::kNormal, keys = {"mean", "std", "low", "high"};
    } else if (name == "lognormal") {
      d.kind = Distribution::Kind::kLognormal, keys = {"mu", "sigma"};
    } else {
      Fail(*kind,
           "'distribution' must be \"uniform\", \"normal\" or \"lognormal\", got \"" + name + "\"");
    }
    bool has_a = false, has_b = false;
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "distribution") continue;
      if (!keys.count(key)) Fail(v, "unknown key '" + key + "' for a " + name + " distribution");
      const double x = Number(v, key);
      if (key == "mean" || key == "mu" || (key == "low" && name == "uniform"))
        d.a = x, has_a = true;
      else if (key == "std" || key == "sigma" || (key == "high" && name == "uniform"))
        d.b = x, has_b = true;
      else if (key == "low")
        d.low = x;
      else
        d.high = x;
    }
    const std::string need = name == "uniform"  ? "low and high"
                             : name == "normal" ? "mean and std (low and high truncate)"
                                                : "mu and sigma (of the logarithm)";
    if (!has_a || !has_b) Fail(t, "a " + name + " distribution needs " + need);
    if (d.kind == Distribution::Kind::kUniform && !(d.b > d.a))
      Fail(t, "a uniform distribution needs low < high");
    if (d.kind != Distribution::Kind::kUniform && !(d.b > 0))
      Fail(t, "the spread (std, sigma) must be > 0");
    if (!(d.high > d.low)) Fail(t, "a truncated normal needs low < high");
    return d;
  }

  Axis ReadAxis(const toml::table& t) const {
    Axis a;
    a.where = Where(t);
    static const std::vector<std::string> kKinds = {"param", "load", "place", "event",
                                                    "contingency"};
    int kinds = 0;
    for (const std::string& k : kKinds) kinds += t.contains(k);
    if (kinds != 1)
      Fail(t,
           "[[vary]] needs exactly one of param = \"<name>\", load = \"scale\", place = <K>, "
           "event = <index> or contingency = \"unit\" | \"line\" | \"link\"");
    std::set<std::string> allowed = {"name"};
    if (const toml::node* v = t.get("param")) {
      a.kind = Axis::Kind::kParam;
      a.param = a.name = Text(*v, "param");
      allowed.insert({"param", "layer", "model", "select", "mode", "values", "range", "random",
                      "draws", "per_bus"});
      a.select.kind = Selector::Kind::kAll, a.select.text = "all";
      if (const toml::node* s = t.get("select")) a.select = ReadSelector(*s, "select");
      if (a.select.kind == Selector::Kind::kRest) Fail(t, "'select' cannot be \"rest\" here");
      if (const toml::node* m = t.get("model")) a.model = Text(*m, "model");
      if (const toml::node* l = t.get("layer")) {
        a.layers.clear();
        if (const toml::array* list = l->as_array()) {
          for (const toml::node& x : *list) a.layers.push_back(Text(x, "layer entry"));
          if (a.layers.empty()) Fail(*l, "'layer' lists no layer");
        } else {
          a.layers.push_back(Text(*l, "layer"));
        }
      }
      if (const toml::node* m = t.get("mode")) {
        const std::string mode = Text(*m, "mode");
        if (mode != "set" && mode != "scale") Fail(*m, "'mode' must be \"set\" or \"scale\"");
        a.scale = mode == "scale";
      }
      if (const toml::node* p = t.get("per_bus")) a.per_bus = Flag(*p, "per_bus");
      ReadValues(t, &a);
      if (a.per_bus && !a.random) Fail(t, "'per_bus' is for random = {...} draws");
    } else if (const toml::node* v = t.get("load")) {
      a.kind = Axis::Kind::kLoad;
      a.name = "load";
      if (Text(*v, "load") != "scale") Fail(*v, "'load' must be \"scale\" (the loading level)");
      allowed.insert({"load", "values", "range", "random", "draws"});
      ReadValues(t, &a);
    } else if (const toml::node* v = t.get("place")) {
      a.kind = Axis::Kind::kPlace;
      a.name = "place";
      a.units = Count(*v, "place");
      allowed.insert({"place", "among", "replace", "draws", "combinations"});
      const toml::node* among = t.get("among");
      const toml::node* replace = t.get("replace");
      if (!among || !replace)
        Fail(t,
             "a placement needs among = <candidate buses> and replace = \"<selector>\" (the "
             "selector of the base scenario's blocks that the placed buses take over)");
      a.among = ReadSelector(*among, "among");
      a.replace = Text(*replace, "replace");
      const toml::node* draws = t.get("draws");
      const toml::node* all = t.get("combinations");
      if (all) a.combinations = Flag(*all, "combinations");
      if (a.combinations == bool(draws))
        Fail(t,
             "a placement needs either draws = <N> (random placements) or combinations = "
             "true (every one)");
      if (draws) a.draws = Count(*draws, "draws");
    } else if (const toml::node* v = t.get("event")) {
      a.kind = Axis::Kind::kEventTime;
      a.event = Count(*v, "event");
      a.name = "event" + std::to_string(a.event) + "_t";
      allowed.insert({"event", "values", "range", "random", "draws"});
      ReadValues(t, &a);
    } else {
      const toml::node* c = t.get("contingency");
      a.kind = Axis::Kind::kContingency;
      a.element = Text(*c, "contingency");
      if (a.element != "unit" && a.element != "line" && a.element != "link")
        Fail(*c, "'contingency' must be \"unit\", \"line\" or \"link\", got \"" + a.element + "\"");
      a.name = a.element;
      allowed.insert({"contingency", "among", "t", "restore", "ramp", "layer"});
      const toml::node* at = t.get("t");
      if (!at) Fail(t, "a contingency needs t = <time of the outage>");
      a.t = Number(*at, "t");
      if (a.t < 0) Fail(*at, "'t' must be ≥ 0");
      if (const toml::node* r = t.get("restore")) {
        a.restore = Number(*r, "restore");
        if (!(a.restore > a.t)) Fail(*r, "'restore' must come after t");
      }
      if (const toml::node* r = t.get("ramp")) {
        a.ramp = Number(*r, "ramp");
        if (a.element != "unit" || a.restore < 0 || a.ramp < 0)
          Fail(*r, "'ramp' (≥ 0) is a restored unit's soft start");
      }
      if (const toml::node* l = t.get("layer")) a.layer = Text(*l, "layer");
      if ((a.element == "link") != !a.layer.empty())
        Fail(t, a.element == "link" ? "a link contingency needs layer = \"<layer>\""
                                    : "'layer' is for link contingencies");
      if (const toml::node* among = t.get("among")) {
        if (a.element == "unit") {
          a.among = ReadSelector(*among, "among");
          if (a.among.kind == Selector::Kind::kRest) Fail(*among, "'among' cannot be \"rest\"");
        } else {
          const toml::array* list = among->as_array();
          if (!list || list->empty())
            Fail(*among, "'among' of a " + a.element +
                             " contingency is a list of bus pairs, "
                             "such as [[\"701\", \"702\"]]");
          for (const toml::node& p : *list) {
            const toml::array* pair = p.as_array();
            if (!pair || pair->size() != 2) Fail(p, "each entry of 'among' is a pair of bus ids");
            a.among_pairs.emplace_back(Text(*pair->get(0), "among"), Text(*pair->get(1), "among"));
          }
        }
      } else if (a.element == "unit") {
        a.among.kind = Selector::Kind::kSources, a.among.text = "sources";
      }
    }
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.count(key)) Fail(v, "unknown key '" + key + "' in this [[vary]]");
    }
    if (const toml::node* n = t.get("name")) {
      a.name = Text(*n, "name");
      if (a.name.empty() || a.name.find_first_of(",\"\n") != std::string::npos ||
          a.name == "case" || a.name == "status" || a.name == "error")
        Fail(*n, "'name' must be a column name (no comma or quote; not case, status or error)");
    }
    return a;
  }
};

}  // namespace

Spec ReadSpec(const std::string& text, const std::string& name, const std::string& base_dir) {
  return Reader(name, base_dir).Read(text);
}

namespace {
uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

double Uniform(uint64_t seed, uint64_t a, uint64_t b, uint64_t c) {
  const uint64_t x = SplitMix(SplitMix(SplitMix(SplitMix(seed) ^ a) ^ b) ^ c);
  return double(x >> 11) * 0x1.0p-53;
}

double Draw(const Distribution& d, uint64_t seed, uint64_t a, uint64_t b,
            const std::string& where) {
  using Kind = Distribution::Kind;
  if (d.kind == Kind::kUniform) return d.a + (d.b - d.a) * Uniform(seed, a, b, 0);
  for (uint64_t attempt = 0; attempt < 1000; ++attempt) {
    // Box–Muller on two uniforms of the counter (u1 in (0, 1]).
    const double u1 = 1.0 - Uniform(seed, a, b, 2 * attempt + 1);
    const double u2 = Uniform(seed, a, b, 2 * attempt + 2);
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    const double x = d.kind == Kind::kNormal ? d.a + d.b * z : std::exp(d.a + d.b * z);
    if (x >= d.low && x <= d.high) return x;
  }
  throw Error(where + ": 1000 draws of the truncated normal fell outside [low, high]");
}

}  // namespace kron::sweep
