#include "kron/engine/results.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kron/engine/error.h"
#include "kron/engine/simulation.h"
#include "kron/engine/study.h"

namespace kron {
namespace {

// dir/name opened for writing, the folder created if need be.
FILE* OpenInResults(const std::string& dir, const char* name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the results folder: " + ec.message());
  const std::string path = dir + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error(path + ": cannot write");
  return f;
}

}  // namespace

ResultFiles::ResultFiles(std::string dir) : dir_(std::move(dir)) {}

ResultFiles::~ResultFiles() {
  for (FILE* f : {timeseries_, steps_})
    if (f) std::fclose(f);
}

void ResultFiles::Start(const Study& study, const RecordLayout& layout) {
  buses_ = layout.buses;
  timeseries_ = OpenInResults(dir_, "timeseries.csv");
  std::fprintf(timeseries_, "t");
  for (const std::string& c : layout.columns) std::fprintf(timeseries_, ",%s", c.c_str());
  std::fprintf(timeseries_, "\n");
  if (study.scenario().record.steps) {
    steps_ = OpenInResults(dir_, "steps.csv");
    std::fprintf(steps_, "t,h,order,worst_error,worst_variable\n");
  }
}

void ResultFiles::Row(double t, const std::vector<double>& values) {
  if (!timeseries_) return;
  std::fprintf(timeseries_, "%.10g", t);
  for (double v : values) std::fprintf(timeseries_, ",%.12g", v);
  std::fprintf(timeseries_, "\n");
  std::fflush(timeseries_);  // what was written survives a failure
}

void ResultFiles::Step(const StepReport& s) {
  if (!steps_) return;
  std::fprintf(steps_, "%.12g,%.12g,%d,%.4g,\"%s\"\n", s.t, s.h, s.order, s.worst_error,
               s.worst_variable.c_str());
  std::fflush(steps_);
}

void ResultFiles::Finish(const Study& study, const SimulationResult& r) {
  const std::string& dir = dir_;
  const std::vector<size_t>& buses = buses_;
  const Network& net = study.network();
  nlohmann::ordered_json j;
  j["status"] = r.ok ? "completed" : "failed";
  if (!r.ok) j["error"] = r.error;
  j["scenario"] = study.scenario().path;
  j["t_end"] = study.scenario().solver.t_end;
  j["t_reached"] = r.t_reached;
  j["omega_sync_initial"] = r.omega_sync;
  j["gamma_initial"] = r.feasibility.gamma;
  j["warnings"] = r.warnings;
  auto layers = [](const std::vector<LayerSummary>& ls, bool with_lambda2) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const LayerSummary& l : ls) {
      nlohmann::ordered_json o = {
          {"name", l.name}, {"nodes", l.nodes}, {"links", l.links}, {"components", l.components}};
      if (with_lambda2)
        o["algebraic_connectivity"] = std::isnan(l.algebraic_connectivity)
                                          ? nlohmann::ordered_json()
                                          : nlohmann::ordered_json(l.algebraic_connectivity);
      a.push_back(o);
    }
    return a;
  };
  j["layers"] = layers(r.layers, true);
  j["layers_final"] = layers(r.layers_final, false);
  nlohmann::ordered_json omega, p_e, theta;
  if (!r.theta.empty()) {
    for (size_t b : buses) {
      omega[net.buses[b].id] = r.omega[b];
      p_e[net.buses[b].id] = r.p_e[b];
      theta[net.buses[b].id] = r.theta[b];
    }
  }
  j["final"] = {{"omega", omega}, {"P_e", p_e}, {"theta", theta}};
  j["solver"] = {{"steps", r.stats.steps},
                 {"newton_iters", r.stats.newton_iters},
                 {"residual_evals", r.stats.residual_evals},
                 {"jacobian_evals", r.stats.jacobian_evals},
                 {"error_test_failures", r.stats.error_test_failures},
                 {"convergence_failures", r.stats.convergence_failures},
                 {"unknowns", r.stats.unknowns},
                 {"jacobian_nonzeros", r.stats.jacobian_nonzeros},
                 {"factor_nonzeros", r.stats.factor_nonzeros},
                 {"wall_s", r.stats.wall_s},
                 {"steady_s", r.stats.steady_s},
                 {"setup_s", r.stats.setup_s},
                 {"peak_rss_mb", double(r.stats.peak_rss_kb) / 1024.0}};
  std::ofstream out(dir + "/summary.json");
  out << j.dump(2) << "\n";
  if (!out) throw Error(dir + "/summary.json: cannot write");
}

}  // namespace kron
