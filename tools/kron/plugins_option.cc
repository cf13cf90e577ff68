// --plugin FILE: a library the user named must load, on every command.
#include <string>
#include <vector>

#include "commands.h"
#include "kron/engine/error.h"

namespace kron::cli {

std::vector<LoadFailure> LoadPlugins(PluginRegistry& registry, const Common& c) {
  registry.LoadDefault(c.plugins);
  std::vector<LoadFailure> named;
  for (const LoadFailure& f : registry.failures())
    for (const std::string& p : c.plugins)
      if (f.path == p) named.push_back(f);
  return named;
}

void RequirePlugins(PluginRegistry& registry, const Common& c) {
  const std::vector<LoadFailure> failed = LoadPlugins(registry, c);
  if (!failed.empty())
    throw Error("--plugin " + failed[0].path + ": cannot load the plugin: " + failed[0].reason);
}

}  // namespace kron::cli
