#pragma once

#include <pdfe/pd/model.h>
#include <pdfe/solvers/parameters.h>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace pdfe::solvers
{
  /// What one solve did.
  struct Result
  {
    /// ADR iterations, or the linear iterations of the implicit solver
    unsigned int iterations = 0;
    bool         converged  = false;
    double       residual   = 0;  ///< ||F|| / reference at the end
    double       reference  = 0;  ///< ||F_ext|| or ||reaction|| (implicit: ||f||)
    double       bond_evaluations = 0;  ///< ADR: force-kernel bond evaluations
    double       seconds    = 0;  ///< the whole solve() call
    /// CG iterations (1 for a direct solve; 0 for ADR)
    unsigned int linear_iterations = 0;
    /// implicit: assembly and preconditioner or factorisation (ADR: 0)
    double       setup_seconds = 0;
    /// implicit: CG or the triangular solves (ADR: its relaxation)
    double       solve_seconds = 0;
    /// ADR under a per-iteration protocol: stopped by IterationControl
    bool         stopped = false;
  };

  /// The degrees of freedom 2 i + c held at given values.
  struct FixedDofs
  {
    std::vector<unsigned int> dofs;    ///< sorted
    std::vector<double>       values;
  };

  /**
   * A quasi-static PD solver: the displacement u (2 per particle) in
   * equilibrium with a body force density, with some degrees of freedom
   * held. Made by make_solver().
   */
  class QuasiStaticSolver
  {
  public:
    virtual ~QuasiStaticSolver() = default;

    /**
     * @param body_force b (2 per particle) [N/m^3]
     * @param fixed the held degrees of freedom and their values
     * @param remove_rigid_modes a problem without supports: the result has no
     *   volume-weighted rigid motion, and the rigid part of the load (the
     *   discrete traction's small imbalance) is taken as the gauge's reaction
     * @param u the start value (ADR), overwritten with the result
     * @param log progress lines (may be null)
     * Throws NumericalFailure with a one-line message when no equilibrium
     * can be found (non-finite values, a singular system).
     */
    virtual Result
    solve(const std::vector<double> &body_force,
          const FixedDofs           &fixed,
          bool                       remove_rigid_modes,
          std::vector<double>       &u,
          std::ostream              *log) = 0;

    /**
     * Bonds broken since the last solve (family entries, both directions of
     * each): ADR's force kernel keeps its own copy of the stiffnesses.
     */
    virtual void
    bonds_broken(const std::vector<std::size_t> &entries) = 0;

    /// The method's name, as in `Solver/Method`.
    virtual std::string
    name() const = 0;
  };

  /**
   * The solver `parameters.method` names, on the PD model @p model (kept by
   * reference: it must outlive the solver; bonds broken between solves are
   * seen by the next one).
   */
  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters);
} // namespace pdfe::solvers
