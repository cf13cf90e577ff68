// Fuzz harness: the parameter rules (expressions over bus attributes), parsed and
// evaluated with every name bound to 1.5.
#include "fuzz_input.h"
#include "io/expression.h"
#include "kron/engine/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const kron::io::Expression e(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
    e.Evaluate([](const std::string&, double* v) { return *v = 1.5, true; });
  } catch (const kron::Error&) {
  }
  return 0;
}
