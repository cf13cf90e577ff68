// The links of a communication layer, generated over its participants or read from a file.
//
//   ring, path   consecutive participants in the feeder's depth-first order (ring closes)
//   complete     every pair
//   star         the hub bus to every participant (hub at the from end)
//   nearest      each participant to its `neighbours` nearest other participants along the feeder
//                (fewest lines between them; ties by depth-first order)
//   tree         each participant to the nearest participant on its path to the root (the
//                first in depth-first order when there is none): a spanning tree that
//                follows the feeder
//   file         an edge list: CSV with a header "from,to[,<parameter>...]"; extra columns
//                are parameters of the link model for that link
#ifndef KRON_ENGINE_SRC_ASSEMBLY_LAYER_LINKS_H_
#define KRON_ENGINE_SRC_ASSEMBLY_LAYER_LINKS_H_

#include <vector>

#include "kron/engine/network.h"
#include "kron/engine/scenario.h"

namespace kron::assembly {

/// The links of layer `lb` as Lines between bus indices (with any file columns as extra
/// attributes). Throws Error naming the block, or the file and line, on bad input.
std::vector<Line> LayerLinks(const LayerBlock& lb, const Network& net, const Topology& topo);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_LAYER_LINKS_H_
