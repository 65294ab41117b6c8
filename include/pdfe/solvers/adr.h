#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/particles.h>
#include <pdfe/scene/entries.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace pdfe::solvers
{
  /// The fictitious diagonal density lambda of ADR (SPEC §5).
  enum class FictitiousDensity
  {
    gershgorin,  ///< per particle, from the Gershgorin bound of the stiffness
    paper        ///< global (19): 1/4 pi delta^2 t c0 / dx_r
  };

  /// The quasi-static solver (subsection "Solver").
  struct Parameters
  {
    double            tolerance          = 1e-6;
    unsigned int      max_iterations     = 200000;
    FictitiousDensity density            = FictitiousDensity::gershgorin;
    unsigned int      progress_interval  = 2000;  ///< iterations between progress lines; 0 = none

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(scene::Entries &entries);
  };

  /// What one solve did.
  struct Result
  {
    unsigned int iterations = 0;
    bool         converged  = false;
    double       residual   = 0;  ///< ||F|| / reference at the end
    double       reference  = 0;  ///< ||F_ext|| or ||reaction||
    double       bond_evaluations = 0;
    double       seconds    = 0;
  };

  /// The degrees of freedom 2 i + c held at given values.
  struct FixedDofs
  {
    std::vector<unsigned int> dofs;    ///< sorted
    std::vector<double>       values;
  };

  /**
   * Adaptive dynamic relaxation (Kilic & Madenci 2010; SPEC §5) with Δt = 1:
   * per-particle fictitious density, local-stiffness damping (18)-(20) from
   * global reductions in a fixed order (bitwise the same for any number of
   * threads), velocity-Verlet updates (21)-(23). Converged when
   * ||F||_2 <= tolerance ||F_ext||_2 over the free degrees of freedom, with
   * F_ext the body force, or the reaction force under displacement control.
   */
  class AdrSolver
  {
  public:
    /**
     * @param peak_micromodulus c0, for the paper's global density
     */
    AdrSolver(const pd::Particles &particles,
              const pd::Family    &family,
              const pd::Bonds     &bonds,
              const Parameters    &parameters,
              double               peak_micromodulus);

    /**
     * Relaxes @p displacement (2 per particle; the start value, overwritten
     * with the result) under the body force density @p body_force and the
     * fixed degrees of freedom @p fixed. With @p remove_rigid_modes (a problem
     * without supports) the volume-weighted rigid motion is projected out of
     * u and v, and out of F, every iteration: the rigid part of F is the
     * reaction of that gauge (a small load imbalance of the discrete
     * traction, or the net force of non-symmetric bonds).
     * @p log receives progress lines (may be null).
     * Throws NumericalFailure on non-finite values, naming particle and iteration.
     */
    Result
    solve(const std::vector<double> &body_force,
          const FixedDofs           &fixed,
          bool                       remove_rigid_modes,
          std::vector<double>       &displacement,
          std::ostream              *log) const;

    /// The fictitious density lambda_i of every particle.
    const std::vector<double> &
    density() const
    {
      return lambda;
    }

  private:
    const pd::Particles &particles;
    const pd::Family    &family;
    const pd::Bonds     &bonds;
    const Parameters     parameters;
    std::vector<double>  lambda;
    const pd::ForceKernel kernel;
  };

} // namespace pdfe::solvers
