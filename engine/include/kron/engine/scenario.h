/// @file
/// A study scenario (TOML, format kron-scenario/1, see docs/formats.md): which network,
/// which models on which buses with which parameters, events, solver options and what
/// to record. One network serves many scenarios: models are placed by selectors and
/// parameters given as rules evaluated per bus, so a 10⁶-bus study stays a few lines.
#ifndef KRON_ENGINE_SCENARIO_H_
#define KRON_ENGINE_SCENARIO_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace kron {

/// Which buses: "all", "sources" (rating > 0), "loaded" (p_load ≠ 0), "rest" (buses no
/// other node block claims), {most_loaded = K} (the K buses with the largest p_load, ties
/// in file order), or an explicit list of bus ids.
struct Selector {
  enum class Kind { kAll, kSources, kLoaded, kRest, kIds, kMostLoaded, kNone };
  Kind kind = Kind::kNone;
  std::vector<std::string> ids;
  size_t count = 0;  ///< kMostLoaded
  std::string text;  ///< as written, for messages
};

/// name = number | "expression over bus attributes and network totals"
///      | { bus_id = number, ... }  (node parameters only: one value per bus of the block).
struct ParamRule {
  std::string name;
  std::string expression;
  std::vector<std::pair<std::string, double>> per_bus;  ///< the table form, in file order
  std::string where;                                    ///< file:line
};

/// Models placed on buses. Every bus has one node on the electrical layer; other layers
/// (controllers) are optional per bus, one node per bus and layer. Inputs are wired by
/// name to the outputs of the other nodes at the same bus (docs/formats.md).
struct NodeBlock {
  std::string model;
  std::string layer = "electrical";
  Selector select;
  std::vector<ParamRule> params;
  std::string where;
};

struct LineBlock {
  std::string model = "kron.line.inductive";
  std::vector<ParamRule> params;
  std::string where;
};

/// How a layer's links carry values (docs/formats.md): ideal and continuous by default;
/// per link, the link file's columns of the same names override the layer's values.
struct LinkChannel {
  double period = 0;  ///< s, > 0: the sender's potentials sampled every period and held
  double delay = 0;   ///< s, ≥ 0: the value used at t is the one sent at t − delay
  double loss = 0;    ///< in [0, 1]: the long-run fraction of samples lost (period > 0)
  double burst = 0;   ///< ≥ 1: mean run of consecutive losses (Gilbert); 0: independent
  uint64_t seed = 1;  ///< of the losses: the same scenario, the same run
  /// false: each end compares its own live value with what it received; true: with its
  /// own value as it sent it at the same instant (time-stamped: sampled and delayed too).
  bool own_sent = false;
  bool ideal() const { return period == 0 && delay == 0; }
};

/// A communication layer: a graph over the selected buses, whose edges carry an edge
/// model (for example kron.link.consensus); the graphs are described in
/// engine/src/assembly/layer_links.h and docs/formats.md.
struct LayerBlock {
  std::string name;
  Selector select;        ///< the participants (not for "file")
  std::string graph;      ///< ring, path, complete, star, nearest, tree or file
  std::string hub;        ///< "star": the bus id of the hub
  size_t neighbours = 0;  ///< "nearest": how many
  std::string file;       ///< "file": the edge list, resolved against the scenario's folder
  std::string model;
  std::vector<ParamRule> params;
  LinkChannel channel;
  std::string where;
};

/// At time t, one action:
///  - kParam: set or scale parameter `param` of the nodes of `layer` on the selected buses
///    (every device there that has it, or those of model `model` only);
///  - kUnplug / kReplug: take every node on the selected buses out of service (the unit's
///    injection goes to zero, it leaves its communication layers) or bring it back. While
///    out, the unit's bus is a junction whose angle follows the network, so the unit comes
///    back at its bus's network angle; a replug with `sync` also starts the frequency state
///    the unit publishes as `omega` (a machine's ω) at its bus's network frequency (else it
///    resumes the value it held), and with `ramp` = T > 0 the unit's power setpoints and
///    the inputs it takes from its controllers rise linearly from 0 to their values over
///    T seconds (a soft start);
///  - kTrip / kReclose: open or close the network line between the two buses `ends`;
///  - kLinkDown / kLinkUp: fail or restore the link between `ends` on layer `layer`.
struct EventSpec {
  enum class Kind { kParam, kUnplug, kReplug, kTrip, kReclose, kLinkDown, kLinkUp };
  Kind kind = Kind::kParam;
  std::string action = "set";  ///< as written
  double t = 0.0;
  Selector select;
  std::string layer = "electrical";
  std::vector<std::string> ends;  ///< the two buses of a line or link
  std::string param;
  std::string model;  ///< kParam: only the devices of this model ("" : all)
  bool scale = true;  ///< true: multiply by value; false: set to value
  double value = 1.0;
  bool sync = true;   ///< kReplug: the frequency state starts at the network's
  double ramp = 0.0;  ///< kReplug: seconds over which setpoints and inputs rise from 0
  std::string where;
};

/// A node parameter that follows a time series ([[profile]]) read from a CSV file: a
/// column `t` (seconds, increasing) and either one column `value` for every selected bus
/// or one column per bus, named by its id. Between samples the value is interpolated
/// linearly or held (step); before the first and after the last it stays at the first
/// and the last, unless the series repeats with `period`.
struct ProfileSpec {
  std::string layer = "electrical";
  Selector select;    ///< kNone: the buses the file has columns for
  std::string model;  ///< only the devices of this model ("" : every device with param)
  std::string param;
  std::string file;   ///< resolved against the scenario's folder
  /// Instead of a file: each selected bus follows its own load shape of the network
  /// (LoadShape of an OpenDSS feeder, "load_shapes" of kron-network/1), as multipliers
  /// repeating with the shape's period; buses without one stay constant.
  bool load_shapes = false;
  bool step = false;  ///< interpolate = "step" (else "linear")
  bool scale = true;  ///< mode = "scale": multiply the parameter; "set": replace it
  double period = 0;  ///< > 0: the series repeats with this period (s)
  double offset = 0;  ///< the series' time at t = 0 (s)
  std::string where;
};

/// For the flat start: the initial value of variable `var` of the nodes of `layer` on the
/// selected buses (a rule evaluated per bus). The other variables start at 0, and IDACalcIC
/// then makes the algebraic ones consistent.
struct InitialSpec {
  std::string layer = "electrical";
  Selector select;
  std::string var;
  ParamRule value;
  std::string where;
};

struct SolverOptions {
  double t_end = 10.0;
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;        ///< 0: no limit
  std::string init = "steady";  ///< "steady" (synchronized state) or "flat" (θ = 0)
  /// The Newton matrix's elimination order: "auto" (the fill-free tree order without
  /// communication layers, a meshed network's cycles cut at up to 64 variables ordered
  /// last; AMD otherwise), "tree" (also with layers) or "amd".
  std::string ordering = "auto";
  /// The Newton matrix's LU: "auto" (the tree elimination where the pattern is a forest
  /// in that order, KLU otherwise) or "klu" (always KLU).
  std::string linear_solver = "auto";
  /// Threads for IDA's vector operations of a run (the calling one and threads − 1
  /// helpers), on runs of 65 536 unknowns or more; the results are the same at every count.
  int threads = 1;
};

struct RecordOptions {
  double interval = 0.01;
  Selector buses;  ///< default: sources
  /// Also write steps.csv: every integration step's time, size and order, and the
  /// variable with the largest weighted local error estimate (what limits the step).
  bool steps = false;
  /// More columns beside omega and P_e: for each name, "<name>:<bus>" at every recorded
  /// bus with a node that has a variable or an output of that name (on any layer; a
  /// layer's variable is named "<layer>.<name>" where two layers at a bus have one), and
  /// Q_e, the reactive injection of AC lines. With variables, summary.json and kron
  /// steady --json also give every variable of every node at the recorded buses.
  std::vector<std::string> variables;
  std::string variables_where;  ///< file:line of the list
};

/// [dispatch]: the economic dispatch problems (9) and (31) of `kron dispatch`.
struct DispatchSpec {
  bool given = false;
  Selector select;  ///< the dispatchable units (default: sources)
  ParamRule alpha;  ///< the cost coefficient α_i > 0 of C_i(u_i) = ½ α_i u_i², per bus
  /// Line angle limit |θ_i − θ_j| ≤ γ < π/2 of the AC problem; the DC problem bounds
  /// |δ_i − δ_j| by sin γ (Theorem 5.1). Default: just below π/2 (Γ < 1).
  double gamma = 1.5607963267948966;  // π/2 − 0.01
  bool generation_limits = true;      ///< 0 ≤ P_e,i ≤ P̄_i (the bus rating) for every unit
  std::string where;
};

struct Scenario {
  std::string path;  ///< the file, or the name given to ParseScenario
  std::string name;
  std::string network_path;  ///< resolved against the scenario's folder; "" when not given
  std::vector<NodeBlock> nodes;
  LineBlock lines;
  std::vector<LayerBlock> layers;
  std::vector<EventSpec> events;
  std::vector<ProfileSpec> profiles;
  std::vector<InitialSpec> initial;
  SolverOptions solver;
  RecordOptions record;
  DispatchSpec dispatch;
};

/// Read a scenario. Throws Error with file:line for syntax errors and unknown or
/// ill-typed keys.
Scenario ReadScenario(const std::string& path);
/// The same from TOML text: relative paths in it (network, layer files) resolve against
/// `base_dir`, and messages name it `name` ("name:line: ..."). The network key may be
/// left out when the study is built with a network of its own (Study::Build).
Scenario ParseScenario(const std::string& text, const std::string& base_dir = ".",
                       const std::string& name = "<scenario>");

}  // namespace kron

#endif  // KRON_ENGINE_SCENARIO_H_
