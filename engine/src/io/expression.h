// Parameter rules: arithmetic expressions over named values, e.g. "rating / 3.77" or
// "-p_load". Grammar: expr = term {(+|-) term}; term = unary {(*|/) unary};
// unary = [-|+] unary | number | name | '(' expr ')'.
#ifndef KRON_ENGINE_SRC_IO_EXPRESSION_H_
#define KRON_ENGINE_SRC_IO_EXPRESSION_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace kron::io {

class Expression {
 public:
  /// Parse `text`; throws Error naming `where` on a syntax error.
  Expression(const std::string& text, const std::string& where);
  /// Evaluate with `lookup` resolving names (returns false for an unknown name, which
  /// is reported as an Error naming `where` and the name).
  double Evaluate(const std::function<bool(const std::string&, double*)>& lookup) const;
  const std::string& text() const { return text_; }

  struct Node;  // the parse tree, defined in expression.cc

 private:
  std::string text_, where_;
  std::shared_ptr<const Node> root_;
};

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_EXPRESSION_H_
