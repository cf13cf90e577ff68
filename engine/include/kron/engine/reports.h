/// @file
/// The JSON documents of a run's summary.json, `kron steady --json`, `kron analyze
/// --json` and `kron dispatch --json` (keys in docs/formats.md), made from the result
/// structs; the Python module returns the same documents as dicts.
#ifndef KRON_ENGINE_REPORTS_H_
#define KRON_ENGINE_REPORTS_H_

#include <string>

#include "kron/engine/analysis.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/network.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"

namespace kron {

/// summary.json: the run's status, start, final state at the recorded buses, counters.
std::string SummaryJson(const Study& study, const SimulationResult& r);
/// With [record] variables, both also give every variable of every node at the recorded
/// buses ("variables": {bus: {layer: {variable: value}}}).
std::string SteadyStateJson(const Study& study, const SteadyState& s);
std::string AnalysisJson(const Network& net, const Analysis& a);
/// `written`: the scenario file a droop design was written to ("" for none).
std::string DispatchJson(const Network& net, const DispatchReport& r,
                         const std::string& written = "");

}  // namespace kron

#endif  // KRON_ENGINE_REPORTS_H_
