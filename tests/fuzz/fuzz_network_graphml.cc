// Fuzz harness: the network reader for .graphml files (ReadAnyNetwork), with the checks every
// network gets (CheckNetwork).
#include "fuzz_input.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = kron::fuzz::WriteParts(data, size, "net", ".graphml");
  try {
    kron::ImportReport report;
    kron::Network net = kron::ReadAnyNetwork(path, &report);
    kron::CheckNetwork(net);
  } catch (const kron::Error&) {
  }
  return 0;
}
