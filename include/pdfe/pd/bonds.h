#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/particles.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace pdfe::pd
{
  /// How the partial volume of a neighbour enters a bond (doc/theory.md §2, §6).
  enum class PartialVolume
  {
    paper,    ///< beta_ij V_j as in (14): not momentum-conserving where R_i != R_j
    symmetric ///< (beta_ij + beta_ji) / 2 V_j: a symmetric stiffness
  };

  /**
   * The partial-volume factor beta of (14), on the reference length |xi|:
   * 1 for |xi| <= delta - R_j, (delta + R_j - |xi|) / (2 R_j) up to
   * delta + R_j, 0 beyond.
   */
  inline double
  partial_volume_factor(const double xi, const double horizon, const double radius_j)
  {
    if (xi <= horizon - radius_j)
      return 1;
    if (xi <= horizon + radius_j)
      return (horizon + radius_j - xi) / (2 * radius_j);
    return 0;
  }

  /**
   * Per-bond constants, aligned with Family::neighbours. The force density on
   * i from bond (i, j) is (7), (13)
   *   f_ij = stiffness_ij (|y| - |xi|) / |y| y,   y = x_j + u_j - x_i - u_i,
   * with stiffness_ij = mu_ij c(|xi|) g_ij Vc_ij / |xi| (g_ij: stiffness
   * correction): 0 once the bond is broken. The stiffness is kept in single
   * precision (a relative change of the modulus below 6e-8). The length |xi|
   * is not stored: reference_length() gives it, in double precision and with
   * the same bits wherever it is computed (doc/theory.md §15); the force
   * kernel keeps the bond vector in single precision instead (force.h).
   */
  struct Bonds
  {
    std::vector<float>        stiffness; ///< mu c g Vc / |xi| [N/m^4]
    std::vector<std::uint8_t> intact;    ///< mu_ij: 1 intact, 0 broken for ever
    /// softening bonds (Fracture/Bond law = bilinear; empty otherwise): the
    /// largest stretch reached beyond the peak (0 before), and the stiffness
    /// before any damage, of which the stiffness is the fraction 1 - d
    std::vector<double> kappa;
    std::vector<float>  undamaged_stiffness; ///< the stiffness before any softening (bilinear law)
  };

  /// |xi_ij| = |x_j - x_i| [m], the reference length of bond (i, j) for the positions @p x (2 per particle).
  inline double
  reference_length(const std::vector<double> &x, const unsigned int i, const unsigned int j)
  {
    return std::hypot(x[2 * j] - x[2 * i], x[2 * j + 1] - x[2 * i + 1]);
  }

  /**
   * beta_ij V_j, the weight of family entry @p b = (@p i, j) in the damage (16)
   * [m^3]: computed where needed, as make_bonds computes it, rather than
   * stored (8 bytes per entry; doc/theory.md §15).
   */
  inline double
  damage_weight(const Particles &particles, const Family &family, const unsigned int i, const std::size_t b)
  {
    const unsigned int j = family.neighbours[b];
    return partial_volume_factor(reference_length(particles.position, i, j), family.horizon, particles.radius[j]) *
           particles.volume[j];
  }

  /// Breaks bond @p b for ever: mu = 0, no stiffness.
  inline void
  break_bond(Bonds &bonds, const std::size_t b)
  {
    bonds.intact[b]    = 0;
    bonds.stiffness[b] = 0;
  }

  /// Bond constants without energy correction.
  Bonds
  make_bonds(const Particles &particles, const Family &family, const Micromodulus &micromodulus,
             PartialVolume partial_volume);

  /**
   * PD strain energy density of every particle (doc/theory.md §2)
   *   W_i = sum_j 1/4 c s^2 |xi| Vc_j = 1/4 sum_j stiffness_ij (|y| - |xi|)^2
   * for the displacement @p displacement (2 per particle).
   */
  std::vector<double>
  energy_density(const Particles &particles, const Family &family, const Bonds &bonds,
                 const std::vector<double> &displacement);

  /**
   * Damage (16): D_i = 1 - sum_j (1 - d_ij) mu_ij Vc_j / sum_j Vc_j, a
   * softening bond counted by the fraction of its stiffness it has left
   * (doc/theory.md §3.2; a bond beyond delta, without stiffness, by mu alone).
   */
  std::vector<double>
  damage(const Particles &particles, const Family &family, const Bonds &bonds);

  /**
   * Particles whose bonds give them no stiffness against some uniform strain:
   * the elastic tensor sum_j w_j n n n n (w = stiffness |xi|^2) is singular,
   * e.g. four bonds at right angles and no shear stiffness. A region of such
   * particles is a mechanism.
   */
  std::vector<unsigned int>
  particles_without_shear_stiffness(const Particles &particles, const Family &family, const Bonds &bonds);

  /// Particles with no force-carrying bond (stiffness > 0).
  std::vector<unsigned int>
  particles_without_bonds(const Family &family, const Bonds &bonds);
} // namespace pdfe::pd

PDFE_ENUM_NAMES(pdfe::pd::PartialVolume, {pdfe::pd::PartialVolume::paper, "paper"},
                {pdfe::pd::PartialVolume::symmetric, "symmetric"})
