// kron generate feeder.
#include <cstdio>

#include "commands.h"
#include "kron/engine/generator.h"

namespace kron::cli {

int GenerateFeeder(size_t buses, uint64_t seed, const std::string& out) {
  FeederSpec spec;
  spec.buses = buses;
  spec.seed = seed;
  const Network net = GenerateFeeder(spec);
  WriteNetwork(net, out);
  const Topology t = AnalyzeTopology(net);
  std::printf("wrote %s: %zu buses, %zu lines, radial, depth %zu, load %.6g pu, rating %.6g pu\n",
              out.c_str(), net.buses.size(), net.lines.size(), t.max_depth, net.TotalLoad(),
              net.TotalRating());
  return 0;
}

}  // namespace kron::cli
