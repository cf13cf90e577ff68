/// @file
/// The plugin test kit: checks any model through the C ABI alone, so the engine
/// (`kron plugins check`), the project's tests and an outside author's tests run the
/// same code.
///
/// CheckJacobian binds the model, draws seeded random points (parameters inside their
/// bounds, variables, derivatives and inputs in [-1, 1]), and compares the model's
/// Jacobian blocks with central finite differences of its residual:
///     J_fd[i][j] = (F(x + h e_j) − F(x − h e_j)) / 2h,   h = 1e-6 (1 + |x_j|).
/// The error of an entry is |J − J_fd| / (1 + |J_fd|). Every output array is followed by
/// a guard zone: a model that writes past the rows and columns it declared (its residual's
/// n_vars rows, its Jacobian's blocks) is reported, instead of corrupting the engine's
/// arrays, which are laid out back to back.
#ifndef KRON_SDK_TESTKIT_H_
#define KRON_SDK_TESTKIT_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kron/abi/kron_plugin.h"

namespace kron::testkit {

/// Options of CheckJacobian.
struct JacobianCheckOptions {
  int points = 20;           ///< random points to test
  uint64_t seed = 20160101;  ///< seed of the point generator
  double tolerance = 1e-6;   ///< largest acceptable entry error
};

/// Outcome of CheckJacobian.
struct JacobianCheckReport {
  bool ok = false;
  double worst_error = 0.0;  ///< largest entry error over all points
  std::string where;         ///< which entry ("d res[0] / d yp[0] at point 3")
  std::string error;         ///< set when the check could not run (bind failed, ...)
  bool no_jacobian = false;  ///< the model has no Jacobian callback (the engine differences)
};

namespace detail {

/// A random value for parameter `s`, inside its bounds.
inline double SampleParam(const kron_param_spec& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double lo = std::isfinite(s.min_value) ? s.min_value : -2.0;
  double hi = std::isfinite(s.max_value) ? s.max_value : lo + 4.0;
  if (!std::isfinite(s.min_value) && std::isfinite(s.max_value)) lo = hi - 4.0;
  // Stay away from exclusive bounds and from a zero lower bound (1/x models).
  const double span = hi - lo;
  lo += 0.05 * span;
  hi -= (s.flags & KRON_PARAM_MAX_EXCLUSIVE) ? 0.05 * span : 0.0;
  return lo + (hi - lo) * u(rng);
}

struct Point {
  std::vector<double> params, y, yp, inputs;
};

/// Output arrays get kGuard extra elements holding kSentinel; any other value there after
/// a call is a write past the array.
inline constexpr size_t kGuard = 16;
inline constexpr double kSentinel = -1.2345678901234567e300;

inline std::vector<double> Guarded(size_t n) {
  std::vector<double> v(n + kGuard, 0.0);
  std::fill(v.begin() + long(n), v.end(), kSentinel);
  return v;
}
/// "" when v's guard zone is intact, else where it was written.
inline std::string Overrun(const std::vector<double>& v, const char* what) {
  const size_t n = v.size() - kGuard;
  for (size_t i = n; i < v.size(); ++i)
    if (!(v[i] == kSentinel))
      return std::string("writes past its ") + what + " (" + std::to_string(n) + " values): at " +
             std::to_string(i);
  return "";
}

inline int Evaluate(const kron_model& m, const Point& p, size_t n_res, double* res) {
  kron_batch b{sizeof(kron_batch),
               1,
               p.params.data(),
               p.y.data(),
               p.yp.empty() ? nullptr : p.yp.data(),
               p.inputs.empty() ? nullptr : p.inputs.data()};
  std::fill(res, res + n_res, 0.0);
  std::fill(res + n_res, res + n_res + kGuard, kSentinel);
  return m.residual(m.model_data, &b, 0.0, res);
}

}  // namespace detail

/// Compare the model's Jacobian blocks with central finite differences.
inline JacobianCheckReport CheckJacobian(const kron_model& m,
                                         const JacobianCheckOptions& opt = {}) {
  JacobianCheckReport rep;
  kron_layout layout{};
  layout.struct_size = sizeof(kron_layout);
  char err[256] = {0};
  if (m.bind == nullptr || m.bind(m.model_data, &layout, err, sizeof err) != 0) {
    rep.error = std::string("bind failed: ") + err;
    return rep;
  }
  if (m.residual == nullptr) {
    rep.error = "model has no residual callback";
    return rep;
  }
  if (m.jacobian == nullptr) {  // nothing to check: the engine will use differences
    rep.ok = rep.no_jacobian = true;
    return rep;
  }
  const bool edge = m.kind == KRON_MODEL_EDGE;
  const size_t nq = edge ? layout.ports[0].n_quantities : 0;
  const size_t nv = edge ? 2 * nq : layout.n_vars;  // residual rows = "variables"
  const size_t ni = edge ? 0 : layout.n_inputs;
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> res_p = detail::Guarded(nv), res_m = detail::Guarded(nv);
  std::vector<double> d_y = detail::Guarded(nv * nv), d_yp = detail::Guarded(nv * nv),
                      d_in = detail::Guarded(nv * ni);

  for (int point = 0; point < opt.points; ++point) {
    detail::Point p;
    for (uint32_t k = 0; k < m.n_params; ++k)
      p.params.push_back(detail::SampleParam(m.params[k], rng));
    for (size_t k = 0; k < nv; ++k) p.y.push_back(u(rng));
    if (!edge)
      for (size_t k = 0; k < nv; ++k) p.yp.push_back(u(rng));
    for (size_t k = 0; k < ni; ++k) p.inputs.push_back(u(rng));

    kron_batch b{sizeof(kron_batch),
                 1,
                 p.params.data(),
                 p.y.data(),
                 edge ? nullptr : p.yp.data(),
                 ni ? p.inputs.data() : nullptr};
    if (m.jacobian(m.model_data, &b, 0.0, d_y.data(), edge ? nullptr : d_yp.data(),
                   edge ? nullptr : d_in.data()) != 0) {
      rep.error = "jacobian callback failed at point " + std::to_string(point);
      return rep;
    }
    for (const auto& [v, what] : {std::pair{&d_y, "Jacobian block d res / d y"},
                                  std::pair{&d_yp, "Jacobian block d res / d yp"},
                                  std::pair{&d_in, "Jacobian block d res / d inputs"}})
      if (std::string o = detail::Overrun(*v, what); !o.empty()) {
        rep.error = o;
        return rep;
      }
    // Perturb one independent quantity at a time: block 0 = y, 1 = yp, 2 = inputs.
    struct Block {
      std::vector<double>* x;
      const std::vector<double>* jac;
      size_t cols;
      const char* name;
    };
    const Block blocks[3] = {
        {&p.y, &d_y, nv, "y"}, {&p.yp, &d_yp, edge ? 0 : nv, "yp"}, {&p.inputs, &d_in, ni, "in"}};
    for (const Block& blk : blocks) {
      for (size_t j = 0; j < blk.cols; ++j) {
        const double x0 = (*blk.x)[j];
        const double h = 1e-6 * (1.0 + std::abs(x0));
        (*blk.x)[j] = x0 + h;
        detail::Evaluate(m, p, nv, res_p.data());
        (*blk.x)[j] = x0 - h;
        detail::Evaluate(m, p, nv, res_m.data());
        (*blk.x)[j] = x0;
        for (const std::vector<double>* r : {&res_p, &res_m})
          if (std::string o = detail::Overrun(*r, "residual rows"); !o.empty()) {
            rep.error = o;
            return rep;
          }
        for (size_t i = 0; i < nv; ++i) {
          const double fd = (res_p[i] - res_m[i]) / (2 * h);
          const double e = std::abs((*blk.jac)[i * blk.cols + j] - fd) / (1.0 + std::abs(fd));
          if (e > rep.worst_error || !std::isfinite(e)) {
            rep.worst_error = std::isfinite(e) ? e : HUGE_VAL;
            rep.where = "d res[" + std::to_string(i) + "] / d " + blk.name + "[" +
                        std::to_string(j) + "] at point " + std::to_string(point);
          }
        }
      }
    }
  }
  rep.ok = rep.worst_error <= opt.tolerance;
  return rep;
}

}  // namespace kron::testkit

#endif  // KRON_SDK_TESTKIT_H_
