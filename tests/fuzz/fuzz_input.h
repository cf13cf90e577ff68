// For the fuzz harnesses: the fuzzer's bytes as files in a folder of this process's own,
// for the readers that take paths. Every refusal is a kron::Error, which a harness
// catches: anything else (a crash, a sanitizer report, another exception, a timeout) is
// a finding.
#ifndef KRON_TESTS_FUZZ_FUZZ_INPUT_H_
#define KRON_TESTS_FUZZ_FUZZ_INPUT_H_

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace kron::fuzz {

/// A folder under the temp dir, the same for every input of one process.
inline const std::filesystem::path& Folder() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("kron_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Write `text` to `name` in Folder(); returns its path.
inline std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (Folder() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

/// The input cut at each line "#---" into up to `n` files, named `stem`0`ext`, ...: a
/// Redirect or Compile among them finds the others. Returns the first one's path.
inline std::string WriteParts(const uint8_t* data, size_t size, const std::string& stem,
                              const std::string& ext, size_t n = 3) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  for (size_t at; parts.size() + 1 < n && (at = text.find("\n#---\n")) != std::string::npos;) {
    parts.push_back(text.substr(0, at + 1));
    text.erase(0, at + 6);
  }
  parts.push_back(text);
  for (size_t i = parts.size(); i < n; ++i) parts.emplace_back();  // no stale files
  for (size_t i = 0; i < n; ++i) Write(stem + std::to_string(i) + ext, parts[i]);
  return (Folder() / (stem + "0" + ext)).string();
}

}  // namespace kron::fuzz

#endif  // KRON_TESTS_FUZZ_FUZZ_INPUT_H_
