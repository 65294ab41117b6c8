// C9 at the library level (doc/theory.md §18.7): the FE reference solved
// over the ranks agrees with the one-rank solve to the CG tolerance, on a
// mesh with hanging nodes, under pure traction (three pinned DoFs) and with
// a prescribed displacement; each rank owns a part of the rows.
#include <pdfe/fe/elasticity.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

#include "../fe/fe_test_tools.h"
#include "meshes.h"

namespace
{
  using namespace pdfe;
  using namespace pdfe::fe::testing;

  /// The relative l2 distance of two point fields.
  double
  relative_distance(const std::vector<dealii::Tensor<1, 2>> &a, const std::vector<dealii::Tensor<1, 2>> &b)
  {
    double difference = 0, norm = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      {
        difference += (a[k] - b[k]).norm_square();
        norm += b[k].norm_square();
      }
    return std::sqrt(difference / norm);
  }

  void
  expect_same_as_one_rank(const scene::Loads &loads)
  {
    dealii::Triangulation<2> mesh;
    test::plate_with_hole(mesh);
    const auto material   = make_material(72e9, 0.3, 0.01);
    const auto parameters = make_parameters(2, 1, 1e-10);

    fe::ElasticitySolver alone(mesh, parameters, material, loads, MPI_COMM_SELF);
    fe::ElasticitySolver shared(mesh, parameters, material, loads, MPI_COMM_WORLD);
    alone.run();
    shared.run();

    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    const auto        &s     = shared.statistics();
    ASSERT_EQ(s.n_dofs, alone.statistics().n_dofs);
    EXPECT_EQ(dealii::Utilities::MPI::sum(s.n_owned_dofs, MPI_COMM_WORLD), s.n_dofs);
    if (ranks > 1)
      {
        EXPECT_LT(s.n_owned_dofs, s.n_dofs);
      }
    EXPECT_EQ(s.n_pinned_dofs, alone.statistics().n_pinned_dofs);

    std::vector<dealii::Point<2>> barycentres;
    for (const auto &cell : mesh.active_cell_iterators())
      barycentres.push_back(cell->center());
    const auto u_alone =
      fe::displacement_at_points(alone.mapping(), alone.dof_handler(), alone.solution(), barycentres);
    const auto u_shared =
      fe::displacement_at_points(shared.mapping(), shared.dof_handler(), shared.solution(), barycentres);
    EXPECT_LE(relative_distance(u_shared, u_alone), 1e-8);

    // the stress concentration at the hole (radius 0.25) to 6 digits
    const dealii::Point<2> side(0.25, 0);
    const double           s_alone =
      fe::stress_at_point(alone.mapping(), alone.dof_handler(), alone.solution(), material, side)[0][0];
    const double s_shared =
      fe::stress_at_point(shared.mapping(), shared.dof_handler(), shared.solution(), material, side)[0][0];
    EXPECT_NEAR(s_shared / s_alone, 1, 1e-6);
  }
} // namespace

TEST(DistributedFeReference, PureTractionAsOneRank)
{
  scene::Loads loads;
  loads.tractions.push_back(normal_traction("x=max", 1e7));
  loads.tractions.push_back(normal_traction("x=min", 1e7));
  expect_same_as_one_rank(loads);
}

TEST(DistributedFeReference, PrescribedDisplacementAsOneRank)
{
  scene::Loads loads;
  loads.displacements.push_back(prescribed_displacement("x=min", "0", "0"));
  loads.displacements.push_back(prescribed_displacement("x=max", "1e-4", "0"));
  expect_same_as_one_rank(loads);
}
