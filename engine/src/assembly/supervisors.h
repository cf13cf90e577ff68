// Supervisor nodes: models with a discrete step (the ABI 1.2 [event] callback), such as
// tertiary control. Each runs when the study is built (t = 0) and every period after;
// what it returns for its targets is written into the parameters of that name of the
// other nodes at its bus.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_SUPERVISORS_H_
#define KRON_ENGINE_SRC_ASSEMBLY_SUPERVISORS_H_

#include <string>
#include <vector>

#include "kron/engine/context.h"

namespace kron::assembly {

class Supervisors {
 public:
  /// Finds the supervisor blocks; throws Error when a target names a parameter no other
  /// node at the bus has, or the instances of one block disagree on the period.
  explicit Supervisors(const Context& initial);
  bool empty() const { return blocks_.empty(); }
  /// The first time after t at which a supervisor runs (HUGE_VAL: none).
  double Next(double t) const;
  /// Run the supervisors due at t (every one at t = 0) on the state y, y' of `context`,
  /// whose parameters they set; true when a parameter changed. Throws Error naming the
  /// model, bus and value on a refusal.
  bool Run(Context& context, double t, const double* y, const double* yp) const;

 private:
  struct Block {
    size_t index;   // into System::nodes()
    double period;  // s; <= 0: at t = 0 only
  };
  std::vector<Block> blocks_;
};

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_SUPERVISORS_H_
