// Fields between PD and FE on the shared triangulation (doc/theory.md §8).
#include <pdfe/coupling/field_transfer.h>
#include <pdfe/pd/particles.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <grids.h>

using namespace pdfe;

namespace
{
  /// A linear vector field u = A x + b.
  class LinearField : public dealii::Function<2>
  {
  public:
    LinearField()
      : dealii::Function<2>(2)
    {}
    double
    value(const dealii::Point<2> &p, const unsigned int c) const override
    {
      return c == 0 ? 1e-3 * p[0] - 2e-3 * p[1] + 5e-6 : 3e-3 * p[0] + 0.5e-3 * p[1] - 1e-6;
    }
  };
} // namespace

TEST(Transfer, RoundTripOfLinearFieldIsExactAtInteriorNodes)
{
  const double             h = 1e-3;
  dealii::Triangulation<2> tria;
  test::uniform_grid(tria, 12, 9, h);
  const pd::Particles particles = pd::make_particles(tria, 1e-3);

  // an FE field on the same mesh
  const dealii::FESystem<2> fe(dealii::FE_Q<2>(1), 2);
  dealii::DoFHandler<2>     dofs(tria);
  dofs.distribute_dofs(fe);
  const dealii::MappingQ<2> mapping(1);
  dealii::Vector<double>    field(dofs.n_dofs());
  const LinearField         linear;
  dealii::VectorTools::interpolate(mapping, dofs, linear, field);

  // FE -> PD: the field at the barycentres
  const auto at_particles = coupling::fe_to_particles(mapping, dofs, field, particles);
  for (unsigned int i = 0; i < particles.size(); ++i)
    for (unsigned int c = 0; c < 2; ++c)
      EXPECT_NEAR(at_particles[2 * i + c],
                  linear.value(dealii::Point<2>(particles.position[2 * i], particles.position[2 * i + 1]), c), 1e-15);

  // PD -> FE: interior vertices are exact; a boundary vertex averages the
  // barycentres on one side only, which is the field half a cell inwards
  const coupling::NodeAveraging averaging(tria, 2);
  const auto                    nodal      = averaging.average(at_particles, particles);
  unsigned int                  n_interior = 0, n_boundary = 0;
  for (const auto &cell : averaging.dof_handler().active_cell_iterators())
    for (const unsigned int v : cell->vertex_indices())
      {
        const dealii::Point<2> x = cell->vertex(v);
        dealii::Point<2>       mean_of_cells; // mean barycentre of the cells at the vertex
        const bool             on_x = std::abs(x[0]) < 1e-12 || std::abs(x[0] - 12 * h) < 1e-12;
        const bool             on_y = std::abs(x[1]) < 1e-12 || std::abs(x[1] - 9 * h) < 1e-12;
        mean_of_cells[0]            = on_x ? x[0] + (x[0] < 1e-12 ? h / 2 : -h / 2) : x[0];
        mean_of_cells[1]            = on_y ? x[1] + (x[1] < 1e-12 ? h / 2 : -h / 2) : x[1];
        (on_x || on_y) ? ++n_boundary : ++n_interior;
        for (unsigned int c = 0; c < 2; ++c)
          EXPECT_NEAR(nodal[cell->vertex_dof_index(v, c)], linear.value(mean_of_cells, c), 1e-15) << "vertex " << x;
      }
  EXPECT_GT(n_interior, 0u);
  EXPECT_GT(n_boundary, 0u);
}

TEST(Transfer, AveragingOfConstantIsExactOnDistortedRefinedMesh)
{
  dealii::Triangulation<2> tria;
  test::uniform_grid(tria, 8, 8, 1e-3);
  dealii::GridTools::distort_random(0.25, tria, true, 7);
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[0] < 4e-3)
      cell->set_refine_flag();
  tria.execute_coarsening_and_refinement();
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[1] < 3e-3)
      cell->set_refine_flag();
  tria.execute_coarsening_and_refinement();
  ASSERT_TRUE(tria.has_hanging_nodes());

  const pd::Particles           particles = pd::make_particles(tria, 1e-3);
  const coupling::NodeAveraging averaging(tria, 1);
  const std::vector<double>     constant(particles.size(), 0.37);
  const auto                    nodal = averaging.average(constant, particles);
  for (unsigned int d = 0; d < nodal.size(); ++d)
    EXPECT_NEAR(nodal[d], 0.37, 1e-15) << "dof " << d;
}
