#include "line_constants.h"

#include <Eigen/Dense>
#include <cmath>

namespace kron {

std::vector<std::complex<double>> PhaseImpedance(const std::vector<Conductor>& c, size_t n_phases,
                                                 double f, double rho) {
  constexpr double kFt = 0.3048, kMile = 1609.344;
  const size_t n = c.size();
  const double re = 0.00158836 * f, im = 0.00202237 * f, k = 7.6786 + 0.5 * std::log(rho / f);
  Eigen::MatrixXcd z{long(n), long(n)};  // Ω/mile
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      const double d_ft =
          i == j ? c[i].gmr_m / kFt : std::hypot(c[i].x_m - c[j].x_m, c[i].h_m - c[j].h_m) / kFt;
      const double r = i == j ? c[i].r_ohm_per_m * kMile : 0.0;
      z(long(i), long(j)) = {r + re, im * (std::log(1.0 / d_ft) + k)};
    }
  const long p = long(n_phases), m = long(n) - p;
  Eigen::MatrixXcd abc = z.topLeftCorner(p, p);
  if (m > 0)
    abc -= z.topRightCorner(p, m) * z.bottomRightCorner(m, m).inverse() * z.bottomLeftCorner(m, p);
  std::vector<std::complex<double>> out(size_t(p * p));
  for (long i = 0; i < p; ++i)
    for (long j = 0; j < p; ++j) out[size_t(i * p + j)] = abc(i, j) / kMile;
  return out;
}

}  // namespace kron
