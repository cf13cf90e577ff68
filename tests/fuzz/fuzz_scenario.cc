// Fuzz harness: the scenario reader (TOML, kron-scenario/1), from text.
#include "fuzz_input.h"
#include "kron/engine/error.h"
#include "kron/engine/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    kron::ParseScenario(std::string(reinterpret_cast<const char*>(data), size),
                        kron::fuzz::Folder().string(), "fuzz.toml");
  } catch (const kron::Error&) {
  }
  return 0;
}
