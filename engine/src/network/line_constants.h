// Series impedance of an overhead line from its conductors' positions, by the modified
// Carson equations (W. H. Kersting, Distribution System Modeling and Analysis, eqs. 4.39
// and 4.40), with Ω/mile and ft as there:
//
//   z_ii = r_i + 0.00158836 f + j 0.00202237 f (ln(1/GMR_i) + 7.6786 + ½ ln(ρ/f))
//   z_ij =       0.00158836 f + j 0.00202237 f (ln(1/D_ij)  + 7.6786 + ½ ln(ρ/f))
//
// then Kron reduction of the conductors after the phases (neutrals, grounded):
// Z_abc = Z_pp − Z_pn Z_nn⁻¹ Z_np.
#ifndef KRON_ENGINE_SRC_NETWORK_LINE_CONSTANTS_H_
#define KRON_ENGINE_SRC_NETWORK_LINE_CONSTANTS_H_

#include <complex>
#include <vector>

namespace kron {

struct Conductor {
  double x_m = 0, h_m = 0;  ///< horizontal position and height
  double gmr_m = 0;         ///< geometric mean radius
  double r_ohm_per_m = 0;   ///< AC resistance
};

/// The n_phases × n_phases phase impedance matrix in Ω/m (row-major), conductors
/// 0 … n_phases−1 being the phases. Frequency f in Hz, earth resistivity rho in Ω·m.
std::vector<std::complex<double>> PhaseImpedance(const std::vector<Conductor>& conductors,
                                                 size_t n_phases, double f, double rho);

}  // namespace kron

#endif  // KRON_ENGINE_SRC_NETWORK_LINE_CONSTANTS_H_
