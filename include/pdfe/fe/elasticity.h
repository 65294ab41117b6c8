#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/base/reaction.h>
#include <pdfe/scene/entries.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace pdfe::fe
{
  /// The AMG preconditioner's near null space (doc/theory.md §7).
  enum class Preconditioner
  {
    amg_rigid,        ///< the three rigid-body modes: translations and rotation
    amg_translations, ///< the two translations only (the FE reference before issue 15)
  };

  /**
   * The FE reference solution (subsection "FE reference"):
   *   set Enabled = true
   *   set Degree = 2
   *   set Refinements = 1
   *   set Solver tolerance = 1e-10
   *   set Preconditioner = amg-rigid
   */
  struct Parameters
  {
    bool           enabled        = true;                      ///< FE reference/Enabled
    unsigned int   degree         = 2;                         ///< p of FE_Q(p)^2 and MappingQ(p) (1 or 2)
    unsigned int   refinements    = 1;                         ///< global refinements of the scene mesh
    double         tolerance      = 1e-10;                     ///< relative residual of CG
    Preconditioner preconditioner = Preconditioner::amg_rigid; ///< the AMG's near null space

    /// The largest accepted `Refinements`: each one quadruples the DoFs.
    static constexpr unsigned int max_refinements = 8;

    /// Declares the entries of the subsection FE reference.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection FE reference.
    void
    parse_parameters(scene::Entries &entries);
  };

  /// What one FE solve cost.
  struct Statistics
  {
    unsigned int n_dofs            = 0; ///< degrees of freedom
    unsigned int n_owned_dofs      = 0; ///< the rows of this rank (all of them on one rank)
    unsigned int cg_iterations     = 0; ///< CG iterations of the solve
    unsigned int n_pinned_dofs     = 0; ///< pinned against free rigid motions (0 to 3)
    double       setup_seconds     = 0; ///< mesh copy and refinement, DoFs, constraints, sparsity
    double       assemble_seconds  = 0; ///< assembly of the matrix and right-hand side
    double       solve_seconds     = 0; ///< AMG set-up and CG
    double       amg_setup_seconds = 0; ///< of solve_seconds: the AMG set-up
  };

  /**
   * Plane-stress linear elasticity on a copy of the scene mesh, refined
   * `refinements` times: FESystem(FE_Q(p), 2), tractions as Neumann data,
   * prescribed displacements as Dirichlet constraints, hanging-node
   * constraints, threaded assembly (bitwise the same for any number of
   * threads), Trilinos CG + ML AMG with the near null space of
   * `parameters.preconditioner` (doc/theory.md §7). The rigid motions the prescribed
   * displacements leave free (all three for pure traction, the
   * x-translation for rollers `y=min: free, 0`) are removed by pinning
   * degrees of freedom at two far-apart vertices; for a load in equilibrium
   * that adds no reaction, only a rigid motion.
   *
   * Stiffness and tractions both scale with the thickness, so for traction
   * loads the displacement does not depend on it. Prescribed displacements
   * are evaluated at load factor t = 1.
   *
   * Over the ranks of a communicator (doc/theory.md §18.7) every rank holds
   * the whole refined copy, which is partitioned in z-order with the DoFs
   * numbered subdomain by subdomain (what parallel::shared::Triangulation
   * does, on a serial Triangulation, so that everything after run() stays
   * serial); a rank assembles its own cells, owns its subdomain's rows, and
   * CG and ML run over all ranks. Every rank then holds the whole solution.
   * It agrees with one rank's to the CG tolerance, not bitwise: ML
   * aggregates per rank, and the sums of CG's dot products change.
   */
  class ElasticitySolver
  {
  public:
    /**
     * Copies @p mesh with copy_mesh() (with its manifolds, so refinement
     * follows a curved hole; @p mesh may be destroyed afterwards) and
     * refines the copy `parameters.refinements` times.
     * @param loads tractions and prescribed displacements; their boundary
     *   selectors are applied to the refined copy in run()
     * @param communicator the ranks that share the linear system (all call
     *   run() together)
     */
    ElasticitySolver(const dealii::Triangulation<2> &mesh, const Parameters &parameters,
                     const scene::Material &material, const scene::Loads &loads, MPI_Comm communicator = MPI_COMM_SELF);

    /**
     * setup_system, assemble_system, solve (load factor 1). Throws
     * InputError when a load selects no boundary face, NumericalFailure when
     * a load is not finite or CG does not converge (with the iteration count
     * and the residual).
     */
    void
    run();

    /// The refined copy of the mesh the FE solution lives on.
    const dealii::Triangulation<2> &
    triangulation() const
    {
      return tria;
    }
    /// The DoFHandler of the solution.
    const dealii::DoFHandler<2> &
    dof_handler() const
    {
      return dofs;
    }
    /// MappingQ(p) with its support points precomputed (a MappingQCache).
    const dealii::Mapping<2> &
    mapping() const
    {
      return *mapping_q;
    }
    /// The displacement solution, whole on every rank.
    const dealii::Vector<double> &
    solution() const
    {
      return displacement;
    }
    /// What the solve cost.
    const Statistics &
    statistics() const
    {
      return stats;
    }
    /**
     * K u - f on the prescribed and pinned rows after run() (doc/theory.md
     * §7, §9), per prescribed-displacement load as the PD reactions; its
     * residual is not summed (0: CG's tolerance holds the free rows).
     */
    const Reaction &
    reaction() const
    {
      return support_reaction;
    }

  private:
    void
    setup_system();
    void
    assemble_system();
    void
    solve();
    /// x_0, y_0, x_1, y_1, ...: the support point of the k-th pair of
    /// owned DoFs (2k and 2k + 1 of the owned ones: an x and a y).
    std::vector<double>
    dof_pair_positions() const;

    /// A DoF with a prescribed value: its support point and component.
    using PrescribedDoF = std::pair<dealii::Point<2>, unsigned int>;

    /// Dirichlet constraints at the support points on the faces load
    /// @p k selects; appends the constrained DoFs to @p prescribed.
    void
    constrain_prescribed_displacement(unsigned int k, std::vector<PrescribedDoF> &prescribed);
    /// Pins DoFs at two far-apart vertices against the rigid motions that
    /// the @p prescribed DoFs leave free (all three for pure traction).
    void
    pin_free_rigid_motions(const std::vector<PrescribedDoF> &prescribed);
    /// Neumann data: the right-hand side of all traction loads.
    void
    assemble_tractions();
    /**
     * @p add(cell DoFs, face right-hand side) for every face of this rank's
     * cells (every cell with @p all_cells) that a traction loads.
     */
    void
    for_each_traction_face(bool                                                       all_cells,
                           const std::function<void(const std::vector<dealii::types::global_dof_index> &,
                                                    const dealii::Vector<double> &)> &add) const;
    /// support_reaction from the solution.
    void
    compute_reaction();

    const Parameters                     parameters;
    const scene::Material                material;
    const scene::Loads                   loads;
    const MPI_Comm                       communicator;
    dealii::Triangulation<2>             tria;
    dealii::FESystem<2>                  fe;
    std::unique_ptr<dealii::MappingQ<2>> mapping_q;
    dealii::DoFHandler<2>                dofs;
    dealii::IndexSet                     owned_dofs; ///< the rows of this rank
    dealii::AffineConstraints<double>    constraints;
    dealii::Vector<double>               displacement;
    Statistics                           stats;
    /// per DoF: the prescribed-displacement load that holds it, the number of loads for a pin, else none
    std::vector<unsigned int> holder;
    Reaction                  support_reaction; ///< reaction()
    struct LinearSystem;
    std::shared_ptr<LinearSystem> system;
  };

  /// Plane-stress Cauchy stress of the strain @p strain.
  dealii::SymmetricTensor<2, 2>
  stress(const scene::Material &material, const dealii::SymmetricTensor<2, 2> &strain);

  /**
   * The displacement field (the first two components of a Lagrange FE vector
   * on @p dofs, any degree, hanging-node constraints already distributed) at
   * each of @p points. Meant for many points (~1e5, located through a
   * GridTools::Cache, each point's search starting from the previous
   * point's cell, so points in cell order are fastest; with a curved
   * MappingQ(2), a MappingQCache such as ElasticitySolver::mapping() halves
   * the time, to about 5 us per point). Never throws for a
   * point outside the mesh: within half a cell width of the closest cell
   * (e.g. a barycentre of a straight-edged coarse cell next to the curved
   * hole of the refined mesh) the closest cell's polynomial is extrapolated,
   * which reproduces exactly any field the FE space contains; farther out
   * the point takes the value at the nearest point of the closest cell.
   */
  std::vector<dealii::Tensor<1, 2>>
  displacement_at_points(const dealii::Mapping<2> &mapping, const dealii::DoFHandler<2> &dofs,
                         const dealii::Vector<double> &field, const std::vector<dealii::Point<2>> &points);

  /**
   * The Cauchy stress of the displacement field at @p point, averaged over all
   * active cells that contain the point (a vertex or an edge point belongs to
   * several). A point outside the mesh is treated as in
   * displacement_at_points(). Fine for a few points (each call searches the
   * mesh afresh).
   */
  dealii::SymmetricTensor<2, 2>
  stress_at_point(const dealii::Mapping<2> &mapping, const dealii::DoFHandler<2> &dofs,
                  const dealii::Vector<double> &field, const scene::Material &material, const dealii::Point<2> &point);
} // namespace pdfe::fe

PDFE_ENUM_NAMES(pdfe::fe::Preconditioner, {pdfe::fe::Preconditioner::amg_rigid, "amg-rigid"},
                {pdfe::fe::Preconditioner::amg_translations, "amg-translations"})
