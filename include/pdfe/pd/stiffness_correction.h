#pragma once

#include <pdfe/base/registry.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <string>
#include <vector>

namespace pdfe::pd
{
  class Halo;

  /// What a correction did.
  struct CorrectionReport
  {
    bool         applied    = false; ///< the bonds were scaled
    double       min_factor = 1;     ///< the smallest bond factor
    double       max_factor = 1;     ///< the largest bond factor
    unsigned int n_limited  = 0;     ///< tensor: particles whose fit was limited to keep bonds stiff
  };

  /**
   * A correction of the bond stiffnesses so that the discrete PD model has
   * the continuum's elastic energy under uniform strain (beyond the paper).
   * Each correction is one file under source/pd/stiffness_correction/ that
   * registers itself in StiffnessCorrectionRegistry.
   */
  class StiffnessCorrection
  {
  public:
    virtual ~StiffnessCorrection() = default;

    /**
     * The factor g_ij of every family entry (aligned with Family::neighbours,
     * the same for (i, j) and (j, i)); empty: the bonds stay as they are.
     * A correction that limits its fit counts the particles in
     * @p report.n_limited (its own rows).
     *
     * On one of several MPI ranks (doc/theory.md §18.3) @p family holds the
     * rows of the owned particles, @p particles the owned particles and then
     * the ghosts, and @p halo copies per-particle values to the ghosts; a
     * correction that combines values of both ends of a bond must send its
     * per-particle values through it. Serial: @p halo is null.
     */
    virtual std::vector<double>
    bond_factors(const Particles &particles, const Family &family, double youngs_modulus, const Bonds &bonds,
                 CorrectionReport &report, const Halo *halo) const = 0;
  };

  /// The stiffness corrections by name (Peridynamics/Stiffness correction).
  using StiffnessCorrectionRegistry = Registry<StiffnessCorrection>;

  /// Scales every bond's stiffness by the factors of the correction named
  /// @p correction (a name in StiffnessCorrectionRegistry); with a @p halo,
  /// the rows of this rank, and the report over all ranks.
  CorrectionReport
  apply_stiffness_correction(const std::string &correction, const Particles &particles, const Family &family,
                             double youngs_modulus, Bonds &bonds, const Halo *halo = nullptr);
} // namespace pdfe::pd

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::pd::StiffnessCorrection>)
