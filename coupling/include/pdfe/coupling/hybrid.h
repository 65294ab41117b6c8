#pragma once

#include <pdfe/coupling/parameters.h>
#include <pdfe/coupling/splice.h>
#include <pdfe/pd/model.h>
#include <pdfe/solvers/solver.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pdfe::coupling
{
  /**
   * The quasi-static solver of the hybrid body (doc/theory.md §17): the
   * splice system solved directly (UMFPACK), by GMRES + AMG (Trilinos ML),
   * one linear solve per load stage, or relaxed by ADR on the hybrid
   * unknowns, which also breaks bonds (§17.7). PD particles are the real
   * ones; a particle of an FE cell takes the FE displacement at its
   * barycentre, and its bonds never break (it is marked unbreakable in the
   * model). The rigid motions the supports leave free (all three for a free
   * body, one for a roller) are pinned at FE unknowns (or particles when
   * there is no FE cell) by rigid_motion_pins(); a free body's rigid motion
   * is removed from the result. The reactions of the held rows, R = K q - f
   * (reaction()), and the load do not sum to zero exactly: the splice does
   * not conserve momentum where the field is not affine (doc/theory.md
   * §17.6). With Coupling/Adaptive the PD region grows during
   * the run (doc/theory.md §17.9): the model stays, the splice system is
   * rebuilt on the new partition.
   */
  class HybridSolver : public solvers::QuasiStaticSolver
  {
  public:
    /**
     * Marks the particles of FE cells unbreakable in @p model. The PD cells
     * are those of the region of @p parameters, or, when @p initial_pd is
     * not empty, its cells (per active cell, 1 for PD; the region's checks
     * are then skipped). @p resolved: per active cell, 1 when the cell has
     * the PD resolution (with Coupling/Refinement levels: refined that many
     * times, doc/theory.md §17.10); empty: every cell has it.
     */
    HybridSolver(const dealii::Triangulation<2> &tria, pd::Model &model, const scene::Loads &loads,
                 const scene::Material &material, const solvers::Parameters &solver, const Parameters &parameters,
                 std::vector<std::uint8_t> initial_pd = {}, std::vector<std::uint8_t> resolved = {});

    /**
     * The hybrid body with the PD body force @p body_force (2 per particle;
     * the real particles' entries count), the particle DoFs @p fixed held
     * (those of real particles), and the FE tractions and prescribed
     * displacements at load factor 1.
     */
    solvers::Result
    solve(const std::vector<double> &body_force, const solvers::FixedDofs &fixed, bool remove_rigid_modes,
          std::vector<double> &u, std::ostream *log) override;

    /// Removes the broken bonds from the PD rows.
    void
    bonds_broken(const std::vector<std::size_t> &entries) override;

    solvers::StageResult
    run_stage(const solvers::LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u,
              solvers::StageObserver &observer) override;

    /// The hybrid at load factor 1 by UMFPACK or GMRES (doc/theory.md §12, §17.7): its rows are linear.
    solvers::Result
    linear_response(const pd::LoadedBody &body, const solvers::Parameters &linear) override;
    void
    elastic_state(double factor, std::vector<double> &u) override;
    void
    scale_state(double ratio, std::vector<double> &u) override;

    /// ADR's convergence reference and the hybrid unknowns.
    std::vector<double>
    saved_state() const override;
    void
    restore_state(const std::vector<double> &state) override;

    std::string
    name() const override
    {
      return method;
    }

    /// The splice system of the present partition into PD and FE cells.
    const SpliceSystem &
    system() const
    {
      return *splice;
    }
    /// The number of PD cells.
    unsigned int
    n_pd_cells() const
    {
      return n_pd;
    }
    /// K q - f on the held rows of the splice system (doc/theory.md §9, §17.6), q the unknowns as they are.
    Reaction
    reaction(const pd::LoadedBody &body, const std::vector<double> &u, double factor) const override;
    /// The hybrid unknowns of the last solve (FE ones first).
    const std::vector<double> &
    unknowns() const
    {
      return q;
    }

    /// Per active cell: 1 for a PD cell.
    const std::vector<std::uint8_t> &
    pd_flags() const
    {
      return is_pd;
    }

    /// One switch of FE cells to PD (Coupling/Adaptive, doc/theory.md §17.9).
    struct Switch
    {
      double       factor   = 0; ///< the load factor
      unsigned int marked   = 0; ///< the cells the indicators marked
      unsigned int switched = 0; ///< the cells switched (the marked ones dilated and filled)
      unsigned int pd_cells = 0; ///< PD cells after it
      double       strain   = 0; ///< the largest FE strain / s0 (C10)
      double       stretch  = 0; ///< the largest stretch / s0 of a bond within 2 delta of the FE cells (C11)
      unsigned int refined  = 0; ///< cells refined for it (Coupling/Refinement levels)
    };
    /// The switches of cells from FE to PD so far, in order.
    const std::vector<Switch> &
    switches() const
    {
      return events;
    }
    /// Per active cell: the load factor at which it became PD (0: PD from the start, -1: FE).
    const std::vector<double> &
    switch_factors() const
    {
      return switched_at;
    }

    /**
     * With Coupling/Adaptive: the load factor at which the response of
     * linear_response() first marks a cell (infinity: never), for the
     * elastic shortcut, which must stop before it.
     */
    double
    switch_onset() const;

    /**
     * Makes the cells of @p pd (per active cell) PD as well, at load factor
     * @p factor (doc/theory.md §17.9): the splice system is rebuilt with the
     * current bonds; the new real particles start from their ghost values,
     * the FE unknowns from the old FE field. Cells never revert: a cell PD
     * now stays PD whatever @p pd says.
     */
    void
    switch_cells(const std::vector<std::uint8_t> &pd, double factor);

    /**
     * Per active cell, 1 for a cell to refine before the PD region can grow
     * (doc/theory.md §17.10): a PD cell without the PD resolution, or an FE
     * cell without it within 2 delta + h of a PD particle. Empty: none.
     * After run_stage() with StageResult::remesh, or after the constructor,
     * the driver refines them and makes the hybrid anew on the refined mesh
     * (with continue_from()).
     */
    const std::vector<std::uint8_t> &
    refinement() const
    {
      return refine;
    }

    /**
     * The switch history of the hybrid this one replaces on a refined mesh:
     * per active cell the load factor it became PD at (-1: FE; a cell PD
     * here keeps its own when it is -1 there), and the switches.
     */
    void
    continue_from(const std::vector<double> &switch_factors, const std::vector<Switch> &switches);

    /// The last run_stage() stopped for refinement() while bonds broke (or start_from() said so).
    bool
    interrupted_while_breaking() const
    {
      return interrupted;
    }

    /**
     * The unknowns from the state of the hybrid this one replaces: a real
     * particle's from @p u (2 per particle), an FE unknown's from
     * @p fe_value(point, component, value) where it has one (else the
     * nearest particle's). With @p breaking the next run_stage() goes on
     * relaxing and breaking from this state instead of solving the step
     * again (doc/theory.md §17.10).
     */
    void
    start_from(const std::vector<double>                                                   &u,
               const std::function<bool(const dealii::Point<2> &, unsigned int, double &)> &fe_value, bool breaking);

  private:
    /// The unknowns held at a load factor, with their values, and the loads.
    struct Held
    {
      std::vector<double>       f;      ///< the load of every row [N]
      std::vector<std::uint8_t> held;   ///< prescribed, fixed or pinned
      std::vector<double>       values; ///< of the held ones
      std::vector<unsigned int> pins;   ///< the rows pinned against rigid motions
      /// per row: the prescribed-displacement load that holds it, or the number of loads
      std::vector<unsigned int> load_of;
      double                    free_load = 0; ///< ||f|| over the rows that are not held [N]
    };

    /// The loads and holds at load factor @p factor (the body force is @p body_force x @p factor).
    Held
    held_at(double factor, const std::vector<double> &body_force, const solvers::FixedDofs &fixed) const;

    /**
     * The loads and held values of @p h at another load factor, the held
     * rows and pins kept (@p fixed: the particle DoFs held_at() had).
     */
    void
    load_at(double factor, const std::vector<double> &body_force, const solvers::FixedDofs &fixed, Held &h) const;

    /// The relative residual of the free rows under @p h.
    solvers::Result
    check(const Held &h) const;

    /// One linear solve (direct or GMRES + AMG) under @p h; sets q.
    solvers::Result
    linear_solve(const Held &h);

    /// What ADR asks after an iteration.
    enum class Next
    {
      go_on,
      reload, ///< the body force changed (debris lost its load)
      stop
    };
    using AfterIteration = std::function<Next(unsigned int it, double factor, double residual)>;

    /**
     * ADR on q (doc/theory.md §5, §17.7) from the current q: the load factor
     * of iteration n is @p factor_of(n), converged at @p final_factor; @p after
     * (may be empty) after every update of q.
     */
    solvers::Result
    relax(pd::LoadedBody &body, const std::function<double(unsigned int)> &factor_of, double final_factor,
          const AfterIteration &after);

    /// The particle displacement of q, without a free body's rigid motion.
    void
    to_particles(bool free_body, std::vector<double> &u) const;
    /// The largest |q| over the unknowns [m]: a mechanism or a run-away when above the body's size.
    double
    largest_unknown() const;

    /**
     * Breaks the bonds above s0 under q (real-real only) and removes them
     * from the rows; an empty string, or the clearance violation (a broken
     * bond with a particle within 2 delta of an FE cell) as one line.
     */
    std::string
    break_bonds(pd::LoadedBody &body, std::size_t &broken);

    /// Builds the splice system of the current bonds.
    void
    build();

    /// For the PD flags: the particles of FE cells unbreakable, depth, nearest_fe and near_fe.
    void
    partition();

    /**
     * The real particles in a PD sliver (doc/theory.md §17.6): less than
     * delta of PD material between the FE cell nearest them and the boundary
     * on their far side. Per sliver: the particle, the boundary point, the
     * distance across.
     */
    struct Sliver
    {
      unsigned int     particle;
      dealii::Point<2> boundary;
      double           across;
    };
    std::vector<Sliver>
    slivers() const;

    /// What the switching indicators (doc/theory.md §17.9) find in the state @p state.
    struct Scan
    {
      double                    strain  = 0; ///< the largest FE strain / s0 (C10; with fe_strain only)
      double                    stretch = 0; ///< the largest stretch / s0 within 2 delta of FE (C11)
      std::vector<unsigned int> marked;      ///< the FE cells marked, in active-cell order
    };
    Scan
    scan(const std::vector<double> &state, bool fe_strain) const;

    /// The PD cells with every FE cell within (1 + margin) delta of a cell of @p marked.
    std::vector<std::uint8_t>
    dilated(const std::vector<unsigned int> &marked) const;

    /**
     * Makes the cells of @p pd PD as well, and fills the FE islands and
     * slivers (doc/theory.md §17.9): the flags, the partition and the switch
     * factors, not the system.
     */
    void
    grow(const std::vector<std::uint8_t> &pd, double factor);

    /**
     * The marked cells of @p s switched (dilated, filled), at @p factor, and
     * the event logged to @p observer; when they need refining first, only
     * the flags and refinement(), not the system.
     */
    void
    switch_marked(const Scan &s, double factor, solvers::StageObserver &observer);

    /// Sets refinement() for the PD flags as they are.
    void
    find_refinement();

    /// The splice system rebuilt for the PD flags as they are, the state carried over (doc/theory.md §17.9).
    void
    rebuild();

    /**
     * q from a particle field @p u (2 per particle): the real particles' from
     * @p u, an FE unknown's from @p fe_value(point, component, value) where it
     * has one, else the nearest particle's.
     */
    void
    set_unknowns(const std::vector<double>                                                   &u,
                 const std::function<bool(const dealii::Point<2> &, unsigned int, double &)> &fe_value);

    const dealii::Triangulation<2>          &tria;
    pd::Model                               &model;
    const scene::Loads                      &loads;
    const solvers::Parameters                solver;
    const Parameters                         parameters;
    const SpliceSystem::Elasticity           elasticity;
    std::string                              method; ///< "implicit" or "adr"
    std::vector<std::uint8_t>                is_pd;
    std::vector<double>                      w; ///< pair stiffness of each family entry
    unsigned int                             n_pd = 0;
    std::unique_ptr<SpliceSystem>            splice;
    std::shared_ptr<SpliceSystem::CellCache> cell_cache;
    std::vector<double>                      fe_traction; ///< at load factor 1
    std::vector<double>                      q;           ///< the hybrid unknowns
    std::vector<double>                      unit_q;      ///< linear_response(): q at load factor 1
    bool                                     unit_free_body = false;
    std::vector<double>                      lambda; ///< ADR's fictitious density per row
    /// per particle: the FE cell barycentre nearest, when within 2 delta (else invalid)
    std::vector<unsigned int> near_fe;
    /// per real particle: the distance to the nearest FE cell's particle, and that particle
    std::vector<double>       depth;
    std::vector<unsigned int> nearest_fe;
    std::vector<std::uint8_t> own_unbreakable; ///< the model's own (its no-fail zones; may be empty)
    std::vector<Switch>       events;
    std::vector<std::uint8_t> resolved;             ///< per active cell: has the PD resolution (empty: all)
    std::vector<std::uint8_t> refine;               ///< refinement()
    bool                      interrupted  = false; ///< interrupted_while_breaking()
    bool                      rows_changed = false; ///< bonds removed from the rows since build()
    std::vector<double>       switched_at;
    double                    reference_floor = 0;
  };
} // namespace pdfe::coupling
