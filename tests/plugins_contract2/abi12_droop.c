/* A plugin built against ABI 1.2 (the frozen header beside it), in plain C as an outside
 * author might write it: it knows nothing of extensions, roles or the host table.
 *
 *  test.abi12.droop     the droop inverter of eq. (4)/(7), D θ̇ = P* − P_e + u, with its
 *                       parameters called D, P_star and rating (the ABI 1.2 names the
 *                       engine's analyses read such a plugin by);
 *  test.abi12.tertiary  the tertiary step of eq. (33) through the ABI 1.2 layout fields:
 *                       at t = 0 it sets parameter "D" (by name) of the unit to β/α.
 */
#include <math.h>
#include <stddef.h>

#include "kron_plugin_abi_1_2.h"

KRON_PLUGIN_ABI_NOTE;

enum { kD, kPStar, kRating };
static const kron_param_spec kDroopParams[] = {
    {sizeof(kron_param_spec), "D", "pu*s/rad", "droop coefficient", 0.0, 0.0, HUGE_VAL,
     KRON_PARAM_REQUIRED | KRON_PARAM_MIN_EXCLUSIVE},
    {sizeof(kron_param_spec), "P_star", "pu", "setpoint", 0.0, -HUGE_VAL, HUGE_VAL,
     KRON_PARAM_REQUIRED},
    {sizeof(kron_param_spec), "rating", "pu", "rating", 0.0, 0.0, HUGE_VAL, 0},
};
static const kron_var_spec kDroopVars[] = {
    {sizeof(kron_var_spec), "theta", "rad", KRON_VAR_DIFFERENTIAL, KRON_VAR_ANGLE}};
static const kron_input_spec kDroopInputs[] = {
    {sizeof(kron_input_spec), "u", "pu", "secondary input", 0.0}};
static const kron_output_spec kDroopOutputs[] = {
    {sizeof(kron_output_spec), "omega", "rad/s", 0, 1, 1.0, -1}};
static const kron_port_quantity kDroopQuantities[] = {
    {sizeof(kron_port_quantity), "theta", 0, 0, 1.0, 0.0}};
static const kron_port_spec kDroopPort = {sizeof(kron_port_spec), "electrical", 1,
                                          kDroopQuantities};

static int DroopBind(void* data, kron_layout* l, char* err, size_t err_len) {
  (void)data, (void)err, (void)err_len;
  l->n_vars = 1, l->vars = kDroopVars;
  l->n_inputs = 1, l->inputs = kDroopInputs;
  l->n_outputs = 1, l->outputs = kDroopOutputs;
  l->n_ports = 1, l->ports = &kDroopPort;
  return 0;
}

static int DroopResidual(void* data, const kron_batch* b, double t, double* res) {
  (void)data, (void)t;
  for (size_t k = 0; k < b->count; ++k) {
    const double* p = b->params + 3 * k;
    res[k] = p[kD] * b->yp[k] - p[kPStar] - b->inputs[k];
  }
  return 0;
}

static int DroopJacobian(void* data, const kron_batch* b, double t, double* d_y, double* d_yp,
                         double* d_in) {
  (void)data, (void)t;
  for (size_t k = 0; k < b->count; ++k) {
    d_y[k] = 0.0;
    d_yp[k] = b->params[3 * k + kD];
    d_in[k] = -1.0;
  }
  return 0;
}

enum { kAlpha, kBeta, kPeriod };
static const kron_param_spec kTertiaryParams[] = {
    {sizeof(kron_param_spec), "alpha", "1/pu", "cost coefficient", 0.0, 0.0, HUGE_VAL,
     KRON_PARAM_REQUIRED | KRON_PARAM_MIN_EXCLUSIVE},
    {sizeof(kron_param_spec), "beta", "pu*s/rad", "beta of D = beta / alpha", 0.0, 0.0,
     HUGE_VAL, KRON_PARAM_REQUIRED | KRON_PARAM_MIN_EXCLUSIVE},
    {sizeof(kron_param_spec), "period", "s", "period; 0: at t = 0 only", 0.0, 0.0, HUGE_VAL, 0},
};
static const kron_var_spec kTertiaryVars[] = {
    {sizeof(kron_var_spec), "x", "-", KRON_VAR_ALGEBRAIC, 0}};
static const kron_target_spec kTertiaryTargets[] = {
    {sizeof(kron_target_spec), "D", "droop coefficient of the unit"}};

static int TertiaryEvent(void* data, const kron_batch* b, double t, double* targets, char* err,
                         size_t err_len) {
  (void)data, (void)t, (void)err, (void)err_len;
  for (size_t k = 0; k < b->count; ++k)
    targets[k] = b->params[3 * k + kBeta] / b->params[3 * k + kAlpha];
  return 0;
}

static int TertiaryBind(void* data, kron_layout* l, char* err, size_t err_len) {
  (void)data, (void)err, (void)err_len;
  l->n_vars = 1, l->vars = kTertiaryVars;
  l->event = &TertiaryEvent;
  l->period_param = kPeriod;
  l->n_targets = 1, l->targets = kTertiaryTargets;
  return 0;
}

static int TertiaryResidual(void* data, const kron_batch* b, double t, double* res) {
  (void)data, (void)t;
  for (size_t k = 0; k < b->count; ++k) res[k] = b->y[k];  /* x = 0 */
  return 0;
}

static const kron_model kModels[] = {
    {sizeof(kron_model), "test.abi12.droop", "1.2.0", "Droop inverter built against ABI 1.2.",
     KRON_MODEL_NODE, 3, kDroopParams, NULL, &DroopBind, NULL, &DroopResidual, &DroopJacobian},
    {sizeof(kron_model), "test.abi12.tertiary", "1.2.0", "Tertiary step built against ABI 1.2.",
     KRON_MODEL_NODE, 3, kTertiaryParams, NULL, &TertiaryBind, NULL, &TertiaryResidual, NULL},
};
static const kron_plugin kPlugin = {sizeof(kron_plugin), KRON_ABI_MAJOR, KRON_ABI_MINOR,
                                    "abi12_droop", 2, kModels};

KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t host_abi_major) {
  return host_abi_major == KRON_ABI_MAJOR ? &kPlugin : NULL;
}
