// A parameter rule of a scenario, ready to evaluate per bus: an expression over the bus's
// attributes, or a table of one value per bus id.
#ifndef KRON_ENGINE_SRC_IO_PARAM_RULE_H_
#define KRON_ENGINE_SRC_IO_PARAM_RULE_H_

#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "expression.h"
#include "kron/engine/network.h"
#include "kron/engine/scenario.h"

namespace kron::io {

/// The names a per-bus rule may use: the bus's attributes, and the network totals
/// total_load (Σ p_load) and total_rating (Σ rating), computed once.
class BusNames {
 public:
  explicit BusNames(const Network& net) : load_(net.TotalLoad()), rating_(net.TotalRating()) {}
  bool Find(const Bus& bus, const std::string& name, double* value) const;

 private:
  double load_, rating_;
};

class RuleValue {
 public:
  /// Throws Error naming the rule's file:line on a syntax error or a repeated bus id.
  explicit RuleValue(const ParamRule& rule);
  /// The value at bus `id`; `lookup` resolves the expression's names. Throws Error when
  /// the table has no entry for `id`.
  double At(const std::string& id,
            const std::function<bool(const std::string&, double*)>& lookup) const;
  /// Whether the rule is a table of values per bus (not an expression).
  bool table() const { return !expression_; }
  /// Throws Error when the table names a bus outside `ids` (the buses it applies to).
  void RequireWithin(const std::vector<std::string>& ids, const std::string& what) const;

 private:
  const ParamRule& rule_;
  std::optional<Expression> expression_;
  std::unordered_map<std::string, double> table_;
};

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_PARAM_RULE_H_
