/*
 * kron plugin ABI, version 1.3: plugin contract 2.
 *
 * The only contract a kron plugin is built against. Plain C so that any compiler
 * (and any language with a C FFI) can produce a plugin; the C++ SDK in kron/sdk/
 * adapts an ordinary C++ class to these tables.
 *
 * The shape of a study
 * --------------------
 * A study is a set of layers over the same buses. A bus of a layer hosts any number of
 * *node* model instances (devices: a load and an inverter; none makes it a passive
 * junction), every branch an *edge* model instance. The engine turns them
 * into one DAE  F(t, y, y') = 0  and integrates it. A node model owns variables and as
 * many residual rows as it has variables. It couples to the rest of the study in two
 * explicit ways only:
 *
 *  - through its *port* on a layer: for each port quantity (for the electrical layer,
 *    the quantity "theta" with flow "P"), one of its variables is the bus potential
 *    that edges read, and one of its rows receives the flow that edges deliver:
 *        F[flow_row] += flow_coef * sum_{edges at the bus} flow
 *    The electrical injection P_e,i(theta) of eq. (1a) enters every node this way.
 *    The devices at one bus share its potential, and their flow rows are summed into
 *    one balance row (at most one device may have a differential equation of its own
 *    for a potential, such as a machine's theta' = omega).
 *  - through named *inputs* (for example the secondary-control input u) that the
 *    engine wires to *outputs* published by other nodes. An output is one of the
 *    publisher's variables or the time derivative of one, times a gain, so every
 *    coupling is a column of the sparse Jacobian.
 *
 * An edge model owns no variables: it reads the potentials at both ends and returns
 * the flow leaving each end (for kron.line.inductive: a sin(theta_i - theta_j)).
 *
 * Rules
 * -----
 *  - One exported symbol per library: kron_plugin_entry(host_abi_major). The ABI
 *    version is also stamped into the file as an ELF note (section ".note.kron", see
 *    KRON_PLUGIN_ABI_NOTE), which the loader reads from the file *before* dlopen, so a
 *    plugin built for another major is refused before any of its code runs.
 *  - Every struct starts with struct_size. Evolution within a major is append-only;
 *    the engine reads only the fields that fit in struct_size. A NULL callback means
 *    "engine default" where a default is documented, otherwise "not supported".
 *  - Callbacks are tagged by the phase in which they run:
 *      [setup] once, before integration; may allocate; returns 0 or an error message.
 *      [hot]   per residual/Jacobian evaluation, batched over all instances of a model
 *              type; no allocation, I/O or exceptions; returns 0 ok, > 0 recoverable
 *              (the solver retries with a smaller step), < 0 fatal (as in IDA).
 *      [event] (ABI 1.2) at discrete times: when the study is built (t = 0) and
 *              every period after; may change parameters of the other nodes at its
 *              bus (its declared targets). May allocate; returns 0 or an error message.
 *  - Optional capabilities (ABI 1.3) are *extensions*, found by id the way CLAP finds
 *    them: a model lists the ids it offers in kron_model::extensions ("kron.roles/1")
 *    and returns each one's table from get_extension(id). The id's number is the
 *    extension's version: a table never changes within a version, a new version gets a
 *    new id, and the engine refuses a model that offers a known extension in a version
 *    it does not read (rather than ignoring what the model meant). Extensions of ABI
 *    1.3: kron.roles/1 (what the parameters mean, what a layer must be) and
 *    kron.events/1 (a discrete step, formerly the layout's ABI 1.2 fields).
 *  - Threads. A study's [setup] and [event] callbacks run on the thread that builds or
 *    runs it. Hot callbacks of one study run on one thread at a time; several studies
 *    (or contexts of one study, kron sweep) may run on different threads at once, so
 *    a hot callback must not write model_data or anything else shared without its own
 *    lock. kron_host::log may be called from any callback on any thread.
 *  - Plugins are stateless with respect to the simulation: the engine owns all
 *    variables and parameters and passes them in. Plugins never hold pointers to each
 *    other.
 *  - All arrays are instance-major and contiguous: instance k of a batch finds its
 *    n_params parameters at params + k * n_params, and so on.
 */
#ifndef KRON_ABI_KRON_PLUGIN_H_
#define KRON_ABI_KRON_PLUGIN_H_

#include <stddef.h>
#include <stdint.h>

#define KRON_ABI_MAJOR 1
#define KRON_ABI_MINOR 3

#if defined(__GNUC__)
#define KRON_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define KRON_PLUGIN_EXPORT
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Kind of a model type. */
enum kron_model_kind {
  KRON_MODEL_NODE = 0, /**< owns variables and rows; sits on a bus */
  KRON_MODEL_EDGE = 1  /**< owns no variables; sits on a branch and delivers flows */
};

/** Kind of a variable, for the DAE solver. */
enum kron_var_kind {
  KRON_VAR_ALGEBRAIC = 0,   /**< its derivative does not appear in the residual */
  KRON_VAR_DIFFERENTIAL = 1 /**< its derivative appears in the residual */
};

/** Variable flags. */
enum kron_var_flags {
  /** A phase angle. In a synchronized steady state it grows at the island's
   *  frequency omega_sync; every other variable is constant there. */
  KRON_VAR_ANGLE = 1u << 0
};

/** Parameter flags. */
enum kron_param_flags {
  KRON_PARAM_REQUIRED = 1u << 0,      /**< no default: the scenario must set it */
  KRON_PARAM_MIN_EXCLUSIVE = 1u << 1, /**< value must be > min (else >= min) */
  KRON_PARAM_MAX_EXCLUSIVE = 1u << 2  /**< value must be < max (else <= max) */
};

/** One parameter of a model type. Bounds may be +-HUGE_VAL. */
typedef struct kron_param_spec {
  uint32_t struct_size;
  const char* name; /**< identifier, as used in scenario files */
  const char* unit; /**< SI or per-unit unit, e.g. "pu", "pu*s/rad", "s" */
  const char* doc;  /**< one sentence */
  double default_value;
  double min_value;
  double max_value;
  uint32_t flags; /**< kron_param_flags */
} kron_param_spec;

/** One variable of a node model. Row i of the model's residual belongs to variable i. */
typedef struct kron_var_spec {
  uint32_t struct_size;
  const char* name;
  const char* unit;
  int32_t kind;   /**< kron_var_kind */
  uint32_t flags; /**< kron_var_flags */
} kron_var_spec;

/** One input of a node model, wired by the engine to another node's output. */
typedef struct kron_input_spec {
  uint32_t struct_size;
  const char* name;
  const char* unit;
  const char* doc;
  double unconnected_value; /**< value seen when nothing is wired to the input */
} kron_input_spec;

/** One published output of a node model: a variable, or its time derivative, times a
 *  gain (ABI 1.1): gain, times the publisher's parameter gain_param when that is >= 0.
 *  So u = -D z is published without a variable of its own. */
typedef struct kron_output_spec {
  uint32_t struct_size;
  const char* name;
  const char* unit;
  int32_t var;        /**< index into the model's variables */
  int32_t derivative; /**< 0: the variable itself; 1: its time derivative */
  /* ABI 1.1 (absent in 1.0: gain 1, no parameter) */
  double gain;        /**< constant factor */
  int32_t gain_param; /**< index of a parameter of the publisher that multiplies too, or -1 */
} kron_output_spec;

/** One quantity of a port: a potential read by edges and the row their flow enters. */
typedef struct kron_port_quantity {
  uint32_t struct_size;
  const char* potential; /**< e.g. "theta"; edges and nodes match on this name */
  int32_t potential_var; /**< node: index of the variable; edge: unused (-1) */
  int32_t flow_row;      /**< node: row receiving the flow; edge: unused (-1) */
  double flow_coef;      /**< node: F[flow_row] += flow_coef * flow; edge: unused */
  /* ABI 1.1 */
  double nominal; /**< node: the potential's nominal value (0 for an angle, 1 pu for a
                       voltage magnitude): edges are linearized there for the DC test, and
                       a flat start begins there. Absent (ABI 1.0): 0. */
} kron_port_quantity;

/** A port on one layer. Node models have at most one per layer; an edge model
 *  declares the layer it connects and the quantities it reads at each end. */
typedef struct kron_port_spec {
  uint32_t struct_size;
  const char* layer; /**< "electrical" in ABI v1 */
  uint32_t n_quantities;
  const kron_port_quantity* quantities;
} kron_port_spec;

/** ABI 1.2: a parameter that a node's [event] callback sets in the other nodes at its
 *  bus: every node there (any layer but the caller's) with a parameter of this name,
 *  or (ABI 1.3, role > 0) with a parameter of this role (kron_role): on each layer the
 *  value is the bus's total, shared by the devices there in the ratio they have. */
typedef struct kron_target_spec {
  uint32_t struct_size;
  const char* param; /**< parameter name, e.g. "D" (ignored when role > 0) */
  const char* doc;   /**< one sentence */
  /* ABI 1.3 */
  int32_t role; /**< kron_role, or 0: by name */
} kron_target_spec;

/**
 * [event] ABI 1.2. A discrete step of a supervisor (tertiary control, a scheduler): all
 * instances of the model type, with their parameters and, during a run, their variables
 * and inputs (at t = 0, when the study is built, y is the nominal state, yp and inputs
 * 0). `targets` is count x n_targets, filled with the current values (the first node at
 * the bus that has the parameter; NaN when none); the callback overwrites the values it
 * sets. The engine writes each target into every other node at the bus that has the
 * parameter (checked against its bounds) and re-initializes the run. Return 0, or
 * non-zero with a message in `err`.
 */
struct kron_batch;
typedef int (*kron_event_fn)(void* model_data, const struct kron_batch* batch, double t,
                             double* targets, char* err, size_t err_len);

/** ABI 1.3: what the engine offers a plugin, in the layout at bind and in every batch.
 *  Valid until the study that bound the model is destroyed; each study has its own, so a
 *  plugin should use the one it is handed rather than keep one. */
enum kron_log_level { KRON_LOG_INFO = 0, KRON_LOG_WARNING = 1 };
typedef struct kron_host {
  uint32_t struct_size;
  void* host_data; /**< the engine's: pass the table back unchanged */
  /** Report a message (one sentence, no newline). Warnings reach stderr and the run's
   *  summary.json, prefixed by the model id; may be called from any callback and thread. */
  void (*log)(const struct kron_host* host, int32_t level, const char* message);
} kron_host;

/** What a model type declares when the engine binds it (filled by kron_model::bind). */
typedef struct kron_layout {
  uint32_t struct_size;
  uint32_t n_vars; /**< node: variables (= residual rows) per instance; edge: 0 */
  const kron_var_spec* vars;
  uint32_t n_inputs;
  const kron_input_spec* inputs;
  uint32_t n_outputs;
  const kron_output_spec* outputs;
  uint32_t n_ports; /**< node: 0 or 1 in ABI v1; edge: exactly 1 */
  const kron_port_spec* ports;
  /* ABI 1.2: a discrete step. The engine zeroes the layout before bind, so a 1.0/1.1
     plugin declares none. (In the layout, not in kron_model, because the engine owns the
     layout while kron_model arrays are laid out by the plugin.) */
  kron_event_fn event; /**< node: NULL when the model has no discrete step */
  int32_t period_param; /**< with event: the parameter holding the period (s) between calls
                             after t = 0; a period <= 0 means at t = 0 only */
  uint32_t n_targets;   /**< the parameters the event callback sets */
  const kron_target_spec* targets;
  /* ABI 1.3: set by the engine before bind (a plugin must not overwrite it). */
  const kron_host* host;
} kron_layout;

/**
 * The arguments of a batched callback: all `count` instances of one model type.
 *
 * Node model (nv = n_vars, ni = n_inputs, np = n_params):
 *   params  count x np      y, yp  count x nv      inputs  count x ni
 * Edge model with nq port quantities:
 *   params  count x np
 *   y       count x 2nq: potentials at the from end (nq values), then at the to end
 *   yp, inputs  NULL
 */
typedef struct kron_batch {
  uint32_t struct_size;
  size_t count;
  const double* params;
  const double* y;
  const double* yp;
  const double* inputs;
  /* ABI 1.3 */
  const struct kron_host* host; /**< the host table of the study evaluating the batch */
} kron_batch;

/**
 * [setup] Declare variables, inputs, outputs and ports. The arrays must stay valid
 * until unbind. `model_data` is kron_model::model_data. Return 0, or non-zero with a
 * message in `err` (NUL-terminated, at most err_len bytes).
 */
typedef int (*kron_bind_fn)(void* model_data, kron_layout* layout, char* err, size_t err_len);

/**
 * [setup] Check parameter values beyond the declared bounds (for example a relation
 * between two parameters). On failure return non-zero, set *bad_instance and write a
 * message. NULL: bounds only.
 */
typedef int (*kron_validate_fn)(void* model_data, const double* params, size_t count,
                                size_t* bad_instance, char* err, size_t err_len);

/**
 * [hot] Residual. Node: res is count x nv, the model's rows *without* the port flows
 * (the engine adds flow_coef * flow afterwards). Edge: res is count x 2nq, the flow
 * leaving the from end (nq values), then the flow leaving the to end.
 */
typedef int (*kron_residual_fn)(void* model_data, const kron_batch* batch, double t,
                                double* res);

/**
 * [hot] Jacobian blocks, dense per instance, row-major.
 * Node:  d_y = dF/dy (count x nv x nv), d_yp = dF/dy' (count x nv x nv),
 *        d_in = dF/dinputs (count x nv x ni).
 * Edge:  d_y = dflow/dpotentials (count x 2nq x 2nq); d_yp and d_in are NULL.
 * NULL callback: the engine differentiates the residual by finite differences.
 */
typedef int (*kron_jacobian_fn)(void* model_data, const kron_batch* batch, double t,
                                double* d_y, double* d_yp, double* d_in);

/**
 * ABI 1.3: an extension's table, by id; NULL when the model does not offer it. Called
 * at [setup]; the table must stay valid until the plugin is unloaded.
 */
typedef const void* (*kron_get_extension_fn)(void* model_data, const char* id);

/* Extension kron.roles/1: what a model's parameters mean, so that the engine's analyses
 * (steady, analyze, dispatch, the droop design, the tertiary supervisor, the scenario
 * writer) find a droop coefficient whatever it is called. A model without it is read by
 * the conventions of ABI 1.2: D, P_star, rating, alpha, E_star by name. */
#define KRON_EXT_ROLES "kron.roles/1"
enum kron_role {
  KRON_ROLE_NONE = 0,
  KRON_ROLE_DROOP = 1,            /**< D_i of D_i θ̇ = P*_i − P_e,i + u_i, pu·s/rad */
  KRON_ROLE_POWER_SETPOINT = 2,   /**< P*_i, the active injection at ω* (< 0 consumes), pu */
  KRON_ROLE_RATING = 3,           /**< P̄_i, the unit's active-power rating, pu */
  KRON_ROLE_COST = 4,             /**< α_i of the cost ½ α_i u_i², 1/pu */
  KRON_ROLE_VOLTAGE_SETPOINT = 5  /**< E*_i, pu */
};
#define KRON_ROLE_COUNT 6
/** What a model needs of the layer it is placed on (kron_roles_ext::layer_needs). */
enum kron_layer_need {
  /** Its participants must form one connected graph (a consensus: DAPI, Theorem 4.3). */
  KRON_NEED_CONNECTED_LAYER = 1u << 0
};
typedef struct kron_param_role {
  uint32_t struct_size;
  int32_t param; /**< index into kron_model::params */
  int32_t role;  /**< kron_role; each at most once per model */
} kron_param_role;
typedef struct kron_roles_ext {
  uint32_t struct_size;
  uint32_t n_params;
  const kron_param_role* params;
  uint32_t layer_needs; /**< kron_layer_need flags */
} kron_roles_ext;

/* Extension kron.events/1: a discrete step (a supervisor such as tertiary control). The
 * same fields as the ABI 1.2 layout's event, period_param and targets, which the engine
 * still reads from a plugin that does not offer the extension. */
#define KRON_EXT_EVENTS "kron.events/1"
typedef struct kron_events_ext {
  uint32_t struct_size;
  kron_event_fn event;
  int32_t period_param;
  uint32_t n_targets;
  const kron_target_spec* targets;
} kron_events_ext;

/** One model type. */
typedef struct kron_model {
  uint32_t struct_size;
  const char* id;      /**< dotted lowercase, unique: "kron.inverter.droop" */
  const char* version; /**< the model's own semantic version, "1.0.0" */
  const char* doc;     /**< one paragraph: the equations it implements */
  int32_t kind;        /**< kron_model_kind */
  uint32_t n_params;
  const kron_param_spec* params;
  void* model_data; /**< passed back to every callback */
  kron_bind_fn bind;
  kron_validate_fn validate;
  kron_residual_fn residual;
  kron_jacobian_fn jacobian;
  /* ABI 1.3 */
  const char* const* extensions; /**< the ids it offers, NULL-terminated; NULL: none */
  kron_get_extension_fn get_extension;
} kron_model;

/** What kron_plugin_entry returns. */
typedef struct kron_plugin {
  uint32_t struct_size;
  uint32_t abi_major; /**< KRON_ABI_MAJOR the plugin was built against */
  uint32_t abi_minor;
  const char* name; /**< library name, for messages */
  uint32_t n_models;
  const kron_model* models;
} kron_plugin;

/** Name of the one exported function. */
#define KRON_PLUGIN_ENTRY_SYMBOL "kron_plugin_entry"

/** Layout of the ".note.kron" ELF note that stamps the ABI version into a plugin file.
 *  Standard ELF note: namesz = 5, descsz = 8, type = KRON_NOTE_TYPE_ABI, name "kron". */
typedef struct kron_abi_note {
  uint32_t namesz;
  uint32_t descsz;
  uint32_t type;
  char name[8]; /* "kron", padded to 4-byte alignment */
  uint32_t abi_major;
  uint32_t abi_minor;
} kron_abi_note;

#define KRON_NOTE_TYPE_ABI 1u
#define KRON_NOTE_SECTION ".note.kron"

/** Stamp the ABI note into the library being built. Use once per plugin (the SDK's
 *  KRON_SDK_PLUGIN macro does). */
#if defined(__GNUC__)
#define KRON_PLUGIN_ABI_NOTE                                                        \
  __attribute__((section(KRON_NOTE_SECTION), used, aligned(4)))                 \
  static const kron_abi_note kron_abi_note_ = {5u, 8u, KRON_NOTE_TYPE_ABI, "kron", \
                                               KRON_ABI_MAJOR, KRON_ABI_MINOR}
#endif

/**
 * The entry point. Returns the plugin's model table, or NULL when the plugin cannot
 * serve `host_abi_major`. The table stays valid until the library is unloaded.
 */
typedef const kron_plugin* (*kron_plugin_entry_fn)(uint32_t host_abi_major);

#ifdef __cplusplus
}
#endif

#endif /* KRON_ABI_KRON_PLUGIN_H_ */
