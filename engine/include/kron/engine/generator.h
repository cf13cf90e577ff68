/// @file
/// Synthetic radial distribution feeders for studies and benchmarks.
#ifndef KRON_ENGINE_GENERATOR_H_
#define KRON_ENGINE_GENERATOR_H_

#include <cstddef>
#include <cstdint>

#include "kron/engine/network.h"

namespace kron {

struct FeederSpec {
  size_t buses = 1000;
  uint64_t seed = 1;
  double source_fraction = 0.3;  ///< share of buses with rating > 0 (no load there)
  double gamma_target = 0.3;     ///< loads are scaled down if Γ would exceed this
};

/// A radial feeder: a trunk from the head bus with laterals and sub-laterals of
/// geometric length grown from random existing buses, 12.47 kV overhead-line
/// impedances (trunk 336 ACSR, laterals #2 ACSR) with segment lengths of 50–250 m,
/// loads of 5–60 kW at the non-source buses, and ratings such that Σ rating = 1.5 ×
/// Σ load. Γ of the proportional droop operating point (Theorem 3.3) is computed on
/// the tree and kept below spec.gamma_target. Deterministic for a given seed; O(n).
Network GenerateFeeder(const FeederSpec& spec);

}  // namespace kron

#endif  // KRON_ENGINE_GENERATOR_H_
