#pragma once

#include <pdfe/base/exceptions.h>

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/particles.h>
#include <pdfe/solvers/solver.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <mpi.h>
#include <string>
#include <vector>

namespace pdfe::pd
{
  struct LocalParticles;
  class Halo;
  struct Ranges;
} // namespace pdfe::pd

namespace pdfe::solvers
{
  /// The velocity-Verlet factors of a damping c: v <- keep v + push F / lambda.
  struct Damping
  {
    double keep = 1; ///< the factor of v
    double push = 1; ///< the factor of F / lambda
  };

  /**
   * ADR's damping (18), c = 2 sqrt(w^T K w / w^T w) with the local stiffness
   * estimate (20) in w^T K w, w the motion of the relaxation (doc/theory.md
   * §5.2): 0 in the first iteration and where either sum is not positive,
   * kept below critical (1.999).
   */
  inline Damping
  adr_damping(const bool first, const double uku, const double uu)
  {
    double c = 0;
    if (!first && uku > 0 && uu > 0)
      c = std::min(2 * std::sqrt(uku / uu), 1.999);
    return {(2 - c) / (2 + c), 2 / (2 + c)};
  }

  /**
   * Adaptive dynamic relaxation (Kilic & Madenci 2010; doc/theory.md §5) with Δt = 1:
   * per-particle fictitious density, local-stiffness damping (18)-(20) over
   * the motion since the solve's start, from global reductions in a fixed
   * order (bitwise the same for any number of threads), velocity-Verlet
   * updates (21)-(23). Converged when
   * ||F||_2 <= tolerance ||F_ext||_2 over the free degrees of freedom, with
   * F_ext the body force, or the reaction force under displacement control.
   */
  class AdrSolver : public QuasiStaticSolver
  {
  public:
    /**
     * @param peak_micromodulus c0, for the paper's global density
     */
    AdrSolver(const pd::Particles &particles, const pd::Family &family, const pd::Bonds &bonds,
              const Parameters &parameters, double peak_micromodulus);

    /// On the PD model @p model (the registry's constructor).
    AdrSolver(const pd::Model &model, const Parameters &parameters, const Loading &loading);

    /**
     * ADR on one rank's share of a distributed model (doc/theory.md §18.5):
     * the rows of @p local, the ghosts' displacements brought by @p halo
     * before every force evaluation, every sum, extremum and guard over all
     * ranks. solve() (without a protocol) is then collective; its
     * displacement holds the owned particles, then the ghosts (2 each), and
     * its fixed degrees of freedom are local ones of owned particles. The
     * owned displacements are bitwise those of the serial run.
     */
    AdrSolver(const pd::LocalParticles &local, const pd::Bonds &bonds, const Parameters &parameters,
              double peak_micromodulus, const pd::Halo &halo);
    /**
     * ADR on the PD model @p model that every rank of @p communicator holds
     * whole (doc/theory.md §18.6): rank r iterates on the particles
     * [ranges.first[r], ranges.first[r + 1]) with a halo, as the constructor
     * above. solve() and run_stage() take and give whole vectors, as in
     * serial, and their results are bitwise serial: the owned displacements
     * are gathered after the solve, and after every iteration of a protocol
     * that breaks bonds (which the replicated model then does, the same on
     * every rank). Collective, as are its solves.
     */
    AdrSolver(const pd::Model &model, const Parameters &parameters, const pd::Ranges &ranges, MPI_Comm communicator);
    ~AdrSolver() override;

    /// The ghosts of every rank (0 in serial). Collective on a shared model.
    std::uint64_t
    n_ghosts() const;

    /**
     * Relaxes @p displacement (2 per particle; the start value, overwritten
     * with the result) under the body force density @p body_force and the
     * fixed degrees of freedom @p fixed. With @p remove_rigid_modes (a problem
     * without supports) the volume-weighted rigid motion is projected out of
     * u and v, and out of F, every iteration: the rigid part of F is the
     * reaction of that gauge (a small load imbalance of the discrete
     * traction, or the net force of non-symmetric bonds).
     * (ADR writes no log: the driver reports progress through its StageObserver.)
     * Throws NumericalFailure on non-finite values, naming particle and iteration.
     */
    Result
    solve(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
          std::vector<double> &displacement, std::ostream *log) override;

    /**
     * A per-iteration protocol (the paper's): the load factor of iteration n
     * and, after every update of u, a hook that may break bonds and stop.
     */
    struct IterationControl
    {
      /// the load factor of iteration n; converged only once it reaches final_factor
      std::function<double(unsigned int)> load_factor;
      double                              final_factor = 1; ///< the load factor at the end
      /**
       * The smallest reference of the convergence test, and under the control
       * the largest reference met so far: once a crack has cut the body, the
       * reaction can vanish, and with it a relative test.
       */
      double reference_floor = 0;
      /// the values of FixedDofs::dofs at a load factor
      std::function<std::vector<double>(double)> fixed_values;
      /// What after_iteration asks for.
      enum class Next
      {
        go_on,
        reload, ///< the body force changed (debris lost its load): read it again
        stop
      };
      /**
       * After iteration n at load factor t with the new u and the relative
       * residual of the iteration: breaks bonds, appending the entries to
       * @p broken.
       */
      std::function<Next(unsigned int n, double t, double residual, const std::vector<double> &u,
                         std::vector<std::size_t> &broken)>
        after_iteration;
      /**
       * Whether after_iteration reads u after iteration n (to record a
       * state): on a shared model the ranks' displacements are gathered only
       * then (otherwise after_iteration sees u as it was). Empty: always.
       */
      std::function<bool(unsigned int n)> reads_state;
      /**
       * The solve starts from an equilibrium at which bonds broke: the
       * damping (18) weighs the motion from it, not u (doc/theory.md §5.2).
       */
      bool from_equilibrium = false;
    };

    /**
     * solve() under @p control: the body force is load_factor(n) x
     * @p body_force, the fixed values those of fixed_values(load_factor(n)).
     */
    Result
    solve(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
          std::vector<double> &displacement, std::ostream *log, const IterationControl &control);

    void
    bonds_broken(const std::vector<std::size_t> &entries) override;

    /**
     * ADR breaks bonds after every iteration (the paper's way): under a ramp
     * the load factor grows every iteration; otherwise it is held while ADR
     * relaxes and bonds break, until equilibrium with no bond above s0.
     * The pieces are checked at most every 20 iterations after bonds broke.
     */
    StageResult
    run_stage(const LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u, StageObserver &observer) override;

    /**
     * ADR's own model at load factor 1 (doc/theory.md §12): ADR relaxes from
     * the implicit solver's solution, which is a different model with
     * `paper` partial volumes (§6).
     */
    Result
    linear_response(const pd::LoadedBody &body, const Parameters &linear) override;

    /**
     * The convergence reference (the largest reaction met so far) and the
     * densities: they are those of the bonds the run started with, which a
     * restart after fracture or softening no longer has.
     */
    std::vector<double>
    saved_state() const override;

    /// Restores saved_state(), also on another number of ranks.
    void
    restore_state(const std::vector<double> &state) override;

    /**
     * The force (13) of the model's bonds at the held particles, which
     * every rank holds whole; for a free body the gauge's share is the
     * rigid part of F that ADR takes out (doc/theory.md §4).
     */
    Reaction
    reaction(const pd::LoadedBody &body, const std::vector<double> &u, double factor) const override;

    std::string
    name() const override
    {
      return "adr";
    }

  private:
    /// a shared model's share on this rank (null otherwise); first, as the references below may point into it
    struct Share;
    std::unique_ptr<Share> share;

    const pd::Particles &particles;
    const pd::Family    &family;
    const pd::Bonds     &bonds;
    const Parameters     parameters;
    std::vector<double>  lambda;
    pd::ForceKernel      kernel;
    /// distributed: this rank's share and its halo (null: serial)
    const pd::LocalParticles *local = nullptr;
    const pd::Halo           *halo  = nullptr;

    MPI_Comm
    communicator() const;

    /// The global id of row @p i (serial: i).
    std::uint64_t
    gid(std::size_t i) const;

    /// The fictitious densities lambda (doc/theory.md §5.1) of the rows.
    void
    set_densities(double peak_micromodulus);
    /**
     * The smallest reference of the convergence test under a protocol: the
     * largest met so far, so that a crack that unloads the body does not
     * make the relative test unreachable.
     */
    double reference_floor = 0;

    /**
     * body.break_bonds() under @p u; on a shared model from the ranks'
     * search of their rows in the state of the solve (collective).
     */
    std::size_t
    break_bonds(pd::LoadedBody &body, const std::vector<double> &u) const;
    /// Adds the iterations and times of @p solve to the stage's.
    static void
    accumulate(StageResult &r, const Result &solve);

    /// The stage's load factor reached and its end, from its last solve.
    StageResult &
    finish(StageResult &r, const LoadStage &stage) const;

    /// solve() on a shared model: the whole vectors to this rank's share and back.
    Result
    solve_share(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
                std::vector<double> &displacement, const IterationControl *control);
    Result
    iterate(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
            std::vector<double> &displacement, const IterationControl *control);
  };

} // namespace pdfe::solvers
