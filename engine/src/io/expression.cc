#include "expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "kron/engine/error.h"

namespace kron::io {

struct Expression::Node {
  char op = 0;  // 'n' number, 'v' name, '~' negate, or + - * /
  double number = 0;
  std::string name;
  std::shared_ptr<const Node> a, b;
  int depth = 1;  // of the tree below, bounded by kMaxDepth
};

namespace {

using NodePtr = std::shared_ptr<const Expression::Node>;

// Parsing, evaluating and freeing a tree recurse over its depth: a rule nested deeper
// (parentheses, signs, a chain of terms) is refused before the stack could run out.
constexpr int kMaxDepth = 1000;

class Parser {
 public:
  Parser(const std::string& s, const std::string& where) : s_(s), where_(where) {}
  NodePtr Parse() {
    NodePtr n = Sum();
    Skip();
    if (i_ != s_.size()) Fail("unexpected '" + s_.substr(i_, 1) + "'");
    return n;
  }

 private:
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  [[noreturn]] void Fail(const std::string& what) {
    throw Error(where_ + ": bad expression \"" + s_ + "\" at column " + std::to_string(i_ + 1) +
                ": " + what);
  }
  NodePtr Make(char op, NodePtr a, NodePtr b) {
    auto n = std::make_shared<Expression::Node>();
    n->op = op;
    n->depth = 1 + std::max(a ? a->depth : 0, b ? b->depth : 0);
    if (n->depth > kMaxDepth) TooDeep();
    n->a = std::move(a);
    n->b = std::move(b);
    return n;
  }
  [[noreturn]] void TooDeep() {
    throw Error(where_ + ": bad expression (" + std::to_string(s_.size()) +
                " characters): nested or chained deeper than " + std::to_string(kMaxDepth) +
                " levels (parentheses, signs or terms)");
  }
  NodePtr Sum() {
    NodePtr n = Product();
    for (Skip(); i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-'); Skip()) {
      const char op = s_[i_++];
      n = Make(op, n, Product());
    }
    return n;
  }
  NodePtr Product() {
    NodePtr n = Unary();
    for (Skip(); i_ < s_.size() && (s_[i_] == '*' || s_[i_] == '/'); Skip()) {
      const char op = s_[i_++];
      n = Make(op, n, Unary());
    }
    return n;
  }
  NodePtr Unary() {
    Skip();
    if (i_ >= s_.size()) Fail("expression ends too early");
    const char c = s_[i_];
    if (c == '-' || c == '+' || c == '(') {
      if (++nesting_ > kMaxDepth) TooDeep();
    }
    if (c == '-' || c == '+') {
      ++i_;
      NodePtr u = Unary();
      --nesting_;
      return c == '-' ? Make('~', u, nullptr) : u;
    }
    if (c == '(') {
      ++i_;
      NodePtr n = Sum();
      --nesting_;
      Skip();
      if (i_ >= s_.size() || s_[i_] != ')') Fail("missing ')'");
      ++i_;
      return n;
    }
    auto n = std::make_shared<Expression::Node>();
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      n->op = 'n';
      const auto [end, ec] = std::from_chars(s_.c_str() + i_, s_.c_str() + s_.size(), n->number);
      if (ec != std::errc() || !std::isfinite(n->number))
        Fail("'" + s_.substr(i_, size_t(end - (s_.c_str() + i_)) + 1) + "' is not a finite number");
      i_ = static_cast<size_t>(end - s_.c_str());
      return n;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      n->op = 'v';
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
        n->name += s_[i_++];
      return n;
    }
    Fail("unexpected '" + std::string(1, c) + "'");
  }

  const std::string& s_;
  const std::string& where_;
  size_t i_ = 0;
  int nesting_ = 0;  // signs and parentheses open above the current position
};

double Eval(const Expression::Node& n,
            const std::function<bool(const std::string&, double*)>& lookup, const std::string& text,
            const std::string& where) {
  switch (n.op) {
    case 'n':
      return n.number;
    case 'v': {
      double v;
      if (!lookup(n.name, &v))
        throw Error(where + ": expression \"" + text + "\" uses unknown name '" + n.name + "'");
      return v;
    }
    case '~':
      return -Eval(*n.a, lookup, text, where);
    case '+':
      return Eval(*n.a, lookup, text, where) + Eval(*n.b, lookup, text, where);
    case '-':
      return Eval(*n.a, lookup, text, where) - Eval(*n.b, lookup, text, where);
    case '*':
      return Eval(*n.a, lookup, text, where) * Eval(*n.b, lookup, text, where);
    default:
      return Eval(*n.a, lookup, text, where) / Eval(*n.b, lookup, text, where);
  }
}

}  // namespace

Expression::Expression(const std::string& text, const std::string& where)
    : text_(text), where_(where), root_(Parser(text_, where_).Parse()) {}

double Expression::Evaluate(const std::function<bool(const std::string&, double*)>& lookup) const {
  return Eval(*root_, lookup, text_, where_);
}

}  // namespace kron::io
