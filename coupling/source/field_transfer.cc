#include <pdfe/coupling/field_transfer.h>
#include <pdfe/fe/elasticity.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>

#include <cmath>

namespace pdfe::coupling
{
  std::vector<double>
  fe_to_particles(const dealii::Mapping<2> &mapping, const dealii::DoFHandler<2> &dofs,
                  const dealii::Vector<double> &field, const pd::Particles &particles)
  {
    std::vector<dealii::Point<2>> points(particles.size());
    for (unsigned int i = 0; i < particles.size(); ++i)
      points[i] = dealii::Point<2>(particles.position[2 * i], particles.position[2 * i + 1]);
    const auto          values = fe::displacement_at_points(mapping, dofs, field, points);
    std::vector<double> u(2 * particles.size());
    for (unsigned int i = 0; i < particles.size(); ++i)
      for (unsigned int c = 0; c < 2; ++c)
        u[2 * i + c] = values[i][c];
    return u;
  }

  NodeAveraging::NodeAveraging(const dealii::Triangulation<2> &tria, const unsigned int n_components)
    : fe(dealii::FE_Q<2>(1), n_components)
    , dofs(tria)
    , mapping_q1(1)
  {
    dofs.distribute_dofs(fe);
    dealii::DoFTools::make_hanging_node_constraints(dofs, hanging_nodes);
    hanging_nodes.close();
  }

  dealii::Vector<double>
  NodeAveraging::average(const std::vector<double> &particle_field, const pd::Particles &particles) const
  {
    const unsigned int                           n_components = fe.n_components();
    dealii::Vector<double>                       sum(dofs.n_dofs()), weight(dofs.n_dofs());
    std::vector<dealii::types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dofs.active_cell_iterators())
      {
        const unsigned int i = particles.particle_of_cell[cell->active_cell_index()];
        cell->get_dof_indices(cell_dofs);
        for (unsigned int k = 0; k < cell_dofs.size(); ++k)
          {
            const unsigned int c = fe.system_to_component_index(k).first;
            sum[cell_dofs[k]] += particles.area[i] * particle_field[n_components * i + c];
            weight[cell_dofs[k]] += particles.area[i];
          }
      }
    for (unsigned int d = 0; d < sum.size(); ++d)
      sum[d] = weight[d] > 0 ? sum[d] / weight[d] : 0.;
    hanging_nodes.distribute(sum);
    return sum;
  }

  double
  relative_l2_difference(const pd::Particles &particles, std::vector<double> a, std::vector<double> b)
  {
    pd::remove_rigid_motion(particles, a);
    pd::remove_rigid_motion(particles, b);
    double difference = 0, reference = 0;
    for (unsigned int i = 0; i < particles.size(); ++i)
      for (unsigned int c = 0; c < 2; ++c)
        {
          difference += particles.area[i] * std::pow(a[2 * i + c] - b[2 * i + c], 2);
          reference += particles.area[i] * std::pow(b[2 * i + c], 2);
        }
    return std::sqrt(difference / reference);
  }
} // namespace pdfe::coupling
