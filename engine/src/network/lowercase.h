// ASCII lower case, for the case-insensitive keys and extensions of foreign formats.
#ifndef KRON_ENGINE_SRC_NETWORK_LOWERCASE_H_
#define KRON_ENGINE_SRC_NETWORK_LOWERCASE_H_

#include <cctype>
#include <string>

namespace kron {

inline std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace kron

#endif  // KRON_ENGINE_SRC_NETWORK_LOWERCASE_H_
