// Writes a scenario anew with new droop coefficients (kron dispatch --write).
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../assembly/system.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"

namespace kron {

void WriteScenarioWithDroop(const Study& study, const std::vector<std::pair<size_t, double>>& d,
                            const std::string& out, const std::string& header) {
  namespace fs = std::filesystem;
  const Scenario& sc = study.scenario();
  const Network& net = study.network();
  toml::table root = toml::parse_file(sc.path);
  const fs::path out_dir = fs::absolute(fs::path(out)).parent_path();
  // Paths stay absolute when written so, else relative to the new file's folder.
  auto relative = [&](const std::string& file) {
    return fs::relative(fs::absolute(file), out_dir).generic_string();
  };
  if (!fs::path(root["network"].value_or(std::string())).is_absolute())
    root.insert_or_assign("network", relative(sc.network_path));
  if (toml::array* layers = root["layer"].as_array())
    for (size_t i = 0; i < layers->size() && i < sc.layers.size(); ++i)
      if (!sc.layers[i].file.empty())
        layers->get(i)->as_table()->insert_or_assign("file", relative(sc.layers[i].file));

  // The droop of each bus, shared by its devices on every layer as SetBusRole does; each
  // block touched gets its droop coefficient (whatever its model calls it) per bus.
  Context next(study);
  std::vector<bool> changed(net.buses.size(), false);
  for (const auto& [b, v] : d) next.SetBusRoleAllLayers(b, Role::kDroop, v), changed[b] = true;
  toml::array* nodes = root["node"].as_array();
  const auto& blocks = next.system().nodes();
  for (size_t i = 0; nodes && i < nodes->size() && i < blocks.size(); ++i) {
    const assembly::NodeBlock& blk = blocks[i];
    const long p = blk.role_param[size_t(Role::kDroop)];
    bool touched = false;
    for (size_t k = 0; p >= 0 && k < blk.count; ++k) touched |= changed[blk.bus[k]];
    if (!touched) continue;
    toml::table per_bus;
    per_bus.is_inline(true);
    for (size_t k = 0; k < blk.count; ++k)
      per_bus.insert_or_assign(net.buses[blk.bus[k]].id, blk.params[k * blk.np + size_t(p)]);
    nodes->get(i)->as_table()->insert_or_assign(blk.model->params[p].name, std::move(per_bus));
  }
  std::ostringstream text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) text << "# " << line << "\n";
  text << toml::toml_formatter(root) << "\n";
  std::ofstream f(out);
  f << text.str();
  if (!f) throw Error(out + ": cannot write the scenario");
}

}  // namespace kron
