#include "matlab_subset.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "kron/engine/error.h"

namespace kron::matlab {
namespace {

// MATPOWER's column-index functions: their outputs, in order, with their values.
const std::map<std::string, std::vector<std::pair<const char*, double>>>& IndexFunctions() {
  static const std::map<std::string, std::vector<std::pair<const char*, double>>> f = {
      {"idx_bus", {{"PQ", 1},       {"PV", 2},    {"REF", 3},    {"NONE", 4},     {"BUS_I", 1},
                   {"BUS_TYPE", 2}, {"PD", 3},    {"QD", 4},     {"GS", 5},       {"BS", 6},
                   {"BUS_AREA", 7}, {"VM", 8},    {"VA", 9},     {"BASE_KV", 10}, {"ZONE", 11},
                   {"VMAX", 12},    {"VMIN", 13}, {"LAM_P", 14}, {"LAM_Q", 15},   {"MU_VMAX", 16},
                   {"MU_VMIN", 17}}},
      {"idx_brch",
       {{"F_BUS", 1},      {"T_BUS", 2},  {"BR_R", 3},    {"BR_X", 4},    {"BR_B", 5},
        {"RATE_A", 6},     {"RATE_B", 7}, {"RATE_C", 8},  {"TAP", 9},     {"SHIFT", 10},
        {"BR_STATUS", 11}, {"PF", 14},    {"QF", 15},     {"PT", 16},     {"QT", 17},
        {"MU_SF", 18},     {"MU_ST", 19}, {"ANGMIN", 12}, {"ANGMAX", 13}, {"MU_ANGMIN", 20},
        {"MU_ANGMAX", 21}}},
      {"idx_gen",
       {{"GEN_BUS", 1}, {"PG", 2},        {"QG", 3},         {"QMAX", 4},     {"QMIN", 5},
        {"VG", 6},      {"MBASE", 7},     {"GEN_STATUS", 8}, {"PMAX", 9},     {"PMIN", 10},
        {"PC1", 11},    {"PC2", 12},      {"QC1MIN", 13},    {"QC1MAX", 14},  {"QC2MIN", 15},
        {"QC2MAX", 16}, {"RAMP_AGC", 17}, {"RAMP_10", 18},   {"RAMP_30", 19}, {"RAMP_Q", 20},
        {"APF", 21},    {"MU_PMAX", 22},  {"MU_PMIN", 23},   {"MU_QMAX", 24}, {"MU_QMIN", 25}}},
      {"idx_cost",
       {{"PW_LINEAR", 1},
        {"POLYNOMIAL", 2},
        {"MODEL", 1},
        {"STARTUP", 2},
        {"SHUTDOWN", 3},
        {"NCOST", 4},
        {"COST", 5}}},
  };
  return f;
}

Matrix Scalar(double x) { return Matrix{1, 1, {x}}; }

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

class Interpreter {
 public:
  Interpreter(Script* script, std::string where) : s_(script), where_(std::move(where)) {}

  void Statement(const std::string& text) {
    const std::string t = Trim(text);
    if (t.empty()) return;
    if (t.rfind("function", 0) == 0) {
      const size_t eq = t.find('=');
      if (eq == std::string::npos) Fail("a function line without '= NAME'");
      s_->function_name = Trim(t.substr(eq + 1));
      return;
    }
    const size_t eq = TopLevel(t, '=');
    if (eq == std::string::npos) Fail("cannot follow this statement (no assignment): " + t);
    const std::string lhs = Trim(t.substr(0, eq)), rhs = Trim(t.substr(eq + 1));
    if (lhs.front() == '[') return MultiAssign(lhs, rhs);
    if (lhs.rfind("mpc.", 0) == 0) {
      size_t p = 4;
      const std::string field = Identifier(lhs, &p);
      if (p == lhs.size()) {
        if (!rhs.empty() && rhs.front() == '[') return void(s_->fields[field] = MatrixLiteral(rhs));
        if (!rhs.empty() && rhs.front() == '{') return;  // a cell array (names): not used
        if (!rhs.empty() && rhs.front() == '\'')
          return void(s_->strings[field] = StringLiteral(rhs));
        s_->fields[field] = Evaluate(rhs);
        return;
      }
      if (lhs[p] != '(') Fail("cannot follow this statement: " + t);
      return PartAssign(field, lhs.substr(p), rhs);
    }
    size_t p = 0;
    const std::string name = Identifier(lhs, &p);
    if (p != lhs.size()) Fail("cannot follow this statement: " + t);
    vars_[name] = Evaluate(rhs);
    s_->statements.emplace_back(line_, t);
  }

  void set_where(const std::string& path, int line) {
    where_ = path + ":" + std::to_string(line);
    line_ = line;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { throw Error(where_ + ": " + what); }

  // Position of `c` outside brackets and quotes, or npos.
  static size_t TopLevel(const std::string& s, char c) {
    int depth = 0;
    bool quote = false;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '\'') quote = !quote;
      if (quote) continue;
      if (s[i] == '(' || s[i] == '[' || s[i] == '{') ++depth;
      if (s[i] == ')' || s[i] == ']' || s[i] == '}') --depth;
      if (depth == 0 && s[i] == c) return i;
    }
    return std::string::npos;
  }

  std::string Identifier(const std::string& s, size_t* p) const {
    const size_t a = *p;
    while (*p < s.size() && (std::isalnum(static_cast<unsigned char>(s[*p])) || s[*p] == '_')) ++*p;
    if (*p == a) Fail("expected a name in: " + s);
    return s.substr(a, *p - a);
  }

  std::string StringLiteral(const std::string& s) const {
    const size_t end = s.find('\'', 1);
    if (end == std::string::npos) Fail("unterminated string: " + s);
    return s.substr(1, end - 1);
  }

  void MultiAssign(const std::string& lhs, const std::string& rhs) {
    auto it = IndexFunctions().find(rhs);
    if (it == IndexFunctions().end()) Fail("cannot follow '[...] = " + rhs + "'");
    std::stringstream names(lhs.substr(1, lhs.find(']') - 1));
    size_t k = 0;
    for (std::string name; std::getline(names, name, ',');) {
      name = Trim(name);
      if (name.empty()) continue;
      if (k >= it->second.size())
        Fail(rhs + " has only " + std::to_string(it->second.size()) + " outputs");
      vars_[name] = Scalar(it->second[k++].second);
    }
  }

  // [ a b c; d e f ] with rows split by ';' or newline, entries by blanks or ','.
  Matrix MatrixLiteral(const std::string& text) {
    const size_t close = text.rfind(']');
    if (close == std::string::npos) Fail("a matrix without ']'");
    const std::string body = text.substr(1, close - 1);
    Matrix m;
    // Rows end at ';' or a newline; each newline moves the line messages name.
    std::vector<std::pair<int, std::string>> rows(1, {line_, ""});
    for (char c : body) {
      if (c == ';' || c == '\n')
        rows.emplace_back(rows.back().first + (c == '\n'), "");
      else
        rows.back().second += c;
    }
    const std::string saved_where = where_;
    for (const auto& [row_line, row] : rows) {
      where_ = where_.substr(0, where_.rfind(':') + 1) + std::to_string(row_line);
      std::vector<double> entries;
      std::string entry;
      int depth = 0;
      auto flush = [&] {
        if (Trim(entry).empty()) return entry.clear();
        const Matrix v = Evaluate(entry);
        if (!v.scalar()) Fail("a matrix entry must be a number: " + entry);
        entries.push_back(v.v[0]);
        entry.clear();
      };
      for (char c : row) {
        if (c == '(') ++depth;
        if (c == ')') --depth;
        if (depth == 0 && (c == ' ' || c == '\t' || c == ',' || c == '\r')) {
          flush();
        } else {
          entry += c;
        }
      }
      flush();
      if (entries.empty()) continue;
      if (m.cols == 0) m.cols = entries.size();
      if (entries.size() != m.cols)
        Fail("matrix row " + std::to_string(m.rows + 1) + " has " + std::to_string(entries.size()) +
             " entries, the first row " + std::to_string(m.cols));
      m.v.insert(m.v.end(), entries.begin(), entries.end());
      ++m.rows;
    }
    where_ = saved_where;
    return m;
  }

  // rows/cols of mpc.FIELD(rows, cols): ':' or an expression (scalar or vector), 1-based.
  std::vector<size_t> Indices(const std::string& spec, size_t extent) {
    std::vector<size_t> out;
    if (Trim(spec) == ":") {
      for (size_t i = 0; i < extent; ++i) out.push_back(i);
      return out;
    }
    const Matrix v = Evaluate(spec);
    for (double x : v.v) {
      if (x < 1 || x > double(extent) || x != std::floor(x))
        Fail("index " + std::to_string(x) + " is out of range 1.." + std::to_string(extent));
      out.push_back(size_t(x) - 1);
    }
    return out;
  }

  std::pair<std::vector<size_t>, std::vector<size_t>> Subscripts(const std::string& field,
                                                                 const std::string& args) {
    auto it = s_->fields.find(field);
    if (it == s_->fields.end()) Fail("mpc." + field + " is not defined");
    const std::string inner = args.substr(1, args.rfind(')') - 1);
    const size_t comma = TopLevel(inner, ',');
    if (comma == std::string::npos) Fail("mpc." + field + "(...) needs two subscripts");
    return {Indices(inner.substr(0, comma), it->second.rows),
            Indices(inner.substr(comma + 1), it->second.cols)};
  }

  void PartAssign(const std::string& field, const std::string& args, const std::string& rhs) {
    const auto [rows, cols] = Subscripts(field, args);
    const Matrix value = Evaluate(rhs);
    Matrix& m = s_->fields[field];
    if (!value.scalar() && (value.rows != rows.size() || value.cols != cols.size()))
      Fail("the right-hand side is " + std::to_string(value.rows) + " × " +
           std::to_string(value.cols) + ", the target " + std::to_string(rows.size()) + " × " +
           std::to_string(cols.size()));
    for (size_t i = 0; i < rows.size(); ++i)
      for (size_t j = 0; j < cols.size(); ++j)
        m.at(rows[i], cols[j]) = value.scalar() ? value.v[0] : value.at(i, j);
    s_->statements.emplace_back(line_, "mpc." + field + args + " = " + rhs);
  }

  // Expressions -------------------------------------------------------------------
  // Evaluation recurses over parentheses and signs: deeper than this is refused before
  // the stack could run out.
  static constexpr int kMaxDepth = 1000;
  struct Deeper {
    explicit Deeper(Interpreter* in) : in_(in) {
      if (++in_->depth_ > kMaxDepth)
        in_->Fail("nested deeper than " + std::to_string(kMaxDepth) +
                  " levels (parentheses or signs)");
    }
    ~Deeper() { --in_->depth_; }
    Interpreter* in_;
  };
  Matrix Evaluate(const std::string& text) {
    const Deeper deeper(this);
    const std::string saved = src_;
    const size_t saved_pos = pos_;
    src_ = text;
    pos_ = 0;
    Matrix v = Sum();
    Skip();
    if (pos_ != src_.size())
      Fail("cannot follow the expression '" + text + "' at '" + src_.substr(pos_) + "'");
    src_ = saved;
    pos_ = saved_pos;
    return v;
  }

  void Skip() {
    while (pos_ < src_.size() && std::isspace(static_cast<unsigned char>(src_[pos_]))) ++pos_;
  }
  bool Eat(const char* op) {
    Skip();
    const size_t n = std::strlen(op);
    if (src_.compare(pos_, n, op) != 0) return false;
    pos_ += n;
    return true;
  }

  Matrix Apply(const Matrix& a, const Matrix& b, char op, bool elementwise) {
    const bool as = a.scalar(), bs = b.scalar();
    if (!elementwise && (op == '*' || op == '/' || op == '^') && !as && !bs)
      Fail("matrix products are not supported: use .* ./ .^ or a scalar");
    if (!as && !bs && (a.rows != b.rows || a.cols != b.cols)) Fail("operands of different sizes");
    Matrix r = as ? b : a;
    for (size_t i = 0; i < r.v.size(); ++i) {
      const double x = as ? a.v[0] : a.v[i], y = bs ? b.v[0] : b.v[i];
      r.v[i] = op == '+'   ? x + y
               : op == '-' ? x - y
               : op == '*' ? x * y
               : op == '/' ? x / y
                           : std::pow(x, y);
    }
    return r;
  }

  Matrix Sum() {
    Matrix v = Product();
    for (;;) {
      if (Eat("+"))
        v = Apply(v, Product(), '+', true);
      else if (Eat("-"))
        v = Apply(v, Product(), '-', true);
      else
        return v;
    }
  }
  Matrix Product() {
    Matrix v = Unary();
    for (;;) {
      if (Eat(".*"))
        v = Apply(v, Unary(), '*', true);
      else if (Eat("./"))
        v = Apply(v, Unary(), '/', true);
      else if (Eat("*"))
        v = Apply(v, Unary(), '*', false);
      else if (Eat("/"))
        v = Apply(v, Unary(), '/', false);
      else
        return v;
    }
  }
  Matrix Unary() {
    const Deeper deeper(this);
    if (Eat("-")) return Apply(Scalar(0), Unary(), '-', true);
    if (Eat("+")) return Unary();
    Matrix v = Primary();
    if (Eat(".^")) return Apply(v, Unary(), '^', true);
    if (Eat("^")) return Apply(v, Unary(), '^', false);
    return v;
  }

  // The text up to the matching ')' (pos_ just after '(').
  std::string Parenthesized() {
    int depth = 1;
    const size_t a = pos_;
    while (pos_ < src_.size() && depth > 0) {
      if (src_[pos_] == '(') ++depth;
      if (src_[pos_] == ')') --depth;
      ++pos_;
    }
    if (depth != 0) Fail("unbalanced parentheses in '" + src_ + "'");
    return src_.substr(a, pos_ - 1 - a);
  }

  Matrix Primary() {
    Skip();
    if (pos_ >= src_.size()) Fail("an expression ends early: '" + src_ + "'");
    const char c = src_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = src_.c_str() + pos_;
      double x = 0;
      const auto [end, ec] = std::from_chars(begin, src_.c_str() + src_.size(), x);
      if (ec != std::errc() || !std::isfinite(x))
        Fail("not a finite number: '" + src_.substr(pos_, size_t(end - begin) + 1) + "'");
      pos_ += size_t(end - begin);
      return Scalar(x);
    }
    if (c == '(') {
      ++pos_;
      return Evaluate(Parenthesized());
    }
    if (c == '[') {
      const size_t close = src_.find(']', pos_);
      if (close == std::string::npos) Fail("a vector without ']'");
      Matrix row = MatrixLiteral(src_.substr(pos_, close - pos_ + 1));
      pos_ = close + 1;
      return row;
    }
    const std::string name = Identifier(src_, &pos_);
    if (name == "mpc") {
      if (!Eat(".")) Fail("expected mpc.FIELD");
      const std::string field = Identifier(src_, &pos_);
      auto it = s_->fields.find(field);
      if (it == s_->fields.end()) Fail("mpc." + field + " is not defined");
      if (!Eat("(")) return it->second;
      const std::string args = "(" + Parenthesized() + ")";
      const auto [rows, cols] = Subscripts(field, args);
      Matrix r{rows.size(), cols.size(), std::vector<double>(rows.size() * cols.size())};
      for (size_t i = 0; i < rows.size(); ++i)
        for (size_t j = 0; j < cols.size(); ++j) r.at(i, j) = it->second.at(rows[i], cols[j]);
      return r;
    }
    static const std::map<std::string, double (*)(double)> kFunctions = {{"sin", [](double x) { return std::sin(x); }},
                                                                         {"cos", [](double x) { return std::cos(x); }},
                                                                         {"tan", [](double x) { return std::tan(x); }},
                                                                         {"asin", [](double x) { return std::asin(x); }},
                                                                         {"acos", [](double x) { return std::acos(x); }},
                                                                         {"atan", [](double x) { return std::atan(x); }},
                                                                         {"sqrt", [](double x) { return std::sqrt(x); }},
                                                                         {"exp", [](double x) { return std::exp(x); }},
                                                                         {"log", [](double x) { return std::log(x); }},
                                                                         {"abs", [](double x) { return std::fabs(x); }}};
    if (auto f = kFunctions.find(name); f != kFunctions.end()) {
      if (!Eat("(")) Fail(name + " needs an argument");
      Matrix v = Evaluate(Parenthesized());
      for (double& x : v.v) x = f->second(x);
      return v;
    }
    if (name == "pi") return Scalar(M_PI);
    auto v = vars_.find(name);
    if (v == vars_.end())
      Fail("'" + name +
           "' is not defined (kron follows the common forms of MATPOWER case files only)");
    return v->second;
  }

  Script* s_;
  std::string where_;
  int line_ = 0;
  std::map<std::string, Matrix> vars_;
  std::string src_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Script Run(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the file");
  Script script;
  Interpreter interp(&script, path);
  // Split into statements: ';' or a newline outside brackets ends one; '%' starts a
  // comment; '...' continues the line.
  std::string statement;
  int depth = 0, start_line = 0, line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    bool quote = false, continued = false;
    std::string code;
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '\'') quote = !quote;
      if (!quote && line[i] == '%') break;
      if (!quote && line.compare(i, 3, "...") == 0) {
        code += ' ';
        continued = true;
        break;
      }
      code += line[i];
    }
    for (char c : code) {
      if (statement.find_first_not_of(" \t\r") == std::string::npos) start_line = line_no;
      if (c == '(' || c == '[' || c == '{') ++depth;
      if (c == ')' || c == ']' || c == '}') --depth;
      if (c == ';' && depth == 0) {
        interp.set_where(path, start_line);
        interp.Statement(statement);
        statement.clear();
        continue;
      }
      statement += c;
    }
    if (depth > 0 || continued) {
      statement += '\n';
      continue;
    }
    if (!statement.empty()) {
      interp.set_where(path, start_line);
      interp.Statement(statement);
      statement.clear();
    }
  }
  if (depth != 0)
    throw Error(path + ":" + std::to_string(start_line) +
                ": unbalanced brackets at the end of the file");
  return script;
}

}  // namespace kron::matlab
