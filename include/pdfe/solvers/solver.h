#pragma once

#include <pdfe/base/reaction.h>
#include <pdfe/base/registry.h>
#include <pdfe/pd/loaded_body.h>
#include <pdfe/pd/model.h>
#include <pdfe/solvers/load_protocol.h>
#include <pdfe/solvers/parameters.h>

#include <cstdint>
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
    unsigned int iterations       = 0;
    bool         converged        = false; ///< reached the tolerance
    double       residual         = 0;     ///< ||F|| / reference at the end
    double       reference        = 0;     ///< ||F_ext|| or ||reaction|| (implicit: ||f||)
    double       bond_evaluations = 0;     ///< ADR: force-kernel bond evaluations
    double       seconds          = 0;     ///< the whole solve() call
    /// CG iterations (1 for a direct solve; 0 for ADR)
    unsigned int linear_iterations = 0;
    /// implicit: assembly and preconditioner or factorisation (ADR: 0)
    double setup_seconds = 0;
    /// implicit: CG or the triangular solves (ADR: its relaxation)
    double solve_seconds = 0;
    /// ADR under a per-iteration protocol: stopped by IterationControl
    bool stopped = false;
  };

  /// What one load stage did (QuasiStaticSolver::run_stage()).
  struct StageResult
  {
    double       factor     = 0; ///< the load factor reached
    unsigned int iterations = 0; ///< ADR iterations or linear solves of the stage
    /// in equilibrium at `factor` with no bond above the critical stretch
    bool        equilibrium = false;
    bool        stopped     = false; ///< by a stop request (SIGINT, SIGTERM)
    std::string failure;             ///< a numerical failure, one line; empty when none
    /// the stage stopped for the mesh to be refined, then run again (coupling::HybridSolver::refinement())
    bool   remesh = false;
    Result last; ///< the last solve
    // the stage's totals
    double       setup_seconds     = 0; ///< solver set-up (implicit: assembly, preconditioner)
    double       solve_seconds     = 0; ///< the solves
    double       bond_evaluations  = 0; ///< ADR: force-kernel bond evaluations
    unsigned int linear_iterations = 0; ///< implicit: linear iterations of the stage
  };

  /// The driver's view of a stage while it runs.
  class StageObserver
  {
  public:
    virtual ~StageObserver() = default;

    /**
     * Called after every iteration or linear solve (the observer decides
     * when to print): iterations of the stage so far, bonds broken in it,
     * the load factor, the relative residual of the last iteration or solve.
     */
    virtual void
    progress(unsigned int iterations, std::size_t broken, double factor, double residual) = 0;

    /// A ramp's state on its way (every so many iterations), to record.
    virtual void
    intermediate_state(double factor, const std::vector<double> &u, unsigned int iterations) = 0;

    /// A line of the log about the stage (a switch of the hybrid's FE cells to PD).
    virtual void
    note(const std::string &)
    {}
  };

  /// The degrees of freedom 2 i + c held at given values.
  struct FixedDofs
  {
    std::vector<unsigned int> dofs;   ///< sorted
    std::vector<double>       values; ///< the values they are held at, in the order of dofs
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
    solve(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
          std::vector<double> &u, std::ostream *log) = 0;

    /**
     * Bonds broken since the last solve (family entries, both directions of
     * each): ADR's force kernel keeps its own copy of the stiffnesses.
     */
    virtual void
    bonds_broken(const std::vector<std::size_t> &entries) = 0;

    /**
     * One stage of a load protocol on @p body (doc/theory.md §5.3, §12):
     * equilibrium at the stage's load factor with the bonds that break on the
     * way, from the start value @p u (overwritten). Ends early, with the
     * reason in the result, on a failed specimen, a stop request or a
     * numerical failure; never throws for these.
     */
    virtual StageResult
    run_stage(const LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u, StageObserver &observer) = 0;

    /**
     * The elastic shortcut (doc/theory.md §12): the small-strain state of
     * @p body at load factor 1 with its bonds as they are, by one linear
     * solve with @p linear (an implicit solver's parameters); kept for
     * elastic_state(). Throws NumericalFailure as solve() does.
     */
    virtual Result
    linear_response(const pd::LoadedBody &body, const Parameters &linear);

    /// Sets @p u, and the solver's own state, to @p factor times the linear response.
    virtual void
    elastic_state(double factor, std::vector<double> &u);

    /// Scales @p u, and the solver's own state, by @p ratio: the elastic prediction at another load factor.
    virtual void
    scale_state(double ratio, std::vector<double> &u);

    /// The state a checkpoint must keep between stages (ADR: its convergence reference).
    virtual std::vector<double>
    saved_state() const
    {
      return {};
    }

    /// Restores saved_state().
    virtual void
    restore_state(const std::vector<double> &)
    {}

    /**
     * The reaction of the held rows of the system this solver solves
     * (doc/theory.md §9), in the state @p u (2 per particle) of @p body at
     * load factor @p factor: R = K q - f on them, what a System's residual()
     * gives for its held rows. The state is that of the last solve,
     * elastic_state() or scale_state(), and the pins are those of the last
     * solve (the hybrid reads its own unknowns, of which @p u is the
     * particles' view).
     */
    virtual Reaction
    reaction(const pd::LoadedBody &body, const std::vector<double> &u, double factor) const = 0;

    /// The method's name, as in `Solver/Method`.
    virtual std::string
    name() const = 0;

  protected:
    std::vector<double> unit_response; ///< linear_response(): u at load factor 1
  };

  /**
   * The reaction (doc/theory.md §9) of a PD system in the state where its
   * internal force is @p internal_force and its load @p load [N, 2 per
   * particle]: -(f_int + f) summed per load over the prescribed degrees of
   * freedom of @p model, and into the pins over the degrees of freedom that
   * @p pinned marks (empty: none); the rest into the residual.
   */
  Reaction
  pd_reaction(const pd::Model &model, const std::vector<double> &internal_force, const std::vector<double> &load,
              const std::vector<std::uint8_t> &pinned = {});

  /**
   * The quasi-static solvers, each registered in its own file, made from the
   * PD model (kept by reference: it must outlive the solver; bonds broken
   * between solves are seen by the next one), the Solver parameters and the
   * Loading parameters.
   */
  using SolverRegistry = Registry<QuasiStaticSolver, const pd::Model &, const Parameters &, const Loading &>;

  /// The solver `parameters.method` names, on @p model.
  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters, const Loading &loading = Loading());
} // namespace pdfe::solvers

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::solvers::QuasiStaticSolver, const pdfe::pd::Model &,
                                     const pdfe::solvers::Parameters &, const pdfe::solvers::Loading &>)
