// Must not compile: floor has no useful derivative, and the SDK says so (ctest checks the
// compiler's message, tests/CMakeLists.txt).
#include "kron/sdk/dual.h"

int main() {
  const kron::sdk::Dual<1> x = kron::sdk::Dual<1>::Seed(1.5, 0);
  return int(floor(x).v);
}
