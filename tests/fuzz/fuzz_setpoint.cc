// Fuzz harness: the setpoint CSV of kron dispatch --setpoint, on the IEEE 37 feeder.
#include "fuzz_input.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kron::Network net = kron::ReadAnyNetwork(KRON_FUZZ_IEEE37);
  const std::string path =
      kron::fuzz::Write("setpoint.csv", std::string(reinterpret_cast<const char*>(data), size));
  try {
    kron::ReadSetpoint(path, net);
  } catch (const kron::Error&) {
  }
  return 0;
}
