// Writes a scenario anew with new droop coefficients (kron dispatch --write).
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <map>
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

  std::map<size_t, double> value(d.begin(), d.end());
  toml::array* nodes = root["node"].as_array();
  const auto& blocks = study.system().nodes();
  for (size_t i = 0; nodes && i < nodes->size() && i < blocks.size(); ++i) {
    const std::vector<size_t>& buses = blocks[i].bus.get();
    bool touched = false;
    double v = 0;
    for (size_t b : buses) touched |= value.count(b) && study.NodeParam(b, "D", &v, sc.nodes[i].layer);
    if (!touched) continue;
    toml::table per_bus;
    per_bus.is_inline(true);
    for (size_t b : buses) {
      study.NodeParam(b, "D", &v, sc.nodes[i].layer);
      auto it = value.find(b);
      per_bus.insert_or_assign(net.buses[b].id, it != value.end() ? it->second : v);
    }
    nodes->get(i)->as_table()->insert_or_assign("D", std::move(per_bus));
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
