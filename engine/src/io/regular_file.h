// Input paths are regular files: a directory, a device (/dev/zero, /dev/null), a pipe or
// a missing file is refused naming the path before anything reads it.
#ifndef KRON_ENGINE_SRC_IO_REGULAR_FILE_H_
#define KRON_ENGINE_SRC_IO_REGULAR_FILE_H_

#include <filesystem>
#include <string>

#include "kron/engine/error.h"

namespace kron::io {

/// Empty when `path` is a regular file (or a link to one); else why not.
inline std::string NotARegularFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return "no such file";
  if (std::filesystem::is_directory(status)) return "is a directory";
  if (!std::filesystem::is_regular_file(status))
    return "is not a regular file (a device, a pipe or a socket)";
  return "";
}

/// Throws Error "<path>: cannot open <what>: <why>" unless `path` is a regular file.
inline void RequireRegularFile(const std::string& path, const std::string& what) {
  const std::string why = NotARegularFile(path);
  if (!why.empty()) throw Error(path + ": cannot open " + what + ": " + why);
}

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_REGULAR_FILE_H_
