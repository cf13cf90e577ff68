// Fuzz harness: the edge list of a communication layer given as a file ([[layer]] graph =
// "file"), on the IEEE 37 feeder.
#include "assembly/layer_links.h"
#include "fuzz_input.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kron::Network net = kron::ReadAnyNetwork(KRON_FUZZ_IEEE37);
  static const kron::Topology topo = kron::AnalyzeTopology(net);
  kron::LayerBlock lb;
  lb.name = "comm";
  lb.graph = "file";
  lb.file = kron::fuzz::Write("links.csv", std::string(reinterpret_cast<const char*>(data), size));
  lb.where = "fuzz.toml:1";
  try {
    kron::assembly::LayerLinks(lb, net, topo);
  } catch (const kron::Error&) {
  }
  return 0;
}
