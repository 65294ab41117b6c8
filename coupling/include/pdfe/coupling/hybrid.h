#pragma once

#include <pdfe/coupling/parameters.h>
#include <pdfe/coupling/splice.h>
#include <pdfe/pd/model.h>
#include <pdfe/solvers/solver.h>

#include <memory>
#include <string>
#include <vector>

namespace pdfe::coupling
{
  /**
   * The quasi-static solver of the hybrid body (doc/theory.md §17): each load
   * stage one linear solve of the splice system at the stage's load factor.
   * PD particles are the real ones; a particle of an FE cell takes the FE
   * displacement at its barycentre. The rigid motions the supports leave
   * free (all three for a free body, one for a roller) are pinned at FE
   * unknowns (or particles when there is no FE cell) by rigid_motion_pins();
   * a free body's rigid motion is removed from the result. The pins'
   * reaction over the load is the momentum imbalance.
   */
  class HybridSolver : public solvers::QuasiStaticSolver
  {
  public:
    HybridSolver(const dealii::Triangulation<2> &tria,
                 const pd::Model                &model,
                 const scene::Loads             &loads,
                 const scene::Material          &material,
                 const Parameters               &parameters);

    /**
     * The hybrid body with the PD body force @p body_force (2 per particle;
     * the real particles' entries count), the particle DoFs @p fixed held
     * (those of real particles), and the FE tractions and prescribed
     * displacements at load factor 1.
     */
    solvers::Result
    solve(const std::vector<double> &body_force,
          const solvers::FixedDofs  &fixed,
          bool                       remove_rigid_modes,
          std::vector<double>       &u,
          std::ostream              *log) override;

    /// Removes the broken bonds from the PD rows (the system is built again).
    void
    bonds_broken(const std::vector<std::size_t> &entries) override;

    solvers::StageResult
    run_stage(const solvers::LoadStage &stage,
              pd::LoadedBody           &body,
              std::vector<double>      &u,
              solvers::StageObserver   &observer) override;

    std::string
    name() const override
    {
      return "hybrid";
    }

    const SpliceSystem &
    system() const
    {
      return *splice;
    }
    unsigned int
    n_pd_cells() const
    {
      return n_pd;
    }
    /// |reaction of the pins| / |load| of the last solve of a free body (0 otherwise)
    double
    momentum_imbalance() const
    {
      return imbalance;
    }

  private:
    /// One solve at load factor @p factor of the FE loads.
    solvers::Result
    solve_at(double factor, const std::vector<double> &body_force, const solvers::FixedDofs &fixed, bool free_body,
             std::vector<double> &u);

    /// Builds the splice system of the current bonds.
    void
    build();

    const dealii::Triangulation<2> &tria;
    const pd::Model                &model;
    const scene::Loads             &loads;
    const Parameters                parameters;
    const SpliceSystem::Elasticity  elasticity;
    std::vector<std::uint8_t>       is_pd;
    std::vector<double>             w; ///< pair stiffness of each family entry
    unsigned int                    n_pd = 0;
    std::unique_ptr<SpliceSystem>   splice;
    std::vector<double>             fe_traction; ///< at load factor 1
    double                          imbalance = 0;
  };
} // namespace pdfe::coupling
