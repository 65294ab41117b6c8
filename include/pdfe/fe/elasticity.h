#pragma once

#include <pdfe/scene/entries.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <memory>

namespace pdfe::fe
{
  /// The FE reference solution (subsection "FE reference").
  struct Parameters
  {
    bool         enabled     = true;
    unsigned int degree      = 2;      ///< p of FE_Q(p)^2 (1 or 2)
    unsigned int refinements = 1;      ///< global refinements of the scene mesh
    double       tolerance   = 1e-10;  ///< relative residual of CG

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(scene::Entries &entries);
  };

  /// What one FE solve cost.
  struct Statistics
  {
    unsigned int n_dofs        = 0;
    unsigned int cg_iterations = 0;
    double       setup_seconds    = 0;
    double       assemble_seconds = 0;
    double       solve_seconds    = 0;
  };

  /**
   * Plane-stress linear elasticity on a copy of the scene mesh, refined
   * `refinements` times: FESystem(FE_Q(p), 2), tractions as Neumann data,
   * prescribed displacements as Dirichlet constraints, hanging-node
   * constraints, Trilinos CG + AMG. A pure-traction problem is made definite
   * by pinning three degrees of freedom at two far-apart vertices; for a
   * self-equilibrated load that adds no reaction, only a rigid motion.
   */
  class ElasticitySolver
  {
  public:
    ElasticitySolver(const dealii::Triangulation<2> &mesh,
                     const Parameters               &parameters,
                     const scene::Material          &material,
                     const scene::Loads             &loads);

    /// setup_system, assemble_system, solve (load factor 1).
    void
    run();

    const dealii::Triangulation<2> &
    triangulation() const
    {
      return tria;
    }
    const dealii::DoFHandler<2> &
    dof_handler() const
    {
      return dofs;
    }
    const dealii::Mapping<2> &
    mapping() const
    {
      return *mapping_q;
    }
    const dealii::Vector<double> &
    solution() const
    {
      return displacement;
    }
    const Statistics &
    statistics() const
    {
      return stats;
    }

  private:
    void
    setup_system();
    void
    assemble_system();
    void
    solve();

    const Parameters               parameters;
    const scene::Material          material;
    const scene::Loads             loads;
    dealii::Triangulation<2>       tria;
    dealii::FESystem<2>            fe;
    std::unique_ptr<dealii::MappingQ<2>> mapping_q;
    dealii::DoFHandler<2>          dofs;
    dealii::AffineConstraints<double> constraints;
    dealii::Vector<double>         displacement;
    Statistics                     stats;
    struct LinearSystem;
    std::shared_ptr<LinearSystem>  system;
  };

  /// Plane-stress Cauchy stress of the strain @p strain.
  dealii::SymmetricTensor<2, 2>
  stress(const scene::Material &material, const dealii::SymmetricTensor<2, 2> &strain);

  /**
   * The displacement field (a 2-component FE vector on @p dofs) at each of
   * @p points. A point outside the mesh takes the value at the nearest point
   * of the closest cell.
   */
  std::vector<dealii::Tensor<1, 2>>
  displacement_at_points(const dealii::Mapping<2>            &mapping,
                         const dealii::DoFHandler<2>         &dofs,
                         const dealii::Vector<double>        &field,
                         const std::vector<dealii::Point<2>> &points);

  /**
   * The Cauchy stress of the displacement field at @p point, averaged over all
   * active cells that contain the point (a vertex or an edge point belongs to
   * several).
   */
  dealii::SymmetricTensor<2, 2>
  stress_at_point(const dealii::Mapping<2>     &mapping,
                  const dealii::DoFHandler<2>  &dofs,
                  const dealii::Vector<double> &field,
                  const scene::Material        &material,
                  const dealii::Point<2>       &point);
} // namespace pdfe::fe
