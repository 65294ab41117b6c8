#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/point.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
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
   * @p cracks (doc/theory.md §3). Returns the number of bonds (pairs)
   * broken; their family entries (both directions) are appended to
   * @p entries unless it is null.
   */
  std::size_t
  cut_bonds(const Particles &particles, const Family &family, const std::vector<Polyline> &cracks, Bonds &bonds,
            std::vector<std::size_t> *entries = nullptr);

  /// The bond stretch s = (|y| - |xi|) / |xi| of entry @p b = (i, j) (6).
  inline double
  stretch(const Particles &particles, const Family &family, const std::vector<double> &u, const unsigned int i,
          const std::size_t b)
  {
    const unsigned int j  = family.neighbours[b];
    const auto        &x  = particles.position;
    const double       y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
    const double       y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
    const double       l  = reference_length(x, i, j);
    return (std::sqrt(y0 * y0 + y1 * y1) - l) / l;
  }

  /**
   * The linearised bond stretch e . (u_j - u_i) / |xi|, e = xi / |xi|, of
   * entry @p b = (i, j): the stretch of the small-displacement model, which
   * a rotation does not change (doc/theory.md §12).
   */
  inline double
  linearized_stretch(const Particles &particles, const Family &family, const std::vector<double> &u,
                     const unsigned int i, const std::size_t b)
  {
    const unsigned int j = family.neighbours[b];
    const auto        &x = particles.position;
    const double       l = reference_length(x, i, j);
    return ((x[2 * j] - x[2 * i]) * (u[2 * j] - u[2 * i]) +
            (x[2 * j + 1] - x[2 * i + 1]) * (u[2 * j + 1] - u[2 * i + 1])) /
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
  stretch(const Kinematics kinematics, const Particles &particles, const Family &family, const std::vector<double> &u,
          const unsigned int i, const std::size_t b)
  {
    return kinematics == Kinematics::linearized ? linearized_stretch(particles, family, u, i, b) :
                                                  stretch(particles, family, u, i, b);
  }

  /**
   * False only where the stretch of entry @p b = (i, j) under @p kinematics
   * is certainly at most @p threshold > 0: a test on squares, without the
   * square root and the hypot of stretch(), for the breaking search. The
   * squares of the same differences agree with stretch()'s |y| and |xi| to a
   * few 1e-16 relative; the margin of 1e-9 is far wider, so whenever this is
   * false, stretch() <= threshold in floating point too, and the search
   * decides the same bonds.
   */
  inline bool
  may_exceed(const Kinematics kinematics, const Particles &particles, const Family &family,
             const std::vector<double> &u, const unsigned int i, const std::size_t b, const double threshold)
  {
    if (!(threshold > 0))
      return true;
    const unsigned int j  = family.neighbours[b];
    const auto        &x  = particles.position;
    const double       dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1];
    const double       du = u[2 * j] - u[2 * i], dv = u[2 * j + 1] - u[2 * i + 1];
    const double       l2 = (dx * dx + dy * dy) * (1 - 1e-9);
    if (kinematics == Kinematics::linearized)
      return dx * du + dy * dv > threshold * l2;
    // y as stretch() forms it
    const double y0 = x[2 * j] + u[2 * j] - x[2 * i] - u[2 * i];
    const double y1 = x[2 * j + 1] + u[2 * j + 1] - x[2 * i + 1] - u[2 * i + 1];
    return y0 * y0 + y1 * y1 > (1 + threshold) * (1 + threshold) * l2;
  }

  /**
   * True when the force-carrying bonds of particle @p i (entries with
   * weight[b] > 0) all lie along one line: after fracture a mechanism of the
   * linear stiffness across that line. False for a particle without such bonds.
   */
  template <typename Weights>
  bool
  bonds_along_one_line(const Particles &particles, const Family &family, const Weights &weight, const unsigned int i)
  {
    const auto &x    = particles.position;
    double      t[3] = {0, 0, 0};
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      if (weight[b] > 0)
        {
          const unsigned int j  = family.neighbours[b];
          const double       l  = reference_length(x, i, j);
          const double       ex = (x[2 * j] - x[2 * i]) / l;
          const double       ey = (x[2 * j + 1] - x[2 * i + 1]) / l;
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
  pair_energy(const Particles &particles, const Bonds &bonds, const unsigned int i, const unsigned int j,
              const std::size_t b, const std::size_t r, const double e)
  {
    return (particles.volume[i] * bonds.stiffness[b] + particles.volume[j] * bonds.stiffness[r]) * e * e / 4;
  }

  /**
   * How a bond fails (doc/theory.md §3.2): its critical stretch s* (per
   * family entry: the continuum s0, or the discrete calibration of §3.3) and
   * the law. Brittle: the bond carries its full force up to s* and none
   * after. Bilinear: linear up to the peak s_p, then linear softening to
   * s_f, with damage d(kappa) on the largest stretch kappa reached
   * (irreversible; secant unloading and reloading, also in compression),
   * broken for ever at s_f. The area under the envelope, (1/2) s_p s_f per
   * unit K l^2, is (1/2) s*^2, the brittle bond's fracture energy, for every
   * s_p: s_p = alpha s*, s_f = s* / alpha from the softening ratio alpha, or
   * s_p = f_t / E from a tensile strength and s_f = s*^2 / s_p.
   *
   * With @p teeth > 0 (the implicit solver's sequentially linear analysis,
   * §3.4) the envelope is replaced by a saw-tooth of positive secant
   * stiffnesses: tooth j = 0 .. N-1 carries the fraction d_j of the intact
   * stiffness up to its peak sigma_j, then the bond drops to tooth j + 1
   * (after the last: broken). kappa is then the peak of the last tooth
   * passed (0 before the first), and the saw-tooth dissipates exactly the
   * envelope's (1/2) s_p s_f.
   */
  struct BondLaw
  {
    /// How a bond fails.
    enum class Kind
    {
      brittle,
      bilinear
    };
    Kind                kind            = Kind::brittle; ///< brittle or bilinear (doc/theory.md §3.2)
    double              softening_ratio = 0.5;           ///< alpha (bilinear, without a peak stretch)
    double              peak_stretch    = 0;             ///< f_t / E; 0: alpha s*
    unsigned int        teeth           = 0;             ///< bilinear: N teeth of the saw-tooth; 0: the envelope itself
    std::vector<double> critical;                        ///< s* per family entry

    /// The same s* for all @p n_entries entries.
    static BondLaw
    brittle(double critical_stretch, std::size_t n_entries);

    /// s_p of entry @p b: where the bond first loses stiffness (brittle: s*).
    double
    peak(const std::size_t b) const
    {
      return kind == Kind::brittle ? critical[b] : peak_stretch > 0 ? peak_stretch : softening_ratio * critical[b];
    }
    /// s_f of entry @p b: where the envelope reaches zero force (brittle: s*).
    double
    final(const std::size_t b) const
    {
      const double s = critical[b];
      return kind == Kind::brittle ? s : peak_stretch > 0 ? s * s / peak_stretch : s / softening_ratio;
    }
    /**
     * The stretch above which entry @p b, with largest stretch @p kappa,
     * changes next: brittle s*; the envelope max(s_p, kappa); the
     * saw-tooth the peak of the tooth it is on.
     */
    double
    threshold(const std::size_t b, const double kappa) const
    {
      if (kind == Kind::brittle)
        return critical[b];
      if (teeth == 0)
        return std::max(peak(b), kappa);
      return kappa <= 0 ? peak(b) : tooth(b, kappa).peak;
    }
    /**
     * kappa of entry @p b after a change at the stretch @p s (above
     * threshold()): the envelope s, the saw-tooth the peak of the tooth it
     * was on (one tooth per change).
     */
    double
    advanced(const std::size_t b, const double kappa, const double s) const
    {
      return teeth == 0 ? s : threshold(b, kappa);
    }
    /// 1 - d(kappa) of entry @p b: the fraction of its stiffness left (0: broken).
    double
    integrity(std::size_t b, double kappa) const;
    /**
     * The energy entry @p b has dissipated once its largest stretch is
     * @p kappa, per unit K l^2 (K the pair stiffness (V_i k_ij + V_j k_ji) / 2):
     * the envelope (1/2) s_p s_f (kappa - s_p) / (s_f - s_p) while it softens,
     * the saw-tooth sum_{k < j} (1/2) (d_k - d_{k+1}) sigma_k^2 over the teeth
     * passed; (1/2) s_p s_f once broken (brittle: (1/2) s*^2 at s*, 0 before).
     */
    double
    dissipation(std::size_t b, double kappa) const;

    /// Tooth j of a bond's saw-tooth: its peak and the stiffness fraction on it.
    struct Tooth
    {
      unsigned int index    = 0; ///< j, 0 ... teeth
      double       peak     = 0; ///< sigma_j
      double       fraction = 1; ///< d_j (1 on tooth 0)
    };
    /// The tooth entry @p b is on with largest stretch @p kappa (index teeth: broken).
    Tooth
    tooth(std::size_t b, double kappa) const;
    /**
     * The saw-tooth of N = @p teeth teeth for s_f / s_p = @p ratio, in units of
     * s_p: peaks sigma_j and fractions d_j (d_N = 0 appended). Equal force drops
     * F_j = 1 - j / N, peaks on the envelope sigma_j = r - F_j (r - 1), d_j =
     * F_j / sigma_j; the peaks j >= 1 then raised by one factor so that the
     * teeth dissipate sum_j (1/2) (d_j - d_{j+1}) sigma_j^2 = r / 2 (the ripple
     * of Rots' sequentially linear analysis; doc/theory.md §3.4).
     */
    static std::pair<std::vector<double>, std::vector<double>>
    saw_tooth(double ratio, unsigned int teeth);
  };

  /**
   * The discrete energy calibration (doc/theory.md §3.3): per family entry
   * b = (i, j), s*_b = sqrt((s*_i^2 + s*_j^2) / 2) with s*_i = sqrt(G0 / Gamma_i)
   * and Gamma_i = (1 / (2 V_i)) sum_j (1/2) K_ij l_ij^2 (2 / pi) l_ij over the
   * particle's force-carrying bonds (K_ij = (V_i k_ij + V_j k_ji) / 2, after
   * the stiffness correction): the energy per unit area of the bonds that
   * cross a line, averaged over the lines' positions and directions, is
   * G0. A particle without a force-carrying bond takes @p continuum (s0).
   */
  std::vector<double>
  discrete_critical_stretch(const Particles &particles, const Family &family, const Bonds &bonds,
                            const std::vector<unsigned int> &reverse, double fracture_energy, double continuum);

  /// What one breaking pass did.
  struct Breakage
  {
    /// force-carrying bonds (pairs) broken; the bonds beyond the horizon
    /// that count only in the damage break too, uncounted
    std::size_t n_broken = 0;
    /// pairs that lost stiffness without breaking (bilinear)
    std::size_t n_softened = 0;
    /// brittle: the strain energy of the broken pairs at breaking; bilinear:
    /// the energy dissipated by softening and breaking (the fracture work) [J]
    double energy = 0;
    /// the energy the bond law dissipates on the way (brittle: the broken
    /// pairs' strain energy at s*) [J]: G0 per crack area for a quasi-static crack
    double fracture_work = 0;
    /// the force-carrying pairs broken, as their entry (i, j) with i < j
    std::vector<std::size_t> carrying;
  };

  /**
   * Failure (9) under @p law: every intact bond (including those beyond delta
   * that only count in the damage) whose stretch exceeds its threshold
   * (BondLaw::threshold: brittle s*, bilinear the peak, kappa or the tooth's
   * peak; tension only) changes, in both directions, unless one of its
   * particles is marked in @p unbreakable (may be empty): brittle bonds and
   * bilinear bonds at the end of their law break for ever (mu = 0, no
   * stiffness); softening bonds take kappa = BondLaw::advanced() and the
   * stiffness (1 - d) k. The energy of a broken brittle pair is
   * (V_i k_ij + V_j k_ji) (|y| - |xi|)^2 / 4. @p changed_entries receives the
   * family entries whose stiffness changed (both directions). With
   * @p max_count > 0 only the @p max_count most over-stretched of them (the
   * largest stretch over threshold) change (sequentially linear analysis, with
   * the linearised stretch of @p kinematics; a saw-tooth bond drops one tooth).
   * The same bonds change for any number of threads.
   */
  Breakage
  break_overstretched(const Particles &particles, const Family &family, const std::vector<unsigned int> &reverse,
                      const std::vector<double> &u, const BondLaw &law, const std::vector<std::uint8_t> &unbreakable,
                      Bonds &bonds, std::vector<std::size_t> &changed_entries, std::size_t max_count = 0,
                      Kinematics kinematics = Kinematics::nonlinear);

  /// A bond (i, j) above its threshold (BondLaw::threshold), i < j by global id.
  struct Overstretched
  {
    double      ratio;   ///< s / threshold
    double      stretch; ///< s
    std::size_t entry;   ///< the family entry (i, j) of the whole model
  };

  /**
   * The candidates of break_overstretched(): the intact breakable bonds of the
   * rows of @p family above their threshold under @p u, in entry order. On a
   * rank's share of the model (doc/theory.md §18.6) @p family, @p bonds and
   * @p u are the rank's (ghosts' u current), @p gid gives each local
   * particle's global id and @p first_entry the whole model's entry of local
   * entry 0 (@p law and the entries returned are the model's, @p unbreakable
   * by global id); empty and 0: the whole model.
   */
  std::vector<Overstretched>
  overstretched(const Particles &particles, const Family &family, const Bonds &bonds, const std::vector<double> &u,
                const BondLaw &law, const std::vector<std::uint8_t> &unbreakable,
                Kinematics kinematics = Kinematics::nonlinear, const std::vector<std::uint64_t> &gid = {},
                std::size_t first_entry = 0);

  /// break_overstretched() with the candidates found (overstretched()).
  Breakage
  break_bonds(const Particles &particles, const Family &family, const std::vector<unsigned int> &reverse,
              const BondLaw &law, std::vector<Overstretched> candidates, Bonds &bonds,
              std::vector<std::size_t> &changed_entries, std::size_t max_count = 0);

  /**
   * The largest s / threshold over the intact breakable bonds (BondLaw::threshold:
   * the stretch at which a bond next changes, with its kappa), and the entry
   * where it occurs (sequentially linear analysis changes the worst bond first).
   * Negative when every such bond is compressed; (-infinity, n_entries) when
   * there is none.
   */
  std::pair<double, std::size_t>
  largest_stretch_ratio(const Particles &particles, const Family &family, const Bonds &bonds,
                        const std::vector<double> &u, const BondLaw &law, const std::vector<std::uint8_t> &unbreakable,
                        Kinematics kinematics = Kinematics::nonlinear);
} // namespace pdfe::pd
