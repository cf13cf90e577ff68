// The graph of a communication layer among its nodes in service: the facts DAPI's
// theorems rest on (Theorem 4.3 needs it connected; its algebraic connectivity λ2, the
// second-smallest eigenvalue of the weighted Laplacian L^c, sets the consensus rate).
#ifndef KRON_ENGINE_SRC_ASSEMBLY_LAYER_GRAPH_H_
#define KRON_ENGINE_SRC_ASSEMBLY_LAYER_GRAPH_H_

#include <string>
#include <vector>

#include "system.h"

namespace kron::assembly {

struct LayerFacts {
  std::string layer;
  size_t nodes = 0, links = 0;  ///< in service
  /// Connected components, each as its buses (sorted by bus index).
  std::vector<std::vector<size_t>> components;
  /// λ2 of L^c with weights w_ij = ∂flow_ij/∂z_i at zero: a dense eigensolver up to
  /// kMaxDenseNodes nodes, Lanczos on L⁺ (Spectra) beyond. NaN when not computed, with the
  /// reason in `note` (links that are not consensus links, such as CAPI's).
  double algebraic_connectivity = 0.0;
  std::string note;
  static constexpr size_t kMaxDenseNodes = 2000;
};

/// The facts of every communication layer of `sys`, as its nodes and links are now; λ2
/// only when `algebraic_connectivity` (else NaN).
std::vector<LayerFacts> DescribeLayers(const System& sys, bool algebraic_connectivity);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_LAYER_GRAPH_H_
