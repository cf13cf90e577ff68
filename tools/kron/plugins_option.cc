// --plugin FILE: a library the user named must load, on every command; and the study
// every scenario command binds.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "kron/engine/error.h"
#include "kron/engine/scenario.h"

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

std::unique_ptr<Study> LoadStudy(const Common& c, const std::string& path, PluginRegistry& registry,
                                 bool print_plugin_log) {
  RequirePlugins(registry, c);
  std::unique_ptr<Study> study = Study::Build(ReadScenario(path), registry);
  for (const std::string& w : study->import_report().warnings)
    std::fprintf(stderr, "kron: warning: %s\n", w.c_str());
  for (const std::string& w :
       print_plugin_log ? study->bind_warnings() : std::vector<std::string>{})
    std::fprintf(stderr, "kron: warning: %s\n", w.c_str());
  return study;
}

}  // namespace kron::cli
