/// @file
/// Finds, checks and loads plugin libraries; holds every model type they provide.
///
/// Search order: the folders of KRON_PLUGIN_PATH (colon-separated), then the plugin
/// folder next to the engine's library (<libdir>/kron/plugins, both the build tree's and
/// the install's), then files given explicitly (--plugin FILE).
/// Failures are collected with their reason and never stop the other plugins.
#ifndef KRON_ENGINE_PLUGIN_REGISTRY_H_
#define KRON_ENGINE_PLUGIN_REGISTRY_H_

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kron/abi/kron_plugin.h"

namespace kron {

struct ModelInfo {
  const kron_model* model = nullptr;
  std::string library;  ///< file it came from
};

/// What plugins report through the host table (kron_host::log), for one study:
/// thread-safe; a message repeated is kept once, with its count.
class PluginLog {
 public:
  void Add(const std::string& model, int level, const std::string& message);
  /// How often each message has been logged so far (a mark for Warnings).
  std::vector<size_t> Counts() const;
  /// "kron.x.y: message" (" (×3)" when repeated), warnings only, in the order first seen:
  /// those logged since the mark `since` (Counts(); empty: from the start).
  std::vector<std::string> Warnings(const std::vector<size_t>& since = {}) const;
  /// Every message so far, info included ("info: kron.x.y: ...").
  std::vector<std::string> Messages() const;

 private:
  struct Entry {
    int level;
    std::string text;
    size_t count;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// A model type bound once (kron_model::bind), with the arrays of its layout copied into
/// the engine's struct layout, whatever ABI minor the plugin was built for (a plugin lays
/// out its arrays with its own struct sizes), and a discrete step offered as the
/// extension kron.events/1 read into the layout's event fields. The plugin logs into
/// `log` (may be null: messages dropped). Throws Error naming `where` when the plugin
/// refuses to bind or a table is missing or older than ABI 1.0.
class BoundModel {
 public:
  BoundModel(const kron_model& model, const std::string& where, PluginLog* log = nullptr);
  ~BoundModel();
  BoundModel(BoundModel&&) noexcept;
  BoundModel& operator=(BoundModel&&) noexcept;
  /// Valid as long as this object (its arrays live here).
  const kron_layout& layout() const { return layout_; }

 private:
  struct Arrays;
  std::unique_ptr<Arrays> arrays_;
  kron_layout layout_{};
};

struct LoadFailure {
  std::string path;
  std::string reason;
};

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// KRON_PLUGIN_PATH, then the engine's plugin folder, then `extra_files`.
  void LoadDefault(const std::vector<std::string>& extra_files = {});
  /// Every lib*.so in `dir` (sorted by name, for determinism).
  void LoadDirectory(const std::string& dir);
  /// One library. Returns false and records the reason on failure.
  bool LoadFile(const std::string& path);

  /// The model with this id, or nullptr.
  const ModelInfo* Find(const std::string& id) const;
  /// The model with this id; throws Error naming `context`, the id, and any load
  /// failures that might explain its absence.
  const kron_model& Require(const std::string& id, const std::string& context) const;

  const std::vector<ModelInfo>& models() const { return models_; }
  const std::vector<LoadFailure>& failures() const { return failures_; }

 private:
  struct Library;
  std::vector<std::unique_ptr<Library>> libraries_;
  std::vector<ModelInfo> models_;
  std::vector<LoadFailure> failures_;
  std::vector<std::string> loaded_paths_;
};

/// The plugin folder next to the engine's library: <libdir>/kron/plugins (build/lib in
/// the build tree, the install's library folder when installed), wherever the program
/// that loaded the engine is: the kron command, an embedding program, Python.
std::string EnginePluginDirectory();

/// What an output of a bound model is: "d/dt theta", "−p", "−D·z", "2·k·x" (its gain,
/// the parameter that multiplies it, and the variable or its derivative).
std::string OutputFormula(const kron_model& model, const kron_layout& layout,
                          const kron_output_spec& output);

/// What a model's parameters mean (extension kron.roles/1, or the ABI 1.2 names).
struct ModelRoleSummary {
  bool declared = false;           ///< by kron.roles/1; false: by name
  bool needs_connected_layer = false;
  std::vector<int> param_role;     ///< per parameter: its kron_role, or KRON_ROLE_NONE
};
ModelRoleSummary DescribeRoles(const kron_model& model);
/// "droop", "power setpoint", "rating", "cost", "voltage setpoint" ("none").
const char* RoleName(int role);

/// Reads the ABI note (".note.kron") from a plugin file without loading it.
/// Returns false with a reason when the file is not an ELF shared object or has no
/// note; otherwise sets *major and *minor.
bool ReadAbiNote(const std::string& path, uint32_t* major, uint32_t* minor, std::string* reason);

}  // namespace kron

#endif  // KRON_ENGINE_PLUGIN_REGISTRY_H_
