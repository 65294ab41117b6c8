#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pdfe::pd
{
  /**
   * The internal force density (13) in a layout made for it:
   *   force_i = b_i + sum_j stiffness_ij (1 - |xi_ij| / |y|) y,  y = p_j - p_i,
   * with p = x + u the current positions.
   *
   * The bonds are stored in slices of 8 consecutive particles ("SELL-8"):
   * within a slice, bond k of all 8 particles lies side by side, so that one
   * SIMD instruction treats 8 particles at once and each lane sums its own
   * row in family order; short rows are padded with weightless bonds. Only
   * the entries with stiffness are stored (about 72 % of a family with the
   * Huang micromodulus, which is 0 at the horizon's edge). Per
   * stored bond the kernel reads 16 bytes: the neighbour (4), |xi| in double
   * precision (8; the reference state stays force-free) and the stiffness in
   * single precision (4). With AVX-512, 1/|y| is the hardware estimate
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

    /// The bonds with stiffness of @p family, their lengths from @p particles.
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
    static constexpr std::size_t bytes_per_bond = sizeof(unsigned int) + sizeof(double) + sizeof(float);

    /**
     * force[2i..2i+1] = body_force[2i..2i+1] + internal force density, for the
     * particles of slices [slice_begin, slice_end). @p current: p = x + u.
     */
    void
    compute(const double *current, const double *body_force, double *force, std::size_t slice_begin,
            std::size_t slice_end) const;

    /// The whole force, in parallel over slices.
    void
    compute(const std::vector<double> &current, const std::vector<double> &body_force,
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
    std::vector<double>       length;
    std::vector<float>        stiffness;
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
