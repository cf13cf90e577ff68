// OpenDSS feeders to a balanced positive-sequence kron-network/1 (docs/formats.md):
//
//  - commands: New (with ~ / More continuations and like=), Edit, Redirect and Compile (paths
//    relative to the file), Clear; Set, Solve, CalcVoltageBases, BusCoords and the like
//    are ignored with a note; anything else is refused naming file and line;
//  - Circuit: its source bus (bus1, default "sourcebus"), and what Reactors join to it,
//    are upstream of the feeder: the transformers at them are left out and their other bus is the
//    feeder head, whose kV is the voltage base (S_base 1 MVA three-phase);
//  - LineCode and Line: phase matrices (rmatrix, xmatrix, cmatrix, lower triangle or
//    full) or sequence values (r1, x1, c1); z1 = Zs − Zm (mean diagonal minus mean
//    off-diagonal, element (1,1) of A⁻¹ Z A for a symmetric Z), c1 = Cs − Cm; lengths in
//    ft, kft, mi, m, km or none (then in the line code's unit); the charging b goes to the
//    line's extra key "b" (pu, total);
//  - Reactor inside the feeder: a series r + jx in ohms;
//    a line on k < 3 phases gets 3/k times its impedance (the same voltage drop for its
//    load in the balanced equivalent, where loads are summed over the phases); elements
//    between the same two buses (the phases of one run, a bank of single-phase
//    transformers) are combined in parallel;
//    a line with geometry= takes its z1 from the LineGeometry's conductors and their
//    WireData by the modified Carson equations (line_constants.h), charging ignored;
//  - Transformer (with XfmrCode= defaults): a branch from winding 1 to winding 2 (a split-
//    phase service transformer, windings 2 and 3 on one bus, likewise) with %r of both windings and
//    Xhl on winding 1's kVA, referred to the system base; one named by a RegControl or in a bank is
//    a voltage regulator, taken as ideal: its two buses are merged into one (lines that then join a
//    bus to itself, such as a regulator jumper, are dropped); lines with switch=yes are ideal
//    closed switches, merged the same way;
//  - elements with enabled=no are left out;
//  - branches with |z| < 1e-6 pu (busbars, connectors) are ideal: their buses merged;
//  - voltage levels: each line is per-unitized on the kV of its own level (the head's,
//    times the ratios of the transformers between), which it records as "base_kv" when it
//    differs from the head's;
//  - Load: kW and kvar (or pf) summed per bus, all phases (delta and wye alike), at the
//    nominal values whatever the load model;
//  - LoadShape: the shapes the loads name (daily=, else yearly=) are kept as the
//    network's load shapes, the bus of each load following its shape: multipliers mult=
//    (a list or (file=...), one value per line) or csvfile= (a value per line, or with
//    interval=0 "hour, mult") every interval= h, sinterval= s or minterval= min (sample k
//    at k · interval, k from 1, as OpenDSS), repeating after npts samples, or at the times
//    hour= (repeating after the last);
//    a bus whose loads follow different shapes follows the first (with a warning);
//  - Capacitor, CapControl, EnergyMeter, Monitor, Spectrum, GrowthShape,
//    XYCurve, TCC_Curve are ignored with a warning; other element types are refused.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "../io/regular_file.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"
#include "line_constants.h"
#include "lowercase.h"

namespace kron {
namespace {

// A token that is wholly a finite number ("0.0899x", "abc" and "1e999" are not).
bool WholeNumber(const std::string& token, double* value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

struct Element {
  std::string type, name, where;  // type and name lowercase; where = file:line
  std::map<std::string, std::string> props;
  std::vector<std::string> positional;
};

class Parser {
 public:
  explicit Parser(ImportReport* report) : report_(report) {}

  void File(const std::string& path, const std::string& from) {
    // A Redirect chain that comes back to a file it is reading loops forever: refused,
    // naming the chain.
    std::error_code ec;
    const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
    for (const auto& open : chain_)
      if (open.first == canonical) {
        std::string loop;
        for (const auto& link : chain_) loop += link.second + " → ";
        throw Error(from + ": Redirect to " + path + ", which is already being read: a cycle (" +
                    loop + from + ")");
      }
    if (const std::string why = io::NotARegularFile(path); !why.empty())
      throw Error(from + ": cannot open " + path + ": " + why);
    std::ifstream in(path);
    if (!in) throw Error(from + ": cannot open " + path);
    chain_.emplace_back(canonical, from);
    struct Pop {
      std::vector<std::pair<std::string, std::string>>* chain;
      ~Pop() { chain->pop_back(); }
    } pop{&chain_};
    int line_no = 0;
    bool block_comment = false;
    for (std::string line; std::getline(in, line);) {
      ++line_no;
      const std::string where = path + ":" + std::to_string(line_no);
      if (block_comment) {
        if (line.find("*/") != std::string::npos) block_comment = false;
        continue;
      }
      if (line.rfind("/*", 0) == 0) {
        block_comment = line.find("*/") == std::string::npos;
        continue;
      }
      const std::vector<std::string> tokens = Tokens(line);
      if (tokens.empty()) continue;
      const std::string cmd = Lower(tokens[0]);
      if (cmd == "new") {
        New(tokens, where);
      } else if (cmd == "~" || cmd == "more") {
        if (!last_) throw Error(where + ": a continuation (~) before any New");
        Properties(tokens, 1, last_, where);
      } else if (cmd == "redirect" || cmd == "compile") {
        if (tokens.size() < 2) throw Error(where + ": " + tokens[0] + " needs a file");
        if (chain_.size() >= 64)
          throw Error(where + ": " + tokens[0] + " nested deeper than 64 files");
        const std::filesystem::path target =
            std::filesystem::path(path).parent_path() / Unquote(tokens[1]);
        std::error_code ec;  // a name the system refuses (too long, ...) is missing too
        if (!std::filesystem::exists(target, ec))
          throw Error(where + ": " + tokens[0] + " to a missing file: " + target.string() +
                      (ec ? " (" + ec.message() + ")" : ""));
        File(target.string(), where);
      } else if (cmd == "edit") {
        Edit(tokens, where);
      } else if (cmd == "clear") {
        elements_.clear();
        last_ = nullptr;
      } else if (cmd == "set" && tokens.size() > 1 &&
                 Lower(tokens[1]).rfind("defaultbasefrequency=", 0) == 0) {
        const std::string value = tokens[1].substr(tokens[1].find('=') + 1);
        if (!WholeNumber(value, &base_frequency_) || !(base_frequency_ > 0))
          throw Error(where + ": DefaultBaseFrequency = '" + value +
                      "' is not a frequency (a finite number > 0, Hz)");
      } else if (kIgnored.count(cmd)) {
        if (report_) report_->notes.push_back(where + ": '" + tokens[0] + "' ignored");
      } else {
        throw Error(where + ": unknown OpenDSS command '" + tokens[0] + "'");
      }
    }
  }

  std::vector<Element>& elements() { return elements_; }
  double base_frequency() const { return base_frequency_; }

 private:
  static inline const std::set<std::string> kIgnored = {
      "set",    "solve", "calcvoltagebases", "calcv",     "buscoords", "show",
      "export", "plot",  "makebuslist",      "batchedit", "sample",    "closedi",
      "open",   "close", "disable",          "enable"};

  // Splits a line into tokens; a token keeps its quotes or brackets, and "k = v" is
  // joined into "k=v". Comments start with ! or //.
  static std::vector<std::string> Tokens(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    int depth = 0;
    char quote = 0;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (!quote && depth == 0 &&
          (c == '!' || (c == '/' && i + 1 < line.size() && line[i + 1] == '/')))
        break;
      if (quote) {
        cur += c;
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') quote = c;
      if (c == '(' || c == '[' || c == '{') ++depth;
      if (c == ')' || c == ']' || c == '}') --depth;
      if (depth == 0 && (c == ' ' || c == '\t' || c == '\r' || c == ',')) {
        if (!cur.empty()) out.push_back(cur), cur.clear();
        continue;
      }
      cur += c;
    }
    if (!cur.empty()) out.push_back(cur);
    // Join "k", "=", "v" and "k=", "v" and "k", "=v".
    std::vector<std::string> joined;
    for (size_t i = 0; i < out.size(); ++i) {
      if (out[i] == "=" && !joined.empty() && i + 1 < out.size()) {
        joined.back() += "=" + out[++i];
      } else if (!joined.empty() && joined.back().back() == '=') {
        joined.back() += out[i];
      } else if (out[i].front() == '=' && !joined.empty()) {
        joined.back() += out[i];
      } else {
        joined.push_back(out[i]);
      }
    }
    return joined;
  }

  static std::string Unquote(std::string v) {
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
      return v.substr(1, v.size() - 2);
    return v;
  }

  // Edit Type.Name props...: onto an element defined before; the source (Vsource) is not
  // modelled, so its edits are noted and skipped.
  void Edit(const std::vector<std::string>& tokens, const std::string& where) {
    if (tokens.size() < 2) throw Error(where + ": Edit needs Type.Name");
    const std::string spec = Lower(tokens[1]);
    const size_t dot = spec.find('.');
    const std::string type = spec.substr(0, dot),
                      name = dot == std::string::npos ? "" : spec.substr(dot + 1);
    if (type == "vsource") {
      if (report_)
        report_->notes.push_back(where + ": Edit of the source " + tokens[1] + " ignored");
      return;
    }
    for (Element& e : elements_)
      if (e.type == type && e.name == name) {
        last_ = &e;
        return Properties(tokens, 2, &e, where);
      }
    throw Error(where + ": Edit of " + tokens[1] + ", which is not defined before");
  }

  void New(const std::vector<std::string>& tokens, const std::string& where) {
    if (tokens.size() < 2) throw Error(where + ": New needs Type.Name");
    std::string spec = tokens[1];
    size_t first = 2;
    if (Lower(spec).rfind("object=", 0) == 0) spec = spec.substr(7);
    const size_t dot = spec.find('.');
    if (dot == std::string::npos) throw Error(where + ": '" + spec + "' is not Type.Name");
    Element e;
    e.type = Lower(spec.substr(0, dot));
    e.name = Lower(spec.substr(dot + 1));
    e.where = where;
    elements_.push_back(std::move(e));
    last_ = &elements_.back();
    Properties(tokens, first, last_, where);
  }

  void Properties(const std::vector<std::string>& tokens, size_t first, Element* e,
                  const std::string& where) {
    for (size_t i = first; i < tokens.size(); ++i) {
      const size_t eq = tokens[i].find('=');
      if (eq == std::string::npos) {
        e->positional.push_back(tokens[i]);
        continue;
      }
      const std::string key = Lower(tokens[i].substr(0, eq)),
                        value = Unquote(tokens[i].substr(eq + 1));
      if (key == "like") {
        const Element* src = nullptr;
        for (const Element& o : elements_)
          if (o.type == e->type && o.name == Lower(value)) src = &o;
        if (!src) throw Error(where + ": like=" + value + " names no earlier " + e->type);
        for (const auto& [k, v] : src->props) e->props.try_emplace(k, v);
        continue;
      }
      // A transformer's winding properties follow "wdg=N": store them as bus1, kv2, ...
      static const std::set<std::string> kPerWinding = {"bus", "kv", "kva", "%r", "conn", "r"};
      // Likewise a line geometry's conductor properties after "cond=N": wire1, x1, h1, ...
      static const std::set<std::string> kPerConductor = {"wire", "x", "h", "units"};
      if (e->type == "linegeometry" && key == "cond") e->props["cond"] = value;
      if (e->type == "linegeometry" && kPerConductor.count(key) && e->props.count("cond")) {
        e->props[key + e->props["cond"]] = value;
        continue;
      }
      if (e->type == "transformer" && key == "wdg") e->props["wdg"] = value;
      if (e->type == "transformer" && kPerWinding.count(key) && e->props.count("wdg")) {
        e->props[(key == "r" ? "%r" : key) + e->props["wdg"]] = value;
        continue;
      }
      e->props[key] = value;
    }
  }

  ImportReport* report_;
  double base_frequency_ = 60.0;  // Set DefaultBaseFrequency=
  // The files being read, outermost first: (canonical path, where it was redirected from).
  std::vector<std::pair<std::string, std::string>> chain_;
  std::vector<Element> elements_;
  Element* last_ = nullptr;
};

// OpenDSS's in-line RPN arithmetic, "(0.103 10000 1000 / * 12.47 sqr / 2 / 100 *)":
// numbers and + - * / ^ sqr sqrt inv ln exp. NaN when it is not such an expression.
double Rpn(const std::string& text) {
  std::stringstream in(text.substr(1, text.size() - 2));
  std::vector<double> st;
  for (std::string t; in >> t;) {
    const std::string op = Lower(t);
    auto pop = [&] {
      if (st.empty()) throw std::runtime_error("stack");
      const double v = st.back();
      st.pop_back();
      return v;
    };
    try {
      if (op == "+" || op == "-" || op == "*" || op == "/" || op == "^") {
        const double b = pop(), a = pop();
        st.push_back(op == "+"   ? a + b
                     : op == "-" ? a - b
                     : op == "*" ? a * b
                     : op == "/" ? a / b
                                 : std::pow(a, b));
      } else if (op == "sqr" || op == "sqrt" || op == "inv" || op == "ln" || op == "exp") {
        const double a = pop();
        st.push_back(op == "sqr"    ? a * a
                     : op == "sqrt" ? std::sqrt(a)
                     : op == "inv"  ? 1 / a
                     : op == "ln"   ? std::log(a)
                                    : std::exp(a));
      } else {
        double v = 0;
        if (!WholeNumber(t, &v)) return std::nan("");
        st.push_back(v);
      }
    } catch (const std::runtime_error&) {
      return std::nan("");
    }
  }
  return st.size() == 1 ? st[0] : std::nan("");
}

double Number(const Element& e, const std::string& key, double fallback, bool required = false) {
  auto it = e.props.find(key);
  if (it == e.props.end()) {
    if (required) throw Error(e.where + ": " + e.type + "." + e.name + " needs " + key);
    return fallback;
  }
  const std::string& text = it->second;
  double v = 0;
  const bool ok = !text.empty() && (text.front() == '(' || text.front() == '[') && text.size() > 2
                      ? std::isfinite(v = Rpn(text))
                      : WholeNumber(text, &v);
  if (!ok)
    throw Error(e.where + ": " + e.type + "." + e.name + ": " + key + " = '" + text +
                "' is not a number");
  return v;
}

// A count (phases, conductors): a whole number from 1 to kMaxCount, which bounds the n × n
// matrices read for it (the fuzzer found phases=3333…3, 3e42, cast to size_t).
constexpr size_t kMaxCount = 64;
size_t Count(const Element& e, const std::string& key, double fallback, bool required = false) {
  const double v = Number(e, key, fallback, required);
  if (!(v >= 1 && v <= double(kMaxCount) && v == std::floor(v))) {
    auto it = e.props.find(key);
    throw Error(e.where + ": " + e.type + "." + e.name + ": " + key + " = " +
                (it != e.props.end() ? "'" + it->second + "'" : std::to_string(v)) +
                " is not a count (a whole number from 1 to " + std::to_string(kMaxCount) + ")");
  }
  return size_t(v);
}

// A matrix property "[a | b c | d e f]" (lower triangle) or full rows; n × n.
std::vector<double> MatrixProp(const Element& e, const std::string& key, size_t n) {
  std::string text = e.props.at(key);
  for (char& c : text)
    if (c == '[' || c == ']' || c == '(' || c == ')' || c == '"' || c == '\'' || c == ',') c = ' ';
  std::vector<std::vector<double>> rows(1);
  auto entry = [&](const std::string& tok) {
    double v = 0;
    if (!WholeNumber(tok, &v))
      throw Error(e.where + ": " + e.type + "." + e.name + ": " + key + " entry '" + tok +
                  "' is not a number");
    rows.back().push_back(v);
  };
  std::stringstream in(text);
  for (std::string tok; in >> tok;) {
    if (tok == "|") {
      rows.emplace_back();
      continue;
    }
    for (size_t bar; (bar = tok.find('|')) != std::string::npos;) {
      if (bar > 0) entry(tok.substr(0, bar));
      rows.emplace_back();
      tok = tok.substr(bar + 1);
    }
    if (!tok.empty()) entry(tok);
  }
  std::vector<double> m(n * n, 0.0);
  if (rows.size() != n)
    throw Error(e.where + ": " + e.type + "." + e.name + ": " + key + " has " +
                std::to_string(rows.size()) + " rows for " + std::to_string(n) + " phases");
  for (size_t i = 0; i < n; ++i) {
    const bool lower = rows[i].size() == i + 1;
    if (!lower && rows[i].size() != n)
      throw Error(e.where + ": " + e.type + "." + e.name + ": row " + std::to_string(i + 1) +
                  " of " + key + " has " + std::to_string(rows[i].size()) + " entries");
    for (size_t j = 0; j < rows[i].size(); ++j) m[i * n + j] = m[j * n + i] = rows[i][j];
  }
  return m;
}

// Positive-sequence value of a phase matrix: mean diagonal − mean off-diagonal.
double Sequence(const std::vector<double>& m, size_t n) {
  double s = 0, o = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) (i == j ? s : o) += m[i * n + j];
  return n == 1 ? s : s / double(n) - o / double(n * (n - 1));
}

// Length units in metres; "none" is 0.
double UnitMetres(const std::string& u, const std::string& where) {
  static const std::map<std::string, double> k = {{"none", 0},    {"", 0},          {"ft", 0.3048},
                                                  {"kft", 304.8}, {"mi", 1609.344}, {"m", 1.0},
                                                  {"km", 1000.0}, {"in", 0.0254},   {"cm", 0.01}};
  auto it = k.find(Lower(u));
  if (it == k.end()) throw Error(where + ": unknown length unit '" + u + "'");
  return it->second;
}

// Contracts every branch with |z| < `tiny` pu (busbars, connectors of a few millimetres):
// such a branch is an ideal connection, and left in it would make the network's
// equations ill-conditioned (slopes of 10⁸ pu and more). Returns how many.
size_t ContractTinyBranches(Network* net, double tiny, std::vector<std::string>* warnings) {
  std::vector<size_t> parent(net->buses.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  std::function<size_t(size_t)> root = [&](size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  size_t n = 0;
  for (const Line& l : net->lines)
    if (std::hypot(l.r, l.x) < tiny && root(l.from) != root(l.to))
      parent[root(l.to)] = root(l.from), ++n;
  if (n == 0) return 0;
  Network out = *net;
  out.buses.clear();
  out.lines.clear();
  out.bus_index.Clear();
  std::vector<size_t> index(net->buses.size(), SIZE_MAX);
  for (size_t i = 0; i < net->buses.size(); ++i) {
    const size_t r = root(i);
    if (index[r] == SIZE_MAX) {
      index[r] = out.buses.size();
      out.bus_index.Insert(net->buses[r].id);
      Bus b = net->buses[r];
      b.p_load = b.q_load = 0;
      out.buses.push_back(b);
    }
    Bus& b = out.buses[index[r]];
    const Bus& merged = net->buses[i];
    if (merged.load_shape != b.load_shape && merged.p_load != 0) {
      if (b.p_load == 0)
        b.load_shape = merged.load_shape;
      else
        warnings->push_back("bus " + merged.id + " merged into bus " + b.id +
                            " (an ideal branch): its load follows the load shape of " + b.id);
    }
    b.p_load += merged.p_load;
    b.q_load += merged.q_load;
  }
  for (const Line& l : net->lines) {
    Line m = l;
    m.from = index[root(l.from)];
    m.to = index[root(l.to)];
    if (m.from != m.to) out.lines.push_back(std::move(m));
  }
  *net = std::move(out);
  return n;
}

std::string BusName(const std::string& spec) { return Lower(spec.substr(0, spec.find('.'))); }

// The phases a bus spec names ("701.1.2" → {1, 2}; none → {1, 2, 3}); node 0 is ground.
// A node that is not a whole number from 0 to 1000 is refused naming `where`.
std::set<int> Phases(const std::string& spec, const std::string& where) {
  std::set<int> out;
  std::stringstream in(
      spec.substr(spec.find('.') == std::string::npos ? spec.size() : spec.find('.') + 1));
  for (std::string t; std::getline(in, t, '.');) {
    int node = -1;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), node);
    if (ec != std::errc() || ptr != t.data() + t.size() || node < 0 || node > 1000)
      throw Error(where + ": bus '" + spec + "': node '" + t +
                  "' is not a node number (a whole number from 0 to 1000)");
    if (node > 0) out.insert(node);
  }
  return out.empty() ? std::set<int>{1, 2, 3} : out;
}

}  // namespace

// The numeric fields of a text file of samples, a row per non-empty line ("0.5", or CSV
// "1, 0.5"), each a number, refused with the file and line.
std::vector<std::vector<double>> Rows(const std::string& file, const std::string& head) {
  if (const std::string why = io::NotARegularFile(file); !why.empty())
    throw Error(head + ": cannot open " + file + ": " + why);
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) {
      const size_t a = field.find_first_not_of(" \t\r"), b = field.find_last_not_of(" \t\r");
      if (a == std::string::npos) continue;
      double v = 0;
      const std::string token = field.substr(a, b - a + 1);
      if (!WholeNumber(token, &v))
        throw Error(file + ":" + std::to_string(n) + ": '" + token.substr(0, 40) +
                    "' is not a number");
      row.push_back(v);
    }
    if (row.empty()) continue;
    rows.push_back(std::move(row));
    if (rows.size() > 10000000) throw Error(file + ": more than 10⁷ samples");
  }
  return rows;
}

// The numbers of an OpenDSS array "(1 2 3)", "[1, 2, 3]" or of a file "(file=name)" with
// one per line (or the first field of a CSV line), the name relative to `dir`.
std::vector<double> Values(const Element& e, const std::string& key, const std::string& dir) {
  std::string text = e.props.at(key);
  const std::string head = e.where + ": " + e.type + "." + e.name + ": " + key;
  for (char& c : text)
    if (c == '(' || c == ')' || c == '[' || c == ']' || c == '"' || c == '\'' || c == '{' ||
        c == '}')
      c = ' ';
  std::vector<double> out;
  const size_t first = text.find_first_not_of(' ');
  const std::string body = first == std::string::npos ? "" : text.substr(first);
  const std::string lower = Lower(body.substr(0, 5));
  if (lower.rfind("file=", 0) == 0) {
    const std::string name = body.substr(5, body.find_last_not_of(' ') - 4);
    for (const auto& row : Rows((std::filesystem::path(dir) / name).string(), head))
      out.push_back(row[0]);
    return out;
  }
  if (lower.rfind("sngfi", 0) == 0 || lower.rfind("dblfi", 0) == 0)
    throw Error(head + ": binary files (sngfile=, dblfile=) are not read; give file= or a list");
  for (char& c : text)
    if (c == ',') c = ' ';
  std::stringstream in(text);
  for (std::string token; in >> token;) {
    double v = 0;
    if (!WholeNumber(token, &v))
      throw Error(head + ": '" + token.substr(0, 40) + "' is not a number");
    out.push_back(v);
  }
  return out;
}

LoadShape ReadLoadShape(const Element& e) {
  const std::string head = e.where + ": loadshape." + e.name;
  const std::string where = e.where.substr(0, e.where.rfind(':'));
  const std::string dir = std::filesystem::path(where).parent_path().string();
  double interval = Number(e, "interval", 1.0) * 3600;  // h
  if (e.props.count("minterval")) interval = Number(e, "minterval", 0) * 60;
  if (e.props.count("sinterval")) interval = Number(e, "sinterval", 0);
  LoadShape s;
  s.name = e.name;
  std::vector<double> hours;
  if (e.props.count("csvfile")) {
    // One value per line at a fixed interval, else "hour, mult" per line.
    const std::string file = (std::filesystem::path(dir) / e.props.at("csvfile")).string();
    for (const auto& row : Rows(file, head + ": csvfile")) {
      if (interval > 0) {
        s.mult.push_back(row[0]);
      } else {
        if (row.size() < 2) throw Error(file + ": with interval = 0, each line is \"hour, mult\"");
        hours.push_back(row[0]), s.mult.push_back(row[1]);
      }
    }
  } else if (e.props.count("mult")) {
    s.mult = Values(e, "mult", dir);
    if (interval <= 0) {
      if (!e.props.count("hour")) throw Error(head + ": interval = 0 needs hour= (the times)");
      hours = Values(e, "hour", dir);
    }
  } else {
    throw Error(head + ": needs mult= or csvfile= (pmult= and the binary files are not read)");
  }
  const double npts = Number(e, "npts", double(s.mult.size()));
  if (!(npts >= 1 && npts <= double(s.mult.size()) && npts == std::floor(npts)))
    throw Error(head + ": npts = " + std::to_string(npts) + " but mult has " +
                std::to_string(s.mult.size()) + " values");
  s.mult.resize(size_t(npts));
  // As OpenDSS reads them: sample k (from 1) of a fixed interval at k · interval, the
  // last one also at 0 (the shape repeats after npts samples); hour= shapes repeat after
  // their last hour.
  if (interval > 0) {
    for (size_t k = 0; k < s.mult.size(); ++k) s.t.push_back(double(k + 1) * interval);
    s.period = double(s.mult.size()) * interval;
  } else {
    if (hours.size() < s.mult.size())
      throw Error(head + ": hour has " + std::to_string(hours.size()) + " values, mult " +
                  std::to_string(s.mult.size()));
    for (size_t k = 0; k < s.mult.size(); ++k) s.t.push_back(hours[k] * 3600);
    if (s.t.back() > s.t.front()) s.period = s.t.back();
  }
  for (size_t k = 0; k < s.t.size(); ++k)
    if (!(s.t[k] >= 0 && s.t[k] <= 1e9) || (k > 0 && !(s.t[k] > s.t[k - 1])))
      throw Error(head + ": the sample times must increase from 0 to at most 1e9 s");
  if (!(s.period <= 1e9)) throw Error(head + ": longer than 1e9 s");
  return s;
}

Network ReadOpenDss(const std::string& path, ImportReport* report) {
  Parser parser(report);
  parser.File(path, path);
  std::vector<Element>& els = parser.elements();
  // Elements with enabled=no (normally-open ties, say) are not part of the circuit.
  size_t disabled = 0;
  for (size_t i = els.size(); i-- > 0;) {
    auto it = els[i].props.find("enabled");
    if (it == els[i].props.end()) continue;
    const std::string v = Lower(it->second);
    if (!v.empty() && (v[0] == 'n' || v[0] == 'f')) els.erase(els.begin() + long(i)), ++disabled;
  }
  if (disabled && report)
    report->notes.push_back(path + ": " + std::to_string(disabled) +
                            " disabled element(s) (enabled=no) left out");
  auto warn = [&](const std::string& w) {
    if (report) report->warnings.push_back(w);
  };

  const Element* circuit = nullptr;
  std::map<std::string, const Element*> codes;
  std::set<std::string> regulated;  // transformers named by a RegControl or in a bank
  static const std::set<std::string> kIgnoredTypes = {"capacitor",   "capcontrol", "energymeter",
                                                      "monitor",     "spectrum",
                                                      "growthshape", "xycurve",    "tcc_curve"};
  static const std::set<std::string> kKnownTypes = {
      "circuit",    "linecode", "line",    "load",     "transformer",
      "regcontrol", "xfmrcode", "reactor", "wiredata", "linegeometry", "loadshape"};
  std::map<std::string, const Element*> xfmr_codes, wires, geometries;
  for (Element& e : els) {
    if (e.type == "circuit") circuit = &e;
    if (e.type == "linecode") codes[e.name] = &e;
    if (e.type == "xfmrcode") xfmr_codes[e.name] = &e;
    if (e.type == "wiredata") wires[e.name] = &e;
    if (e.type == "linegeometry") geometries[e.name] = &e;
    // A transformer with XfmrCode= takes the code's properties it does not set itself.
    if (e.type == "transformer" && e.props.count("xfmrcode")) {
      auto it = xfmr_codes.find(Lower(e.props.at("xfmrcode")));
      if (it == xfmr_codes.end())
        throw Error(e.where + ": transformer." + e.name + " names xfmrcode " +
                    e.props.at("xfmrcode") + ", which is not defined before");
      for (const auto& [k, v] : it->second->props) e.props.try_emplace(k, v);
    }
    if (e.type == "regcontrol" && e.props.count("transformer"))
      regulated.insert(Lower(e.props.at("transformer")));
    if (e.type == "transformer" && e.props.count("bank")) regulated.insert(e.name);
    if (kIgnoredTypes.count(e.type))
      warn(e.where + ": " + e.type + "." + e.name + " ignored (not modelled)");
    else if (!kKnownTypes.count(e.type))
      throw Error(e.where + ": unknown or unsupported OpenDSS element " + e.type + "." + e.name);
  }
  if (!circuit) throw Error(path + ": no Circuit (New Circuit.NAME)");
  const std::string source =
      circuit->props.count("bus1") ? BusName(circuit->props.at("bus1")) : "sourcebus";

  // Transformer windings: buses, kV, kVA, %r.
  struct Winding {
    std::string bus;
    double kv = 0, kva = 0, r_pct = 0;
  };
  auto windings = [&](const Element& t) {
    std::vector<Winding> w(2);
    std::vector<std::string> buses;
    if (t.props.count("buses")) {
      std::string b = t.props.at("buses");
      for (char& c : b)
        if (c == '(' || c == ')' || c == '[' || c == ']' || c == ',' || c == '"' || c == '\'')
          c = ' ';
      std::stringstream in(b);
      for (std::string s; in >> s;) buses.push_back(BusName(s));
    }
    // Per winding: "wdg=N bus= kv= kva= %r=" (stored as bus1, kv2, ...), or the arrays
    // kvs=(a b), kvas=(a b), %rs=(a b).
    auto array = [&](const std::string& key) {
      std::vector<double> v;
      if (!t.props.count(key)) return v;
      std::string a = t.props.at(key);
      for (char& c : a)
        if (c == '(' || c == ')' || c == '[' || c == ']' || c == ',' || c == '"' || c == '\'')
          c = ' ';
      std::stringstream in(a);
      for (double x; in >> x;) v.push_back(x);
      return v;
    };
    const std::vector<double> kvs = array("kvs"), kvas = array("kvas"), rs = array("%rs");
    for (size_t i = 0; i < 2; ++i) {
      const std::string n = std::to_string(i + 1);
      if (buses.size() > i) w[i].bus = buses[i];
      if (t.props.count("bus" + n)) w[i].bus = BusName(t.props.at("bus" + n));
      w[i].kv = Number(t, "kv" + n, kvs.size() > i ? kvs[i] : Number(t, "kv", 0));
      w[i].kva = Number(t, "kva" + n, kvas.size() > i ? kvas[i] : Number(t, "kva", 0));
      w[i].r_pct = Number(t, "%r" + n, rs.size() > i ? rs[i] : Number(t, "%r", 0));
    }
    if (w[0].bus.empty() || w[1].bus.empty())
      throw Error(t.where + ": transformer." + t.name + " needs the buses of both windings");
    // A split-phase service transformer (windings 2 and 3 on one secondary bus) is a
    // two-winding one to that bus; three distinct buses are not read.
    if (Number(t, "windings", 2) == 3) {
      const std::string third = buses.size() > 2        ? buses[2]
                                : t.props.count("bus3") ? BusName(t.props.at("bus3"))
                                                        : "";
      if (third != w[1].bus)
        throw Error(t.where + ": transformer." + t.name +
                    " has three windings on three buses, which kron does not reduce");
    }
    return w;
  };

  // Bus merges (regulators), with the winding-1 bus kept.
  std::map<std::string, std::string> parent;
  std::function<std::string(const std::string&)> find = [&](const std::string& b) -> std::string {
    auto it = parent.find(b);
    if (it == parent.end() || it->second == b) return b;
    return it->second = find(it->second);
  };
  double vbase_kv = Number(*circuit, "basekv", 0);
  std::string head;
  // The source side: the source bus and what reactors join to it (source impedances).
  std::set<std::string> upstream{source};
  for (bool grew = true; grew;) {
    grew = false;
    for (const Element& r : els) {
      if (r.type != "reactor" || !r.props.count("bus1") || !r.props.count("bus2")) continue;
      const std::string a = BusName(r.props.at("bus1")), b = BusName(r.props.at("bus2"));
      if (upstream.count(a) != upstream.count(b)) {
        upstream.insert(a), upstream.insert(b), grew = true;
        if (report)
          report->notes.push_back(r.where + ": reactor." + r.name +
                                  " is part of the source impedance: left out");
      }
    }
  }
  for (const Element& t : els) {
    if (t.type != "transformer") continue;
    const std::vector<Winding> w = windings(t);
    if (upstream.count(w[0].bus) || upstream.count(w[1].bus)) {
      const Winding& feeder = upstream.count(w[0].bus) ? w[1] : w[0];
      head = feeder.bus;
      if (feeder.kv > 0) vbase_kv = feeder.kv;
      if (report)
        report->notes.push_back(t.where + ": transformer." + t.name +
                                " is upstream of the feeder (at the source bus): left out; " +
                                head + " is the feeder head");
    } else if (regulated.count(t.name)) {
      parent[find(w[1].bus)] = find(w[0].bus);
      if (report)
        report->notes.push_back(t.where + ": regulator transformer." + t.name +
                                " taken as ideal: bus " + w[1].bus + " merged into " + w[0].bus);
    }
  }
  // Switches (switch=yes lines) are ideal and closed: their ends are merged too.
  size_t switches = 0;
  for (const Element& e : els) {
    if (e.type != "line" || !e.props.count("switch")) continue;
    const std::string v = Lower(e.props.at("switch"));
    if (v.empty() || (v[0] != 'y' && v[0] != 't')) continue;
    if (!e.props.count("bus1") || !e.props.count("bus2"))
      throw Error(e.where + ": line." + e.name + " needs bus1 and bus2");
    const std::string a = find(BusName(e.props.at("bus1"))), b = find(BusName(e.props.at("bus2")));
    if (a != b) parent[b] = a;
    ++switches;
  }
  if (switches && report)
    report->notes.push_back(path + ": " + std::to_string(switches) +
                            " switch line(s) taken as ideal closed switches: their buses merged");
  if (!(vbase_kv > 0))
    throw Error(path + ": no voltage base (the circuit's basekv or its source transformer's kV)");
  const double sbase_mva = 1.0;
  const double omega = 2 * M_PI * Number(*circuit, "basefreq", parser.base_frequency());

  Network net;
  net.name = circuit->name;
  net.source = path;
  net.base_mva = sbase_mva;
  net.base_kv = vbase_kv;
  net.frequency_hz = omega / (2 * M_PI);
  auto bus = [&](const std::string& raw) {
    const std::string b = find(raw);
    const auto [index, added] = net.bus_index.Insert(b);
    if (added) {
      Bus nb;
      nb.id = b;
      net.buses.push_back(nb);
    }
    return index;
  };
  if (!head.empty()) bus(head);
  size_t dropped_self = 0;
  // Lines are per-unitized on the kV of their own voltage level, known once the
  // transformers' ratios are: their ohms and siemens wait here.
  struct Ohmic {
    size_t line;
    double r, x, b;
  };
  std::vector<Ohmic> ohmic;
  std::vector<std::pair<size_t, double>> ratio;  // per branch: kV(to) / kV(from), 1 for lines
  // Lines already between a pair of buses, with the phases they carry: single-phase lines
  // for the phases of one three-phase run become one branch.
  std::map<std::pair<std::string, std::string>, std::pair<size_t, bool>> between;  // bool: a line
  size_t phase_runs = 0, geometry_lines = 0, banked = 0, kept_transformers = 0;
  for (const Element& e : els) {
    if (e.type == "line") {
      const std::string b1 = find(BusName(e.props.count("bus1") ? e.props.at("bus1") : "")),
                        b2 = find(BusName(e.props.count("bus2") ? e.props.at("bus2") : ""));
      if (b1.empty() || b2.empty())
        throw Error(e.where + ": line." + e.name + " needs bus1 and bus2");
      if (b1 == b2) {
        ++dropped_self;
        continue;
      }
      const Element* code = nullptr;
      if (e.props.count("linecode")) {
        auto it = codes.find(Lower(e.props.at("linecode")));
        if (it == codes.end())
          throw Error(e.where + ": line." + e.name + " names linecode " + e.props.at("linecode") +
                      ", which is not defined");
        code = it->second;
      }
      // Series z1 and shunt c1 per unit length of `src`'s unit.
      auto sequence = [&](const Element& src, double* r1, double* x1, double* c1) {
        const size_t n = Count(src, "nphases", double(Count(e, "phases", 3)));
        if (src.props.count("rmatrix")) {
          *r1 = Sequence(MatrixProp(src, "rmatrix", n), n);
          *x1 = src.props.count("xmatrix") ? Sequence(MatrixProp(src, "xmatrix", n), n) : 0;
          *c1 = src.props.count("cmatrix") ? Sequence(MatrixProp(src, "cmatrix", n), n) : 0;
        } else {
          *r1 = Number(src, "r1", 0.058);
          *x1 = Number(src, "x1", 0.1206);
          *c1 = Number(src, "c1", 3.4);
        }
      };
      double r1 = 0, x1 = 0, c1 = 0;
      sequence(code ? *code : e, &r1, &x1, &c1);
      std::string geometry_units;  // a geometry line: r1, x1 in Ω per metre
      if (e.props.count("geometry")) {
        auto g = geometries.find(Lower(e.props.at("geometry")));
        if (g == geometries.end())
          throw Error(e.where + ": line." + e.name + " names geometry " + e.props.at("geometry") +
                      ", which is not defined");
        const Element& geo = *g->second;
        const size_t nconds = Count(geo, "nconds", 0, true),
                     nph = Count(geo, "nphases", double(nconds));
        if (nph > nconds)
          throw Error(geo.where + ": linegeometry." + geo.name + ": nphases = " +
                      std::to_string(nph) + " exceeds nconds = " + std::to_string(nconds));
        std::vector<Conductor> conds(nconds);
        for (size_t k = 0; k < nconds; ++k) {
          const std::string n = std::to_string(k + 1);
          if (!geo.props.count("wire" + n))
            throw Error(geo.where + ": linegeometry." + geo.name + " has no wire for cond=" + n);
          auto w = wires.find(Lower(geo.props.at("wire" + n)));
          if (w == wires.end())
            throw Error(geo.where + ": linegeometry." + geo.name + " names wiredata " +
                        geo.props.at("wire" + n) + ", which is not defined");
          const Element& wd = *w->second;
          const double pos = UnitMetres(
              geo.props.count("units" + n) ? geo.props.at("units" + n) : "ft", geo.where);
          conds[k].x_m = Number(geo, "x" + n, 0) * pos;
          conds[k].h_m = Number(geo, "h" + n, 0, true) * pos;
          const double gmr_unit =
              UnitMetres(wd.props.count("gmrunits") ? wd.props.at("gmrunits") : "ft", wd.where);
          const double r_unit =
              UnitMetres(wd.props.count("runits") ? wd.props.at("runits") : "mi", wd.where);
          conds[k].gmr_m = Number(wd, "gmrac", 0, true) * gmr_unit;
          conds[k].r_ohm_per_m = Number(wd, "rac", 0, true) / r_unit;
        }
        const std::vector<std::complex<double>> z =
            PhaseImpedance(conds, nph, omega / (2 * M_PI), Number(e, "rho", 100));
        std::vector<double> re(z.size()), im(z.size());
        for (size_t k = 0; k < z.size(); ++k) re[k] = z[k].real(), im[k] = z[k].imag();
        r1 = Sequence(re, nph);
        x1 = Sequence(im, nph);
        c1 = 0;
        geometry_units = "m";
        ++geometry_lines;
      }
      const std::string code_units = !geometry_units.empty()              ? geometry_units
                                     : code && code->props.count("units") ? code->props.at("units")
                                                                          : "none";
      const std::string line_units = e.props.count("units") ? e.props.at("units") : "none";
      double length = Number(e, "length", 1.0);
      const double cu = UnitMetres(code_units, code ? code->where : e.where),
                   lu = UnitMetres(line_units, e.where);
      if (cu > 0 && lu > 0) length *= lu / cu;  // into the code's unit
      if (!(x1 * length > 0))
        throw Error(e.where + ": line." + e.name + " has x = " + std::to_string(x1 * length) +
                    " Ω (kron needs x > 0)");
      // A line on k of the three phases carries its load's current on k conductors; in
      // the balanced equivalent (loads summed over the phases) the same voltage drop
      // needs 3/k times its impedance. Elements between the same two buses (the phases
      // of one run, say) are in parallel.
      const double k = double(std::min<size_t>(3, Phases(e.props.at("bus1"), e.where).size()));
      const std::complex<double> z = std::complex<double>(r1, x1) * length * 3.0 / k;
      const double b = omega * c1 * 1e-9 * length * k / 3.0;
      auto key = std::minmax(b1, b2);
      if (auto it = between.find({key.first, key.second});
          it != between.end() && it->second.second) {
        for (Ohmic& o : ohmic)
          if (o.line == it->second.first) {
            const std::complex<double> zp = 1.0 / (1.0 / std::complex<double>(o.r, o.x) + 1.0 / z);
            o.r = zp.real(), o.x = zp.imag(), o.b += b;
          }
        ++phase_runs;
        continue;
      }
      between[{key.first, key.second}] = {net.lines.size(), true};
      Line l;
      l.from = bus(b1);
      l.to = bus(b2);
      ohmic.push_back({net.lines.size(), z.real(), z.imag(), b});
      ratio.emplace_back(net.lines.size(), 1.0);
      net.lines.push_back(std::move(l));
    } else if (e.type == "reactor") {
      if (!e.props.count("bus1") || !e.props.count("bus2"))
        throw Error(e.where + ": reactor." + e.name +
                    " needs bus1 and bus2 (a shunt reactor is not read)");
      const std::string a = BusName(e.props.at("bus1")), b = BusName(e.props.at("bus2"));
      if (upstream.count(a) || upstream.count(b) || find(a) == find(b)) continue;
      Line l;
      l.from = bus(a);
      l.to = bus(b);
      const double x = Number(e, "x", 0, true);
      if (!(x > 0)) throw Error(e.where + ": reactor." + e.name + " needs x > 0");
      ohmic.push_back({net.lines.size(), Number(e, "r", 0), x, 0.0});
      ratio.emplace_back(net.lines.size(), 1.0);
      net.lines.push_back(std::move(l));
    }
  }
  // Transformers after the lines, in file order.
  for (const Element& e : els) {
    if (e.type == "transformer") {
      const std::vector<Winding> w = windings(e);
      if (upstream.count(w[0].bus) || upstream.count(w[1].bus) || regulated.count(e.name)) continue;
      const double kva = w[0].kva > 0 ? w[0].kva : 1000;
      const double scale = sbase_mva / (kva / 1000.0);
      const std::complex<double> z((w[0].r_pct + w[1].r_pct) / 100 * scale,
                                   Number(e, "xhl", 7) / 100 * scale);
      const std::string t1 = find(w[0].bus), t2 = find(w[1].bus);
      const auto key = std::minmax(t1, t2);  // references to t1, t2
      if (auto it = between.find({key.first, key.second});
          it != between.end() && !it->second.second) {
        // A bank of single-phase units between the same buses: in parallel.
        Line& bank = net.lines[it->second.first];
        const std::complex<double> zp =
            1.0 / (1.0 / std::complex<double>(bank.r, bank.x) + 1.0 / z);
        bank.r = zp.real(), bank.x = zp.imag();
        ++banked;
        continue;
      }
      between[{key.first, key.second}] = {net.lines.size(), false};
      Line l;
      l.from = bus(w[0].bus);
      l.to = bus(w[1].bus);
      l.r = z.real();
      l.x = z.imag();
      ratio.emplace_back(net.lines.size(), w[0].kv > 0 && w[1].kv > 0 ? w[1].kv / w[0].kv : 1.0);
      net.lines.push_back(std::move(l));
      if (++kept_transformers <= 3 && report)
        report->notes.push_back(e.where + ": transformer." + e.name + " kept as a branch " +
                                net.buses[net.lines.back().from].id + "–" +
                                net.buses[net.lines.back().to].id + " (ideal ratio)");
    }
  }
  // Voltage levels: from the head, across lines unchanged, across transformers by ratio.
  std::vector<double> kv(net.buses.size(), 0.0);
  std::vector<std::vector<std::pair<size_t, double>>> adj(net.buses.size());
  for (const auto& [l, k] : ratio) {
    adj[net.lines[l].from].emplace_back(net.lines[l].to, k);
    adj[net.lines[l].to].emplace_back(net.lines[l].from, 1.0 / k);
  }
  for (size_t start = 0; start < net.buses.size(); ++start) {
    if (kv[start] > 0) continue;
    kv[start] = vbase_kv;  // the head first (bus 0), then any island
    std::vector<size_t> stack{start};
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      for (const auto& [w, k] : adj[v])
        if (kv[w] == 0) kv[w] = kv[v] * k, stack.push_back(w);
    }
  }
  for (const Ohmic& o : ohmic) {
    Line& l = net.lines[o.line];
    const double zbase = kv[l.from] * kv[l.from] / sbase_mva;
    l.r = o.r / zbase;
    l.x = o.x / zbase;
    l.extra.emplace_back("b", o.b * zbase);
    if (kv[l.from] != vbase_kv) l.extra.emplace_back("base_kv", kv[l.from]);
  }
  std::map<std::string, const Element*> shapes;
  for (const Element& e : els)
    if (e.type == "loadshape") shapes[e.name] = &e;
  std::map<std::string, long> shape_index;
  size_t shaped = 0;
  for (const Element& e : els) {
    if (e.type != "load") continue;
    if (!e.props.count("bus1")) throw Error(e.where + ": load." + e.name + " needs bus1");
    Bus& b = net.buses[bus(BusName(e.props.at("bus1")))];
    const char* key = e.props.count("daily") ? "daily" : e.props.count("yearly") ? "yearly" : "";
    long shape = -1;
    if (*key) {
      const std::string name = Lower(e.props.at(key));
      auto it = shapes.find(name);
      if (it == shapes.end())
        throw Error(e.where + ": load." + e.name + ": " + key + " = " + name +
                    " names no LoadShape defined before");
      auto [at, added] = shape_index.try_emplace(name, long(net.load_shapes.size()));
      if (added) net.load_shapes.push_back(ReadLoadShape(*it->second));
      shape = at->second, ++shaped;
    }
    if (b.p_load != 0 && shape != b.load_shape)
      warn(e.where + ": load." + e.name + " shares bus " + b.id +
           " with a load of another shape: the bus's load follows the first");
    else
      b.load_shape = shape;
    const double p = Number(e, "kw", 0, true);
    double q = Number(e, "kvar", std::nan(""));
    if (std::isnan(q)) {
      const double pf = Number(e, "pf", 0.88);
      q = p * std::tan(std::acos(std::fabs(pf))) * (pf < 0 ? -1 : 1);
    }
    b.p_load += p / 1000 / sbase_mva;
    b.q_load += q / 1000 / sbase_mva;
  }
  if (geometry_lines && report)
    report->notes.push_back(path + ": " + std::to_string(geometry_lines) +
                            " line(s) from conductor geometry: modified Carson equations (earth "
                            "resistivity 100 Ω·m unless rho= is given), charging ignored");
  if (phase_runs && report)
    report->notes.push_back(
        path + ": " + std::to_string(phase_runs) +
        " single-phase line(s) joined to the other phases of their run (one branch)");
  if (dropped_self && report)
    report->notes.push_back(path + ": " + std::to_string(dropped_self) +
                            " line(s) joining a bus to itself after the merges dropped (the "
                            "switches themselves, regulator jumpers)");
  if (kept_transformers > 3 && report)
    report->notes.push_back(path + ": " + std::to_string(kept_transformers) +
                            " transformers kept as branches in all (ideal ratio)");
  if (shaped && report)
    report->notes.push_back(path + ": " + std::to_string(shaped) + " load(s) follow " +
                            std::to_string(net.load_shapes.size()) +
                            " load shape(s) (daily=, else yearly=)");
  std::vector<std::string> merge_warnings;
  if (const size_t n = ContractTinyBranches(&net, 1e-6, &merge_warnings); n && report)
    report->notes.push_back(path + ": " + std::to_string(n) +
                            " branch(es) with |z| < 1e-6 pu (busbars, connectors) taken as ideal: "
                            "buses merged");
  for (const std::string& w : merge_warnings) warn(path + ": " + w);
  warn(path +
       ": reduced to a balanced positive-sequence equivalent: phase unbalance, sequence coupling, "
       "load models (Z, I) and regulator taps are not represented");
  return net;
}

}  // namespace kron
