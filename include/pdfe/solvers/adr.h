#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/particles.h>
#include <pdfe/solvers/solver.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace pdfe::solvers
{
  /**
   * Adaptive dynamic relaxation (Kilic & Madenci 2010; SPEC §5) with Δt = 1:
   * per-particle fictitious density, local-stiffness damping (18)-(20) from
   * global reductions in a fixed order (bitwise the same for any number of
   * threads), velocity-Verlet updates (21)-(23). Converged when
   * ||F||_2 <= tolerance ||F_ext||_2 over the free degrees of freedom, with
   * F_ext the body force, or the reaction force under displacement control.
   */
  class AdrSolver : public QuasiStaticSolver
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
          std::ostream              *log) const override;

    std::string
    name() const override
    {
      return "adr";
    }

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
