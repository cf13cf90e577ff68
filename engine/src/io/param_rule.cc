#include "param_rule.h"

#include <unordered_set>

#include "kron/engine/error.h"

namespace kron::io {

bool BusNames::Find(const Bus& bus, const std::string& name, double* value) const {
  if (name == "total_load") return *value = load_, true;
  if (name == "total_rating") return *value = rating_, true;
  return FindAttribute(bus, name, value);
}

RuleValue::RuleValue(const ParamRule& rule) : rule_(rule) {
  if (rule.per_bus.empty()) {
    expression_.emplace(rule.expression, rule.where);
    return;
  }
  for (const auto& [id, v] : rule.per_bus)
    if (!table_.emplace(id, v).second)
      throw Error(rule.where + ": parameter '" + rule.name + "' lists bus '" + id + "' twice");
}

double RuleValue::At(const std::string& id,
                     const std::function<bool(const std::string&, double*)>& lookup) const {
  if (expression_) return expression_->Evaluate(lookup);
  auto it = table_.find(id);
  if (it == table_.end())
    throw Error(rule_.where + ": the table of parameter '" + rule_.name + "' has no value for bus '" +
                id + "'");
  return it->second;
}

void RuleValue::RequireWithin(const std::vector<std::string>& ids, const std::string& what) const {
  if (expression_) return;
  const std::unordered_set<std::string> known(ids.begin(), ids.end());
  for (const auto& [id, v] : rule_.per_bus)
    if (!known.count(id))
      throw Error(rule_.where + ": the table of parameter '" + rule_.name + "' names bus '" + id +
                  "', which " + what + " does not select");
}

}  // namespace kron::io
