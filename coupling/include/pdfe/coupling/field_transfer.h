#pragma once

#include <pdfe/pd/particles.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <vector>

namespace pdfe::coupling
{
  /**
   * FE -> PD (doc/theory.md §8): the displacement field (2 components) evaluated at
   * every particle, i.e. at the barycentre of its cell. Returns 2 values per
   * particle.
   */
  std::vector<double>
  fe_to_particles(const dealii::Mapping<2> &mapping, const dealii::DoFHandler<2> &dofs,
                  const dealii::Vector<double> &field, const pd::Particles &particles);

  /**
   * PD -> FE (doc/theory.md §8, paper (25)): a Q1 field on the particles' own mesh
   * whose value at a vertex is the area-weighted mean of the particle values
   * of the cells around it, D_n = sum S_i D_i / sum S_i; hanging vertices take
   * their constrained values. From the averaged displacement, strain and
   * stress follow by FE differentiation.
   */
  class NodeAveraging
  {
  public:
    /// A Q1 space with @p n_components on @p tria (the PD mesh).
    NodeAveraging(const dealii::Triangulation<2> &tria, unsigned int n_components);

    /**
     * The nodal field of @p particle_field (n_components values per particle
     * of @p particles), weighted by the particles' areas.
     */
    dealii::Vector<double>
    average(const std::vector<double> &particle_field, const pd::Particles &particles) const;

    /// The DoFHandler of the nodal fields (on the particles' own mesh).
    const dealii::DoFHandler<2> &
    dof_handler() const
    {
      return dofs;
    }
    /// The mapping of the nodal fields' mesh.
    const dealii::Mapping<2> &
    mapping() const
    {
      return mapping_q1;
    }

  private:
    dealii::FESystem<2>               fe;
    dealii::DoFHandler<2>             dofs;
    dealii::MappingQ<2>               mapping_q1;
    dealii::AffineConstraints<double> hanging_nodes;
  };

  /**
   * Relative area-weighted L2 difference of two particle displacement fields,
   * each with its least-squares rigid motion removed:
   * ||a - b|| / ||b|| (b is the reference).
   */
  double
  relative_l2_difference(const pd::Particles &particles, std::vector<double> a, std::vector<double> b);
} // namespace pdfe::coupling
