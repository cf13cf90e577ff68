// SIGINT and SIGTERM during kron simulate: the run stops at its next step, as interrupted,
// with the rows so far and summary.json written (exit 130 or 143).
#ifndef KRON_TOOLS_KRON_SIGNAL_STOP_H_
#define KRON_TOOLS_KRON_SIGNAL_STOP_H_

#include "kron/engine/observer.h"

namespace kron::cli {

class SignalStop : public Observer {
 public:
  SignalStop();   // installs the handlers
  ~SignalStop();  // restores the previous ones
  bool Interrupted() const override;
  int signal() const;  // the signal received (0: none)
};

}  // namespace kron::cli

#endif  // KRON_TOOLS_KRON_SIGNAL_STOP_H_
