/// @file
/// The one exception type of the engine's public API.
#ifndef KRON_ENGINE_ERROR_H_
#define KRON_ENGINE_ERROR_H_

#include <stdexcept>
#include <string>

namespace kron {

/// A refused input or a failed computation. what() names the file, line or element
/// and says what is wrong, ready to print for a user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace kron

#endif  // KRON_ENGINE_ERROR_H_
