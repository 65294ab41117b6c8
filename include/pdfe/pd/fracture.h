#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/point.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pdfe::pd
{
  /// A pre-existing crack: a polyline of at least two points [m].
  using Polyline = std::vector<dealii::Point<2>>;

  /**
   * For every family entry b = (i, j), the entry of (j, i) (the family
   * relation is symmetric).
   */
  std::vector<unsigned int>
  reverse_entries(const Family &family);

  /**
   * Breaks every bond whose reference segment [x_i, x_j] crosses one of the
   * @p cracks (doc/theory.md §3). Returns the number of bonds (pairs) broken.
   */
  std::size_t
  cut_bonds(const Particles             &particles,
            const Family                &family,
            const std::vector<Polyline> &cracks,
            Bonds                       &bonds);

  /// The bond stretch s = (|y| - |xi|) / |xi| of entry @p b = (i, j) (6).
  inline double
  stretch(const Particles           &particles,
          const Family              &family,
          const Bonds               &bonds,
          const std::vector<double> &u,
          const unsigned int         i,
          const std::size_t          b)
  {
    const unsigned int j  = family.neighbours[b];
    const auto        &x  = particles.position;
    const double       y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
    const double       y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
    return (std::sqrt(y0 * y0 + y1 * y1) - bonds.length[b]) / bonds.length[b];
  }

  /**
   * The linearised bond stretch e . (u_j - u_i) / |xi|, e = xi / |xi|, of
   * entry @p b = (i, j): the stretch of the small-displacement model, which
   * a rotation does not change (doc/theory.md §12).
   */
  inline double
  linearized_stretch(const Particles           &particles,
                     const Family              &family,
                     const Bonds               &bonds,
                     const std::vector<double> &u,
                     const unsigned int         i,
                     const std::size_t          b)
  {
    const unsigned int j = family.neighbours[b];
    const auto        &x = particles.position;
    const double       l = bonds.length[b];
    return ((x[2 * j] - x[2 * i]) * (u[2 * j] - u[2 * i]) + (x[2 * j + 1] - x[2 * i + 1]) * (u[2 * j + 1] - u[2 * i + 1])) /
           (l * l);
  }

  /// Which stretch decides breaking: the bond's (6), or the linearised one of the implicit solver.
  enum class Kinematics
  {
    nonlinear,
    linearized
  };

  /// The stretch of entry @p b = (i, j) under @p kinematics.
  inline double
  stretch(const Kinematics kinematics, const Particles &particles, const Family &family, const Bonds &bonds,
          const std::vector<double> &u, const unsigned int i, const std::size_t b)
  {
    return kinematics == Kinematics::linearized ? linearized_stretch(particles, family, bonds, u, i, b) :
                                                  stretch(particles, family, bonds, u, i, b);
  }

  /**
   * True when the force-carrying bonds of particle @p i (entries with
   * weight[b] > 0) all lie along one line: after fracture a mechanism of the
   * linear stiffness across that line. False for a particle without such bonds.
   */
  template <typename Weights>
  bool
  bonds_along_one_line(const Particles &particles,
                       const Family    &family,
                       const Bonds     &bonds,
                       const Weights   &weight,
                       const unsigned int i)
  {
    const auto &x = particles.position;
    double      t[3] = {0, 0, 0};
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      if (weight[b] > 0)
        {
          const unsigned int j  = family.neighbours[b];
          const double       ex = (x[2 * j] - x[2 * i]) / bonds.length[b];
          const double       ey = (x[2 * j + 1] - x[2 * i + 1]) / bonds.length[b];
          t[0] += weight[b] * ex * ex;
          t[1] += weight[b] * ex * ey;
          t[2] += weight[b] * ey * ey;
        }
    const double trace = t[0] + t[2];
    return trace > 0 && t[0] * t[2] - t[1] * t[1] < 1e-8 * trace * trace;
  }

  /**
   * The strain energy of the bond pair (i, j) = entries @p b and its reverse
   * @p r at the bond elongation @p e = |y| - |xi| [J]:
   * (V_i k_ij + V_j k_ji) e^2 / 4 (doc/theory.md §12, (40)).
   */
  inline double
  pair_energy(const Particles   &particles,
              const Bonds       &bonds,
              const unsigned int i,
              const unsigned int j,
              const std::size_t  b,
              const std::size_t  r,
              const double       e)
  {
    return (particles.volume[i] * bonds.stiffness[b] + particles.volume[j] * bonds.stiffness[r]) * e * e / 4;
  }

  /// What one breaking pass did.
  struct Breakage
  {
    /// force-carrying bonds (pairs) broken; the bonds beyond the horizon
    /// that count only in the damage break too, uncounted
    std::size_t n_broken = 0;
    double      energy   = 0;  ///< their strain energy at breaking [J]
    /// their strain energy at the critical stretch [J]: the fracture energy
    /// they dissipate when they break quasi-statically (G0 per crack area)
    double fracture_work = 0;
    /// the force-carrying pairs broken, as their entry (i, j) with i < j
    std::vector<std::size_t> carrying;
  };

  /**
   * Brittle failure (9): breaks, for ever, every intact bond (including
   * those beyond delta that only count in the damage) whose stretch exceeds @p critical_stretch (tension only), in both
   * directions, unless one of its particles is marked in @p unbreakable (may
   * be empty). The energy of a broken pair is
   * (V_i k_ij + V_j k_ji) (|y| - |xi|)^2 / 4.
   * @p broken_entries receives the family entries broken (both directions).
   * With @p max_count > 0 only the @p max_count most stretched of them break
   * (sequentially linear analysis, with the linearised stretch of @p kinematics). The same bonds break for any number of
   * threads.
   */
  Breakage
  break_overstretched(const Particles                 &particles,
                      const Family                    &family,
                      const std::vector<unsigned int> &reverse,
                      const std::vector<double>       &u,
                      double                           critical_stretch,
                      const std::vector<std::uint8_t> &unbreakable,
                      Bonds                           &bonds,
                      std::vector<std::size_t>        &broken_entries,
                      std::size_t                      max_count  = 0,
                      Kinematics                       kinematics = Kinematics::nonlinear);

  /**
   * The largest s / s0 over the intact breakable bonds, and the entry where
   * it occurs (sequentially linear analysis breaks the worst bond first).
   * Negative when every such bond is compressed; (-infinity, n_entries) when
   * there is none.
   */
  std::pair<double, std::size_t>
  largest_stretch_ratio(const Particles                 &particles,
                        const Family                    &family,
                        const Bonds                     &bonds,
                        const std::vector<double>       &u,
                        double                           critical_stretch,
                        const std::vector<std::uint8_t> &unbreakable,
                        Kinematics                       kinematics = Kinematics::nonlinear);
} // namespace pdfe::pd
