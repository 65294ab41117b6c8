#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pdfe::pd
{
  /**
   * (|y| - |xi|) / |y| of a bond with the reference vector xi = x_j - x_i
   * (@p xi0, @p xi1) and the elongation vector e = u_j - u_i (@p e0, @p e1),
   * y = xi + e, without forming x + u: d = |y|^2 - |xi|^2 = e . (xi + y)
   * keeps the relative precision of e however small the strain
   * (doc/theory.md §2), and (|y| - |xi|) / |y| = d / (|y|^2 + |y| |xi|)
   * takes one square root, of |y|^2 |xi|^2. 0 at e = 0, also for the padding
   * xi = e = 0 of the force kernel.
   */
  inline double
  relative_elongation(const double xi0, const double xi1, const double e0, const double e1)
  {
    const double xi2 = xi0 * xi0 + xi1 * xi1;
    const double d   = e0 * (xi0 + (xi0 + e0)) + e1 * (xi1 + (xi1 + e1));
    const double y2  = xi2 + d;
    return d / std::max(y2 + std::sqrt(y2 * xi2), 1e-300);
  }

  /**
   * The reference vector x_j - x_i of bond (@p i, j) in single precision, as
   * the force kernel keeps it (doc/theory.md §15).
   */
  inline std::array<float, 2>
  reference_vector(const std::vector<double> &x, const unsigned int i, const unsigned int j)
  {
    // through memory: GCC 12 at -O3 (its SLP vectorizer) drops the rounding
    // to float of a pair that is then used as doubles, measured in
    // internal_force_density()
    volatile float xi[2] = {static_cast<float>(x[2 * j] - x[2 * i]), static_cast<float>(x[2 * j + 1] - x[2 * i + 1])};
    return {xi[0], xi[1]};
  }

  /**
   * The internal force density (13) in a layout made for it:
   *   force_i = b_i + sum_j stiffness_ij (|y| - |xi_ij|) / |y| y,  y = xi_ij + u_j - u_i,
   * from the displacements u and the bond's own reference vector, never
   * from x + u: the stretch keeps the relative precision of u at any strain
   * (relative_elongation(); doc/theory.md §2).
   *
   * The bonds are stored in slices of 8 consecutive particles ("SELL-8"):
   * within a slice, bond k of all 8 particles lies side by side, so that one
   * SIMD instruction treats 8 particles at once and each lane sums its own
   * row in family order; short rows are padded with weightless bonds. Only
   * the entries with stiffness are stored (about 72 % of a family with the
   * Huang micromodulus, which is 0 at the horizon's edge). Per
   * stored bond the kernel reads 16 bytes: the neighbour (4), the stiffness
   * (4) and xi (8) in single precision (reference_vector()), and it gathers
   * the neighbour's u. With AVX-512, the square root is the hardware estimate
   * of its inverse
   * refined by two Newton steps; elsewhere a plain loop the compiler
   * vectorises. Either way every particle's sum has a fixed order, so the
   * result does not depend on how slices are split among threads.
   *
   * The layout holds its own copy of the stiffnesses: after changing
   * Bonds::stiffness (breaking a bond), call update().
   */
  class ForceKernel
  {
  public:
    /// The rows of a slice (SELL-8).
    static constexpr unsigned int lanes = 8;

    /// The bonds with stiffness of @p family, their reference vectors from @p particles.
    ForceKernel(const Particles &particles, const Family &family, const Bonds &bonds);

    /// Number of slices of 8 particles (the last may be partial).
    std::size_t
    n_slices() const
    {
      return slice_offsets.size() - 1;
    }

    /// Stored bonds (those with stiffness when the kernel was made), padding included.
    std::size_t
    n_stored() const
    {
      return neighbour.size();
    }

    /// Bytes the force kernel reads per stored bond.
    static constexpr std::size_t bytes_per_bond = sizeof(unsigned int) + 3 * sizeof(float);

    /**
     * force[2i..2i+1] = body_force[2i..2i+1] + internal force density, for the
     * particles of slices [slice_begin, slice_end), at the displacements
     * @p displacement (2 per particle, ghosts included).
     */
    void
    compute(const double *displacement, const double *body_force, double *force, std::size_t slice_begin,
            std::size_t slice_end) const;

    /// The whole force, in parallel over slices.
    void
    compute(const std::vector<double> &displacement, const std::vector<double> &body_force,
            std::vector<double> &force) const;

    /**
     * Copies the stiffness of family entry @p b of @p family from @p bonds.
     * An entry stored without stiffness is not stored: its stiffness must
     * stay 0 (throws std::logic_error otherwise).
     */
    void
    update(const Family &family, const Bonds &bonds, std::size_t b);

  private:
    std::size_t               n_particles;
    std::vector<std::size_t>  slice_offsets; ///< first stored bond of each slice
    std::vector<unsigned int> width;         ///< bonds per lane in each slice
    std::vector<unsigned int> neighbour;
    std::vector<float>        stiffness;
    std::vector<float>        xi_x; ///< the reference vector's x (reference_vector())
    std::vector<float>        xi_y; ///< its y
  };

  /**
   * The internal force density (13) on particle @p i alone [N/m^3], its
   * bonds summed in family order, at the displacement @p u (2 per particle).
   * For postprocessing (reactions, the stress of (28)); the solvers use
   * ForceKernel.
   */
  std::array<double, 2>
  internal_force_density(const std::vector<double> &position, const Family &family, const Bonds &bonds,
                         const std::vector<double> &u, unsigned int i);
} // namespace pdfe::pd
