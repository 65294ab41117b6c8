#pragma once

#include <pdfe/solvers/solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <Epetra_CrsMatrix.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pdfe::solvers
{
  /**
   * The linearised PD stiffness in compressed rows, degrees of freedom 2 i + c,
   * with the held degrees of freedom eliminated: their rows and columns keep
   * only the diagonal, and the right-hand side is that of the correction
   * K du = f - K g (g: the held values, du = 0 where held).
   */
  struct StiffnessRows
  {
    std::vector<std::size_t>  offsets; ///< 2n + 1 row starts
    std::vector<unsigned int> columns; ///< sorted within each row
    std::vector<double>       values;  ///< the entries, in the order of columns
    std::vector<double>       rhs;     ///< the right-hand side of the rows

    /// The number of rows.
    std::size_t
    n_rows() const
    {
      return offsets.size() - 1;
    }
  };

  /**
   * Implicit quasi-static solution of small-displacement bond-based PD
   * (doc/theory.md §6). Linearised about the reference state, bond (i, j) gives
   * particle i the force w_ij e e^T (u_j - u_i), e = xi / |xi|, with the
   * pair stiffness w_ij = (V_i k_ij + V_j k_ji) / 2 [N/m] (k: Bonds::stiffness):
   * the momentum-conserving symmetric average where the paper's partial
   * volumes give V_i k_ij != V_j k_ji, and exactly V_i k_ij for symmetric
   * partial volumes and the stiffness corrections. The stiffness K (force
   * units, symmetric, rigid motions in its null space) is assembled row by
   * row and K u = f, f_i = V_i b_i, solved by CG with smoothed-aggregation
   * AMG or by a sparse Cholesky factorisation.
   *
   * Without supports the load is made self-equilibrated (its volume-weighted
   * rigid part, the gauge's reaction as in ADR, is removed), three degrees
   * of freedom are pinned (rigid_motion_pins(); likewise the rigid motions
   * that rollers leave free), and the rigid motion is removed from u, so the
   * result is in ADR's gauge. Bonds are read at each solve(): breaking bonds
   * between solves needs no update.
   *
   * Over the ranks of a communicator (doc/theory.md §18.7) each rank
   * assembles the rows of an even share of the particles (the right-hand
   * side is gathered whole); CG and its AMG run over the ranks on those
   * rows, and every rank then takes the whole solution. It agrees with one
   * rank's to the CG tolerance, not bitwise. The direct solver (also the
   * fallback when CG fails) assembles the whole K on each rank.
   */
  class ImplicitSolver : public QuasiStaticSolver
  {
  public:
    /// CHOLMOD's factor, kept within a load stage and downdated for broken bonds (doc/theory.md §6).
    struct DirectFactor;

    /// CG's AMG hierarchy, kept within a load stage (doc/theory.md §6).
    struct Preconditioner
    {
      std::unique_ptr<Epetra_CrsMatrix> matrix; ///< the one it was built from (ML keeps a pointer)
      std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg; ///< ML's hierarchy
      std::size_t  n_rows           = 0;                              ///< the size of the matrix it was built for
      unsigned int first_iterations = 0;                              ///< CG iterations of the first solve with it
      unsigned int last_iterations  = 0;                              ///< CG iterations of the last solve with it
    };

    /// The implicit solver of the bonds @p bonds of @p family.
    ImplicitSolver(const pd::Particles &particles, const pd::Family &family, const pd::Bonds &bonds,
                   const Parameters &parameters);

    /// On the PD model @p model (the registry's constructor), CG over the ranks of @p communicator.
    ImplicitSolver(const pd::Model &model, const Parameters &parameters, const Loading &loading,
                   MPI_Comm communicator = MPI_COMM_SELF);

    /**
     * Solves K u = f (see QuasiStaticSolver::solve; @p u needs no start
     * value; pieces that come loose without load keep it). Result::residual is ||f - K u|| over the free and pinned
     * degrees of freedom relative to the norm of the right-hand side of the
     * held-values correction. Throws NumericalFailure naming the cause: a
     * loaded piece detached from the body or
     * the supports, CG without convergence, a direct solve with a relative
     * residual above 1e-8, a load that pushes against the pins.
     */
    Result
    solve(const std::vector<double> &body_force, const FixedDofs &fixed, bool remove_rigid_modes,
          std::vector<double> &u, std::ostream *log) override;

    /// Bonds are read at every solve: nothing to do.
    void
    bonds_broken(const std::vector<std::size_t> &) override
    {}

    /**
     * K u - f (doc/theory.md §6) on the prescribed rows, and on the pins,
     * frozen pieces and springs to ground of the last solve; for a free body
     * the gauge's share is the rigid part of the load taken out.
     */
    Reaction
    reaction(const pd::LoadedBody &body, const std::vector<double> &u, double factor) const override;

    /**
     * Sequentially linear analysis (doc/theory.md §12.2): solve, break the
     * Loading/Bonds per solve most over-stretched bonds (bilinear bonds: drop
     * one tooth of their saw-tooth each, §3.4), re-solve, until no bond is
     * above its threshold. A particle that hangs as a mechanism is released; a
     * loaded piece that is free to move ends the test (specimen failed).
     * Under load control, once the damaged body cannot carry what it carried
     * when the step began (its capacity, the load factor over the largest
     * linearised stretch / threshold, falls below that of the step's first
     * re-solve, by 5 % for softening bonds, after 10 re-solves) the crack
     * grows unstably: the specimen has failed, at the last equilibrium.
     */
    StageResult
    run_stage(const LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u, StageObserver &observer) override;

    std::string
    name() const override
    {
      return "implicit";
    }

    /**
     * The pair stiffness w_ij of every family entry [N/m]: the same value in
     * both directions of a bond, 0 for a broken bond.
     */
    std::vector<double>
    pair_stiffness() const;

    /// CHOLMOD factorisations made so far (`direct`): the others were downdates of the last.
    unsigned int
    factorisations() const
    {
      return n_factorisations;
    }

    /**
     * The rows of K with the degrees of freedom @p held (held[d] != 0)
     * eliminated as in StiffnessRows, right-hand side from the force
     * @p force (force units) and the held values @p values (per degree of
     * freedom). With nothing held: the whole, singular K. Only the rows of
     * the particles [@p first, @p last) are assembled (a rank's share,
     * doc/theory.md §18.7: the same bits as in the whole); the others are
     * empty, with right-hand side 0.
     */
    StiffnessRows
    assemble(const std::vector<std::uint8_t> &held, const std::vector<double> &values, const std::vector<double> &force,
             std::size_t first = 0, std::size_t last = static_cast<std::size_t>(-1)) const;

    /**
     * The rows [@p first, @p last) of K as a Trilinos matrix over the ranks of
     * @p communicator (each rank gives its own contiguous range; the whole by
     * default, on one rank), its domain and range the rows' map.
     */
    static std::unique_ptr<Epetra_CrsMatrix>
    to_epetra(const StiffnessRows &rows, std::size_t first = 0, std::size_t last = static_cast<std::size_t>(-1),
              MPI_Comm communicator = MPI_COMM_SELF);

    /// The elastic force f_int = -K u (force units), matrix-free.
    std::vector<double>
    internal_force(const std::vector<double> &u) const;

  private:
    /// assemble() with the pair stiffness @p w at hand, the rows of the
    /// particles [@p first, @p last) only (the others empty, their rhs 0)
    StiffnessRows
    assemble(const std::vector<double> &w, const std::vector<std::uint8_t> &held, const std::vector<double> &values,
             const std::vector<double> &force, std::size_t first, std::size_t last) const;

    /// How the pieces of the body are held in a solve.
    struct Holds
    {
      /// per particle: 1 frozen where it is (an unsupported, unloaded piece),
      /// 2 a weak spring to ground (its intact bonds lie along one line)
      std::vector<std::uint8_t> frozen;
      std::vector<unsigned int> pins; ///< degrees of freedom pinned against free rigid motions
    };

    /**
     * The holds of every piece (pieces joined by the bonds with @p w > 0):
     * see the comment in the implementation. Throws NumericalFailure for a
     * piece driven by its load along a rigid motion that nothing holds.
     */
    Holds
    hold_pieces(const std::vector<double> &w, const std::vector<std::uint8_t> &prescribed,
                const std::vector<double> &body_force, bool free_body) const;

    /// internal_force() with the pair stiffness @p w at hand.
    std::vector<double>
    internal_force(const std::vector<double> &w, const std::vector<double> &u) const;

    /// The true residual f - K u over the degrees of freedom not in @p prescribed.
    double
    residual_norm(const std::vector<double> &force, const std::vector<std::uint8_t> &prescribed,
                  const std::vector<double> &u) const;

    Holds last_holds; ///< the holds of the last solve, for reaction()

    const pd::Particles             &particles;
    const pd::Family                &family;
    const pd::Bonds                 &bonds;
    const Parameters                 parameters;
    Loading                          loading;                      ///< the batch and the re-solve limit of the SLA
    MPI_Comm                         communicator = MPI_COMM_SELF; ///< the ranks that share CG
    Preconditioner                   preconditioner;               ///< CG's AMG, kept within a stage
    std::shared_ptr<DirectFactor>    direct;                       ///< CHOLMOD's factor, kept within a stage
    unsigned int                     n_factorisations = 0;
    std::vector<unsigned int>        own_reverse; ///< built when the model holds none (no fracture)
    const std::vector<unsigned int> &reverse;     ///< the family entry (j, i) of entry (i, j)

    ImplicitSolver(const pd::Particles &particles, const pd::Family &family, const pd::Bonds &bonds,
                   const Parameters &parameters, const std::vector<unsigned int> &model_reverse);
  };
} // namespace pdfe::solvers
