// A plugin built for ABI 1.0, written out by hand: its output and port-quantity structs
// are the 1.0 ones (no output gains, no nominal), so its arrays have a smaller stride than
// the engine's structs. The droop inverter of eq. (4) with two outputs, theta and omega:
// the engine must read the second one at the plugin's stride (abi_arrays.h).
#include <cmath>
#include <cstddef>

#include "kron/abi/kron_plugin.h"

namespace {

struct OutputSpec10 {  // kron_output_spec of ABI 1.0
  uint32_t struct_size;
  const char* name;
  const char* unit;
  int32_t var;
  int32_t derivative;
};
struct PortQuantity10 {  // kron_port_quantity of ABI 1.0
  uint32_t struct_size;
  const char* potential;
  int32_t potential_var;
  int32_t flow_row;
  double flow_coef;
};
static_assert(sizeof(OutputSpec10) < sizeof(kron_output_spec));
static_assert(sizeof(PortQuantity10) < sizeof(kron_port_quantity));

const kron_param_spec kParams[] = {
    {sizeof(kron_param_spec), "D", "pu*s/rad", "droop coefficient", 0.0, 0.0, HUGE_VAL,
     KRON_PARAM_REQUIRED | KRON_PARAM_MIN_EXCLUSIVE},
    {sizeof(kron_param_spec), "P_star", "pu", "setpoint", 0.0, -HUGE_VAL, HUGE_VAL, 0},
};
const kron_var_spec kVars[] = {
    {sizeof(kron_var_spec), "theta", "rad", KRON_VAR_DIFFERENTIAL, KRON_VAR_ANGLE}};
const kron_input_spec kInputs[] = {{sizeof(kron_input_spec), "u", "pu", "secondary input", 0.0}};
const OutputSpec10 kOutputs[] = {{sizeof(OutputSpec10), "theta", "rad", 0, 0},
                                 {sizeof(OutputSpec10), "omega", "rad/s", 0, 1}};
const PortQuantity10 kQuantities[] = {{sizeof(PortQuantity10), "theta", 0, 0, 1.0}};

// The 1.0 port spec points at 1.0 quantities; the engine reads them at their own stride.
const kron_port_spec kPort = {sizeof(kron_port_spec), "electrical", 1,
                              reinterpret_cast<const kron_port_quantity*>(kQuantities)};

int Bind(void*, kron_layout* l, char*, size_t) {
  // A 1.0 plugin knows the 1.0 layout only: it sets exactly those fields.
  l->n_vars = 1, l->vars = kVars;
  l->n_inputs = 1, l->inputs = kInputs;
  l->n_outputs = 2, l->outputs = reinterpret_cast<const kron_output_spec*>(kOutputs);
  l->n_ports = 1, l->ports = &kPort;
  return 0;
}

int Residual(void*, const kron_batch* b, double, double* res) {
  for (size_t k = 0; k < b->count; ++k)  // D θ̇ − P* − u  (+ P_e through the port)
    res[k] = b->params[2 * k] * b->yp[k] - b->params[2 * k + 1] - b->inputs[k];
  return 0;
}

int Jacobian(void*, const kron_batch* b, double, double* d_y, double* d_yp, double* d_in) {
  for (size_t k = 0; k < b->count; ++k) d_y[k] = 0.0, d_yp[k] = b->params[2 * k], d_in[k] = -1.0;
  return 0;
}

const kron_model kModel = {sizeof(kron_model), "test.inverter.droop10", "1.0.0",
                           "eq. (4) in an ABI 1.0 plugin", KRON_MODEL_NODE, 2, kParams, nullptr,
                           &Bind, nullptr, &Residual, &Jacobian};
const kron_plugin kPlugin = {sizeof(kron_plugin), 1, 0, "abi10_droop", 1, &kModel};

}  // namespace

__attribute__((section(KRON_NOTE_SECTION), used, aligned(4))) static const kron_abi_note note = {
    5u, 8u, KRON_NOTE_TYPE_ABI, "kron", 1u, 0u};

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return major == 1 ? &kPlugin : nullptr;
}
