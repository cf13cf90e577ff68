#include "signal_stop.h"

#include <csignal>

namespace kron::cli {
namespace {

volatile std::sig_atomic_t received = 0;
struct sigaction previous_int, previous_term;

void Handle(int sig) { received = sig; }

}  // namespace

SignalStop::SignalStop() {
  received = 0;
  struct sigaction action {};
  action.sa_handler = &Handle;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

SignalStop::~SignalStop() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

bool SignalStop::Interrupted() const { return received != 0; }
int SignalStop::signal() const { return received; }

}  // namespace kron::cli
