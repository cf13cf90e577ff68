// The kron-network/1 reader (network_reader.cc) with its parser chosen: simdjson (what
// ReadNetwork uses) or the reference parser alone (nlohmann's SAX), for the fuzz harness
// that compares the two.
#ifndef KRON_ENGINE_SRC_NETWORK_NETWORK_JSON_H_
#define KRON_ENGINE_SRC_NETWORK_NETWORK_JSON_H_

#include <string>

#include "kron/engine/network.h"

namespace kron {

Network ReadNetworkJson(const std::string& path, bool reference);

}  // namespace kron

#endif  // KRON_ENGINE_SRC_NETWORK_NETWORK_JSON_H_
