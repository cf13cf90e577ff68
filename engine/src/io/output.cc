#include "output.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kron/engine/error.h"

namespace kron::io {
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

TimeseriesWriter::TimeseriesWriter(const std::string& dir, const std::vector<std::string>& ids) {
  if (dir.empty()) return;
  f_ = OpenInResults(dir, "timeseries.csv");
  std::fprintf(f_, "t");
  for (const std::string& id : ids) std::fprintf(f_, ",omega:%s", id.c_str());
  for (const std::string& id : ids) std::fprintf(f_, ",P_e:%s", id.c_str());
  std::fprintf(f_, "\n");
}

TimeseriesWriter::~TimeseriesWriter() {
  if (f_) std::fclose(f_);
}

void TimeseriesWriter::Row(double t, const std::vector<double>& omega,
                           const std::vector<double>& p_e) {
  if (!f_) return;
  std::fprintf(f_, "%.10g", t);
  for (double w : omega) std::fprintf(f_, ",%.12g", w);
  for (double p : p_e) std::fprintf(f_, ",%.12g", p);
  std::fprintf(f_, "\n");
  std::fflush(f_);  // what was written survives a failure
}

StepWriter::StepWriter(const std::string& dir) {
  if (dir.empty()) return;
  f_ = OpenInResults(dir, "steps.csv");
  std::fprintf(f_, "t,h,order,worst_error,worst_variable\n");
}

StepWriter::~StepWriter() {
  if (f_) std::fclose(f_);
}

void StepWriter::Row(double t, double h, int order, double worst_error, const std::string& worst) {
  if (!f_) return;
  std::fprintf(f_, "%.12g,%.12g,%d,%.4g,\"%s\"\n", t, h, order, worst_error, worst.c_str());
  std::fflush(f_);  // what was written survives a failure
}

void WriteSummary(const std::string& dir, const Study& study, const SimulationResult& r,
                  const std::vector<size_t>& buses) {
  if (dir.empty()) return;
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
  j["layers_final"] = layers(study.Layers(), false);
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

}  // namespace kron::io
