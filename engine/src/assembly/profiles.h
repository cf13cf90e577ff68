// The [[profile]] blocks of a scenario bound to a study: each file read once, each
// selected bus matched to its column, and every device there with the parameter driven
// by that column in the system's schedule (schedule.h).
#ifndef KRON_ENGINE_SRC_ASSEMBLY_PROFILES_H_
#define KRON_ENGINE_SRC_ASSEMBLY_PROFILES_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "kron/engine/network.h"
#include "kron/engine/scenario.h"
#include "system.h"

namespace kron::assembly {

// The devices (node block, instance) on a bus and layer.
using DevicesAt =
    std::function<std::vector<std::pair<size_t, size_t>>(size_t bus, const std::string& layer)>;

// Refused, naming the profile's line or the file's: a missing bus column, a bus with no
// device of that parameter, a sample that puts the parameter out of its bounds, a period
// shorter than the series.
void BindProfiles(const std::vector<ProfileSpec>& profiles, const Network& net,
                  const DevicesAt& devices, System& sys);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_PROFILES_H_
