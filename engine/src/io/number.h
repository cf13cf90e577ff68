// Numbers in messages: six significant digits; numbers written to be read back: 17.
#ifndef KRON_ENGINE_SRC_IO_NUMBER_H_
#define KRON_ENGINE_SRC_IO_NUMBER_H_

#include <cstdio>
#include <string>

namespace kron::io {

inline std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Seventeen significant digits: a double written so that reading it back gives it bit for
/// bit (a parameter rule's number, a sweep's values and table cells).
inline std::string Exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_NUMBER_H_
