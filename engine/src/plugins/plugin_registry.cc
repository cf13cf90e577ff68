// Loads plugin libraries with dlopen(RTLD_NOW | RTLD_LOCAL) after checking their ABI
// note; collects failures with reasons (OpenMM's loadPluginsFromDirectory habit).
#include "kron/engine/plugin_registry.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "../io/regular_file.h"
#include "abi_arrays.h"
#include "extensions.h"
#include "kron/engine/error.h"

namespace kron {

namespace fs = std::filesystem;

struct PluginRegistry::Library {
  void* handle = nullptr;
  // The plugin's model table and parameter schemas in the engine's struct layout
  // (abi_arrays.h); ModelInfo points here.
  std::vector<kron_model> models;
  std::vector<std::vector<kron_param_spec>> params;
  ~Library() {
    if (handle) dlclose(handle);
  }
};

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() {
  models_.clear();
  libraries_.clear();
}

std::string OutputFormula(const kron_model& m, const kron_layout& l, const kron_output_spec& o) {
  std::string f;
  const bool has_gain = o.struct_size >= offsetof(kron_output_spec, gain_param) + sizeof(int32_t);
  const double gain = has_gain ? o.gain : 1.0;
  if (gain == -1.0) {
    f = "−";
  } else if (gain != 1.0) {
    char g[32];
    std::snprintf(g, sizeof g, "%g·", gain);
    f = g;
  }
  if (has_gain && o.gain_param >= 0 && uint32_t(o.gain_param) < m.n_params)
    f += std::string(m.params[o.gain_param].name) + "·";
  if (o.var < 0 || uint32_t(o.var) >= l.n_vars)
    return f + "(variable " + std::to_string(o.var) + ": out of range)";
  return f + (o.derivative ? "d/dt " : "") + l.vars[o.var].name;
}

ModelRoleSummary DescribeRoles(const kron_model& m) {
  const plugins::ModelRoles roles = plugins::RolesOf(m);
  ModelRoleSummary out;
  out.declared = roles.declared;
  out.needs_connected_layer = (roles.layer_needs & KRON_NEED_CONNECTED_LAYER) != 0;
  out.param_role.assign(m.n_params, KRON_ROLE_NONE);
  for (int r = 1; r < KRON_ROLE_COUNT; ++r)
    if (roles.param[size_t(r)] >= 0) out.param_role[size_t(roles.param[size_t(r)])] = r;
  return out;
}

const char* RoleName(int role) { return plugins::RoleName(role); }

std::string EnginePluginDirectory() {
  // The file this function was loaded from: the engine's shared library.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&EnginePluginDirectory), &info) == 0 || !info.dli_fname)
    return {};
  std::error_code ec;
  const fs::path library = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  return (library.parent_path() / "kron" / "plugins").string();
}

void PluginRegistry::LoadDefault(const std::vector<std::string>& extra_files) {
  if (const char* env = std::getenv("KRON_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) LoadDirectory(dir);
  }
  const std::string own = EnginePluginDirectory();
  if (!own.empty() && fs::is_directory(own)) LoadDirectory(own);
  for (const std::string& f : extra_files) LoadFile(f);
}

void PluginRegistry::LoadDirectory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    failures_.push_back({dir, "not a directory"});
    return;
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("lib", 0) == 0 && entry.path().extension() == ".so")
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) LoadFile(f);
}

bool PluginRegistry::LoadFile(const std::string& path) {
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(path, ec).string();
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), canonical) != loaded_paths_.end())
    return true;  // the same file through two search paths
  auto fail = [&](const std::string& reason) {
    failures_.push_back({path, reason});
    return false;
  };
  if (const std::string why = io::NotARegularFile(path); !why.empty()) return fail(why);

  // Refuse another ABI major before dlopen runs any of the plugin's code.
  uint32_t major = 0, minor = 0;
  std::string reason;
  if (!ReadAbiNote(path, &major, &minor, &reason)) return fail(reason);
  if (major != KRON_ABI_MAJOR)
    return fail("built for kron ABI " + std::to_string(major) + "." + std::to_string(minor) +
                ", this kron speaks ABI " + std::to_string(KRON_ABI_MAJOR) + ".x");

  auto lib = std::make_unique<Library>();
  lib->handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) return fail(std::string("dlopen failed: ") + dlerror());
  auto entry = reinterpret_cast<kron_plugin_entry_fn>(dlsym(lib->handle, KRON_PLUGIN_ENTRY_SYMBOL));
  if (!entry) return fail("missing entry symbol " KRON_PLUGIN_ENTRY_SYMBOL);
  const kron_plugin* table = entry(KRON_ABI_MAJOR);
  if (!table) return fail("plugin declined ABI major " + std::to_string(KRON_ABI_MAJOR));
  if (table->struct_size < sizeof(kron_plugin) || table->abi_major != KRON_ABI_MAJOR)
    return fail("plugin table has ABI major " + std::to_string(table->abi_major) +
                " or an unknown layout");

  // Check every model before accepting any, so a plugin is taken whole or not at all.
  if (!plugins::CopyAbiArray(table->models, table->n_models, &lib->models))
    return fail("its model table is missing or older than ABI 1.0");
  lib->params.resize(lib->models.size());
  for (uint32_t k = 0; k < table->n_models; ++k) {
    kron_model& m = lib->models[k];
    const std::string id = m.id ? m.id : "";
    if (id.empty() || !m.bind || !m.residual)
      return fail("model " + std::to_string(k) + " ('" + id +
                  "') is incomplete: needs an id, bind and residual");
    if (!plugins::CopyAbiArray(m.params, m.n_params, &lib->params[k]))
      return fail("model '" + id + "': its parameter table is missing or older than ABI 1.0");
    m.params = lib->params[k].data();
    if (const std::string why = plugins::CheckExtensions(m); !why.empty())
      return fail("model '" + id + "': " + why);
    if (const ModelInfo* other = Find(id))
      return fail("duplicate model id '" + id + "' (already provided by " + other->library + ")");
    for (uint32_t j = 0; j < k; ++j)
      if (id == lib->models[j].id) return fail("duplicate model id '" + id + "' in one plugin");
  }
  for (const kron_model& m : lib->models) models_.push_back({&m, path});
  libraries_.push_back(std::move(lib));
  loaded_paths_.push_back(canonical);
  return true;
}

void PluginLog::Add(const std::string& model, int level, const std::string& message) {
  const std::string text = model + ": " + message;
  std::lock_guard<std::mutex> lock(mutex_);
  for (Entry& e : entries_)
    if (e.level == level && e.text == text) return void(++e.count);
  entries_.push_back({level, text, 1});
}

std::vector<size_t> PluginLog::Counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<size_t> out;
  for (const Entry& e : entries_) out.push_back(e.count);
  return out;
}

namespace {
std::string Counted(const std::string& text, size_t n) {
  return n > 1 ? text + " (×" + std::to_string(n) + ")" : text;
}
}  // namespace

std::vector<std::string> PluginLog::Messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const Entry& e : entries_)
    out.push_back((e.level == KRON_LOG_WARNING ? "" : "info: ") + Counted(e.text, e.count));
  return out;
}

std::vector<std::string> PluginLog::Warnings(const std::vector<size_t>& since) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (size_t i = 0; i < entries_.size(); ++i) {
    const size_t n = entries_[i].count - (i < since.size() ? since[i] : 0);
    if (entries_[i].level == KRON_LOG_WARNING && n > 0) out.push_back(Counted(entries_[i].text, n));
  }
  return out;
}

struct BoundModel::Arrays {
  std::vector<kron_var_spec> vars;
  std::vector<kron_input_spec> inputs;
  std::vector<kron_output_spec> outputs;
  std::vector<kron_port_spec> ports;
  std::vector<std::vector<kron_port_quantity>> quantities;
  std::vector<kron_target_spec> targets;
  // The host table handed to the plugin: here, so that it survives moves.
  kron_host host{};
  std::string id;
  PluginLog* log = nullptr;
  static void Log(const kron_host* host, int32_t level, const char* message) {
    const Arrays& a = *static_cast<const Arrays*>(host->host_data);
    if (a.log && message) a.log->Add(a.id, level, message);
  }
};

BoundModel::BoundModel(const kron_model& m, const std::string& where, PluginLog* log)
    : arrays_(std::make_unique<Arrays>()) {
  Arrays& a = *arrays_;
  a.id = m.id;
  a.log = log;
  a.host = {sizeof(kron_host), &a, &Arrays::Log};
  layout_.struct_size = sizeof(kron_layout);
  layout_.host = &a.host;
  char err[512] = {0};
  if (m.bind(m.model_data, &layout_, err, sizeof err) != 0)
    throw Error(where + ": " + m.id + " refused to bind: " + err);
  layout_.struct_size = sizeof(kron_layout);  // the engine's own copy, whatever the plugin set
  layout_.host = &a.host;
  if (const kron_events_ext* ev = plugins::EventsOf(m)) {
    layout_.event = ev->event;
    layout_.period_param = ev->period_param;
    layout_.n_targets = ev->n_targets;
    layout_.targets = ev->targets;
  }
  auto copy = [&](const auto* array, size_t count, auto* out, const char* what) {
    if (!plugins::CopyAbiArray(array, count, out))
      throw Error(where + ": " + m.id + ": its " + what +
                  " table is missing or older than ABI 1.0");
    return out->data();
  };
  layout_.vars = copy(layout_.vars, layout_.n_vars, &a.vars, "variable");
  layout_.inputs = copy(layout_.inputs, layout_.n_inputs, &a.inputs, "input");
  layout_.outputs = copy(layout_.outputs, layout_.n_outputs, &a.outputs, "output");
  layout_.ports = copy(layout_.ports, layout_.n_ports, &a.ports, "port");
  a.quantities.resize(layout_.n_ports);
  for (uint32_t p = 0; p < layout_.n_ports; ++p)
    a.ports[p].quantities =
        copy(a.ports[p].quantities, a.ports[p].n_quantities, &a.quantities[p], "port quantity");
  layout_.targets = copy(layout_.targets, layout_.n_targets, &a.targets, "target");
  for (const kron_target_spec& t : a.targets) {
    if (t.role < KRON_ROLE_NONE || t.role >= KRON_ROLE_COUNT)
      throw Error(where + ": " + m.id + ": a target has the unknown role " +
                  std::to_string(t.role));
    if (t.role == KRON_ROLE_NONE && (t.param == nullptr || *t.param == '\0'))
      throw Error(where + ": " + m.id + ": a target names neither a parameter nor a role");
  }
}

BoundModel::~BoundModel() = default;
BoundModel::BoundModel(BoundModel&&) noexcept = default;
BoundModel& BoundModel::operator=(BoundModel&&) noexcept = default;

const ModelInfo* PluginRegistry::Find(const std::string& id) const {
  for (const ModelInfo& m : models_)
    if (id == m.model->id) return &m;
  return nullptr;
}

const kron_model& PluginRegistry::Require(const std::string& id, const std::string& context) const {
  if (const ModelInfo* m = Find(id)) return *m->model;
  std::string msg = context + ": unknown model id '" + id + "'; known:";
  for (const ModelInfo& m : models_) msg += std::string(" ") + m.model->id;
  if (models_.empty()) msg += " none (no plugin found; set KRON_PLUGIN_PATH or use --plugin)";
  for (const LoadFailure& f : failures_)
    msg += "\n  plugin not loaded: " + f.path + ": " + f.reason;
  throw Error(msg);
}

}  // namespace kron
