// Numbers in messages: six significant digits.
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

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_NUMBER_H_
