#include "consensus_link.h"

KRON_SDK_PLUGIN("kron_link_consensus", kron::plugins::ConsensusLink)
