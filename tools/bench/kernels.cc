// Benchmark of the engine's hot kernels on generated feeders: residual, Jacobian
// (batched plugin calls plus scatter), one refactorization and one solve of the Newton
// matrix by KLU and by the elimination "auto" picks (the tree elimination; with --dapi,
// a ring of DAPI controllers over the inverters as tools/bench/feeders.py adds, the
// static-pivot elimination), per evaluation and per bus. Shows that each is linear in the
// number of buses.
//
//   build/bin/kron_bench_kernels [--dapi] [sizes...]      (default 10000 100000 1000000)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "assembly/sparse_pattern.h"
#include "assembly/system.h"
#include "kron/engine/generator.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/scenario.h"
#include "kron/engine/study.h"
#include "solver/sparse_lu.h"
#include "solver/tree_ordering.h"

namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double PerCall(F&& f, int reps) {
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r) f();
  return std::chrono::duration<double>(Clock::now() - t0).count() / reps;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<size_t> sizes;
  bool dapi = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--dapi")
      dapi = true;
    else
      sizes.push_back(std::strtoull(argv[i], nullptr, 10));
  }
  if (sizes.empty()) sizes = {10000, 100000, 1000000};
  kron::PluginRegistry registry;
  registry.LoadDefault();
  const auto dir = std::filesystem::temp_directory_path() / "kron_bench_kernels";
  std::filesystem::create_directories(dir);
  std::printf("%9s %10s %10s %10s %10s %12s %12s %12s %12s   (ms per call; ns per bus)\n", "buses",
              "build", "residual", "jacobian", "pattern", "KLU refactor", "KLU solve",
              dapi ? "elim factor" : "tree factor", dapi ? "elim solve" : "tree solve");
  for (size_t n : sizes) {
    kron::FeederSpec spec;
    spec.buses = n;
    kron::WriteNetwork(kron::GenerateFeeder(spec), (dir / "feeder.json").string());
    std::FILE* f = std::fopen((dir / "s.toml").c_str(), "w");
    std::fprintf(f,
                 "format = \"kron-scenario/1\"\nnetwork = \"feeder.json\"\n"
                 "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nD = "
                 "\"rating\"\nP_star = \"rating\"\n"
                 "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star = "
                 "\"-p_load\"\n");
    if (dapi)
      std::fprintf(f,
                   "[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"ring\"\n"
                   "model = \"kron.link.consensus\"\nw = 5.0\n"
                   "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\n"
                   "select = \"sources\"\nk = 1.0\nD = \"rating\"\n");
    std::fclose(f);
    const auto t0 = Clock::now();
    auto study = kron::Study::Build(kron::ReadScenario((dir / "s.toml").string()), registry);
    const double build = std::chrono::duration<double>(Clock::now() - t0).count();
    kron::Context context(*study);
    auto& sys = context.system();
    const size_t m = sys.size();
    std::vector<double> y(m), yp(m), r(m);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (size_t k = 0; k < m; ++k) y[k] = u(rng), yp[k] = u(rng);
    const int reps = n >= 1000000 ? 5 : 50;
    const double res = PerCall([&] { sys.Residual(0, y.data(), yp.data(), r.data()); }, reps);
    const double jac = PerCall([&] { sys.Jacobian(0, y.data(), yp.data()); }, reps);
    kron::assembly::SparsePattern p;
    const double pat = PerCall(
        [&] { p = kron::assembly::BuildPattern(long(m), sys.contrib_row(), sys.contrib_col()); },
        1);
    std::vector<double> v(p.nnz(), 0.0);
    sys.AddJacobian(p.slot, 100.0, v.data());
    std::vector<double> times;
    for (const char* method : {"klu", "auto"}) {
      kron::solver::SparseLu lu(p, kron::solver::EliminationOrder(*study), method);
      lu.Factor(v.data());
      times.push_back(PerCall([&] { lu.Factor(v.data()); }, reps));
      std::vector<double> b(r);
      times.push_back(PerCall(
          [&] {
            b = r;
            lu.Solve(b.data());
          },
          reps));
    }
    auto col = [&](double s) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.2f [%.0f]", 1e3 * s, 1e9 * s / double(n));
      return std::string(buf);
    };
    std::printf("%9zu %10s %10s %10s %10s %12s %12s %12s %12s\n", n, col(build).c_str(),
                col(res).c_str(), col(jac).c_str(), col(pat).c_str(), col(times[0]).c_str(),
                col(times[1]).c_str(), col(times[2]).c_str(), col(times[3]).c_str());
  }
  std::filesystem::remove_all(dir);
  return 0;
}
