// kron — dynamics and control of power networks. See README.md and docs/.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>

#include "commands.h"
#include "kron/engine/error.h"

namespace {

// A 10⁶-bus study first-touches about 1.7 GB; on 4 KiB pages a fifth of its run time
// went to page faults (docs/performance.md). glibc (≥ 2.35) backs large allocations with
// transparent huge pages when told so at start-up, by a tunable; so kron restarts itself
// once with it set. A GLIBC_TUNABLES of the user's, or KRON_NO_HUGEPAGES, is respected.
void RestartWithHugePages(char** argv) {
  if (std::getenv("GLIBC_TUNABLES") != nullptr || std::getenv("KRON_NO_HUGEPAGES") != nullptr)
    return;
  setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
  execv("/proc/self/exe", argv);  // returns only if the restart failed: carry on as we are
  unsetenv("GLIBC_TUNABLES");
}

}  // namespace

int main(int argc, char** argv) {
  RestartWithHugePages(argv);
  CLI::App app{"kron: dynamics and control of islanded inverter microgrids"};
  app.require_subcommand(1);
  kron::cli::Common common;
  app.add_option("--plugin", common.plugins, "load this plugin library as well (repeatable)");

  std::string scenario, out, file, incidence, laplacian, model_id;
  bool json = false, quiet = false;
  int points = 20;
  uint64_t seed = 1;
  double tol = 1e-6;
  size_t buses = 1000;

  auto* sim = app.add_subcommand("simulate", "integrate a scenario in time");
  sim->add_option("scenario", scenario, "scenario file (TOML)")->required();
  sim->add_option("--out", out, "results folder (timeseries.csv, summary.json)")->required();
  sim->add_flag("--quiet", quiet, "print nothing but errors");

  auto* steady = app.add_subcommand("steady", "synchronized steady state, without integration");
  steady->add_option("scenario", scenario, "scenario file (TOML)")->required();
  steady->add_flag("--json", json, "print JSON");

  auto* analyze =
      app.add_subcommand("analyze", "Γ, loading margin, sharing, limits, eigenvalues, layer λ2");
  analyze->add_option("scenario", scenario, "scenario file (TOML)")->required();
  analyze->add_flag("--json", json, "print JSON");

  kron::cli::DispatchOptions dispatch_options;
  auto* dispatch = app.add_subcommand(
      "dispatch", "economic dispatch (DC QP, AC NLP), Theorem 5.1, droop design D = β/α");
  dispatch->add_option("scenario", dispatch_options.scenario, "scenario file with [dispatch]")
      ->required();
  dispatch->add_option("--problem", dispatch_options.problem, "dc, ac or both")
      ->check(CLI::IsMember({"dc", "ac", "both"}));
  dispatch->add_flag("--json", dispatch_options.json, "print JSON");
  dispatch->add_option("--write", dispatch_options.write,
                       "write the scenario with D_i = β/α_i (or the setpoint design) here");
  dispatch
      ->add_option("--beta", dispatch_options.beta,
                   "β of D_i = β/α_i (> 0; default: keep the sum of the units' D)")
      ->check(CLI::PositiveNumber);
  dispatch->add_option("--setpoint", dispatch_options.setpoint,
                       "CSV bus,P_set: design D_i = β(P*_i − P_set,i) instead (Theorem 3.4)");

  auto* network = app.add_subcommand("network", "inspect, export or import a network file");
  network->require_subcommand(1);
  auto* info = network->add_subcommand("info", "buses, lines, topology, load, R/X");
  info->add_option("file", file,
                   "network file (kron-network/1, MATPOWER .m, .graphml or OpenDSS .dss)")
      ->required();
  info->add_flag("--json", json, "print JSON");
  auto* exp = network->add_subcommand("export", "write B or L as Matrix Market");
  exp->add_option("file", file,
                  "network file (kron-network/1, MATPOWER .m, .graphml or OpenDSS .dss)")
      ->required();
  auto* inc_opt = exp->add_option("--incidence", incidence, "write the incidence matrix B here");
  auto* lap_opt = exp->add_option("--laplacian", laplacian, "write the Laplacian L = B A Bᵀ here");
  inc_opt->excludes(lap_opt);
  auto* import = network->add_subcommand(
      "import", "convert a MATPOWER, GraphML or OpenDSS file to kron-network/1");
  import->add_option("file", file, "MATPOWER case (.m), GraphML (.graphml) or OpenDSS (.dss)")
      ->required();
  import->add_option("--out", out, "kron-network/1 file to write")->required();

  auto* plugins = app.add_subcommand("plugins", "plugin models");
  plugins->require_subcommand(1);
  auto* list = plugins->add_subcommand("list", "every model found, and every load failure");
  auto* check = plugins->add_subcommand("check", "Jacobian vs central finite differences");
  check->add_option("model", model_id, "model id, e.g. kron.inverter.droop")->required();
  check->add_option("--points", points, "random points")->capture_default_str();
  check->add_option("--seed", seed, "seed")->capture_default_str();
  check->add_option("--tol", tol, "largest acceptable entry error")->capture_default_str();

  auto* gen = app.add_subcommand("generate", "synthetic networks");
  gen->require_subcommand(1);
  auto* feeder = gen->add_subcommand("feeder", "a radial distribution feeder");
  feeder->add_option("--buses", buses, "number of buses")
      ->required()
      ->check(CLI::Range(size_t(2), size_t(100000000)));
  feeder->add_option("--seed", seed, "seed")->capture_default_str();
  feeder->add_option("--out", out, "network file to write")->required();

  kron::cli::SweepCommand sweep_options;
  auto* sweep = app.add_subcommand(
      "sweep", "the cases of a kron-sweep/1 file into one table (threads, or MPI ranks)");
  sweep->add_option("file", sweep_options.file, "sweep file (TOML)")->required();
  sweep->add_option("--out", sweep_options.out,
                    "folder of cases.csv and sweep.json (with --case: the case's results folder)");
  sweep->add_option("--jobs", sweep_options.jobs, "threads, each running one case at a time")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sweep->add_option("--case", sweep_options.case_index, "run this case alone (its index)")
      ->check(CLI::NonNegativeNumber);
  sweep
      ->add_option("--case-timeout", sweep_options.case_timeout,
                   "seconds of wall time a case may take (recorded as timeout past that)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--resume", sweep_options.resume,
                  "run only the cases missing from the table in --out");
  sweep->add_flag("--hdf5", sweep_options.hdf5, "also write the table to DIR/cases.h5");
  sweep->add_flag("--timeseries", sweep_options.timeseries,
                  "and every case's recorded rows, as /cases/<index> in DIR/cases.h5");
  sweep->add_flag("--quiet", sweep_options.quiet, "no progress lines");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*sim) return kron::cli::Simulate(common, scenario, out, quiet);
    if (*steady) return kron::cli::Steady(common, scenario, json);
    if (*analyze) return kron::cli::Analyze(common, scenario, json);
    if (*dispatch) return kron::cli::Dispatch(common, dispatch_options);
    if (*info) return kron::cli::NetworkInfo(file, json);
    if (*import) return kron::cli::NetworkImport(file, out);
    if (*exp) {
      if (incidence.empty() && laplacian.empty())
        throw kron::Error("network export: give --incidence OUT or --laplacian OUT");
      return kron::cli::NetworkExport(file, incidence, laplacian);
    }
    if (*list) return kron::cli::PluginsList(common);
    if (*check) return kron::cli::PluginsCheck(common, model_id, points, seed, tol);
    if (*feeder) return kron::cli::GenerateFeeder(buses, seed, out);
    if (*sweep) return kron::cli::SweepCases(common, sweep_options);
  } catch (const kron::Error& e) {
    std::fprintf(stderr, "kron: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kron: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
