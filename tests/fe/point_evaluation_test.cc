// Point evaluation of displacement fields (FE -> PD particles) and the
// stress post-processor: exact for linear fields inside the mesh and just
// outside a curved hole, never throwing for points outside the mesh.
#include <pdfe/fe/elasticity.h>
#include <pdfe/fe/mesh_copy.h>
#include <pdfe/fe/stress_postprocessor.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "fe_test_tools.h"

using namespace pdfe;
using namespace pdfe::fe::testing;
using dealii::Point;

namespace
{
  /// The B1 plate (50 x 50 mm, hole radius 5 mm) as the scene mesh.
  void
  make_b1_mesh(dealii::Triangulation<2> &tria)
  {
    dealii::GridGenerator::plate_with_a_hole(tria, 0.005, 0.01, 0.015, 0.015, 0.015, 0.015);
  }

  /// A linear field, interpolated as FE_Q(degree)^2 with @p mapping.
  struct InterpolatedField
  {
    InterpolatedField(const dealii::Triangulation<2> &tria, const unsigned int degree,
                      const dealii::Mapping<2> &mapping, const LinearField &field)
      : fe(dealii::FE_Q<2>(degree), 2)
      , dofs(tria)
    {
      dofs.distribute_dofs(fe);
      values.reinit(dofs.n_dofs());
      dealii::VectorTools::interpolate(mapping, dofs, field, values);
    }
    dealii::FESystem<2>    fe;
    dealii::DoFHandler<2>  dofs;
    dealii::Vector<double> values;
  };

  /// Points outside the mesh: no cell contains them (tolerance 1e-10).
  unsigned int
  n_outside(const dealii::Triangulation<2> &tria, const dealii::Mapping<2> &mapping,
            const std::vector<Point<2>> &points)
  {
    const dealii::GridTools::Cache<2> cache(tria, mapping);
    unsigned int                      n = 0;
    for (const auto &p : points)
      n += dealii::GridTools::find_active_cell_around_point(cache, p).first.state() != dealii::IteratorState::valid;
    return n;
  }
} // namespace

TEST(PointEvaluation, Q1OnUnrefinedSceneMeshIsExactForLinearField)
{
  // the PD node-averaged displacement lives here: Q1, straight edges
  dealii::Triangulation<2> tria;
  make_b1_mesh(tria);
  const dealii::MappingQ<2> mapping(1);
  const auto                field = generic_linear_field();
  const InterpolatedField   u(tria, 1, mapping, field);

  std::mt19937                           random(3);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Point<2>>                  points;
  for (const auto &cell : tria.active_cell_iterators())
    {
      points.push_back(cell->center());
      for (unsigned int i = 0; i < 10; ++i)
        points.push_back(mapping.transform_unit_to_real_cell(cell, Point<2>(unit(random), unit(random))));
    }
  for (const auto &v : tria.get_vertices())
    points.push_back(v);

  const auto values = fe::displacement_at_points(mapping, u.dofs, u.values, points);
  ASSERT_EQ(values.size(), points.size());
  double max_error = 0;
  for (unsigned int i = 0; i < points.size(); ++i)
    max_error = std::max(max_error, (values[i] - field.at(points[i])).norm());
  std::cout << points.size() << " points, max error " << max_error << " m" << std::endl;
  EXPECT_LT(max_error, 1e-15);
}

TEST(PointEvaluation, PointsJustOutsideCurvedHoleAreExtrapolated)
{
  // Q2 on the refined curved mesh, as the FE reference solution; the PD
  // particles sit at the barycentres of the straight coarse cells
  dealii::Triangulation<2> coarse;
  make_b1_mesh(coarse);
  dealii::Triangulation<2> refined;
  fe::copy_mesh(coarse, refined);
  refined.refine_global(2);
  const dealii::MappingQ<2> mapping(2);
  const auto                field = generic_linear_field();
  const InterpolatedField   u(refined, 2, mapping, field);

  std::vector<Point<2>> points;
  for (const auto &cell : coarse.active_cell_iterators())
    points.push_back(cell->center());
  // in the hole, 0.1 % of the radius inside the edge
  std::vector<Point<2>> in_hole;
  for (unsigned int i = 0; i < 64; ++i)
    {
      const double angle = 2 * M_PI * (i + 0.5) / 64;
      in_hole.emplace_back(0.999 * 0.005 * std::cos(angle), 0.999 * 0.005 * std::sin(angle));
    }
  EXPECT_EQ(n_outside(refined, mapping, in_hole), in_hole.size());
  points.insert(points.end(), in_hole.begin(), in_hole.end());

  std::vector<dealii::Tensor<1, 2>> values;
  ASSERT_NO_THROW(values = fe::displacement_at_points(mapping, u.dofs, u.values, points));
  double max_error = 0;
  for (unsigned int i = 0; i < points.size(); ++i)
    max_error = std::max(max_error, (values[i] - field.at(points[i])).norm());
  std::cout << points.size() << " points (" << n_outside(refined, mapping, points)
            << " outside the refined mesh), max error " << max_error << " m" << std::endl;
  EXPECT_LT(max_error, 1e-14);
}

TEST(PointEvaluation, FarPointTakesNearestValueWithoutThrowing)
{
  dealii::Triangulation<2> tria;
  make_b1_mesh(tria);
  tria.refine_global(1);
  const dealii::MappingQ<2> mapping(2);
  const auto                field = generic_linear_field();
  const InterpolatedField   u(tria, 2, mapping, field);
  // 1 m away, and at the hole centre
  const std::vector<Point<2>>       points{Point<2>(1, 1), Point<2>(0, 0), Point<2>(0.03, 0)};
  std::vector<dealii::Tensor<1, 2>> values;
  ASSERT_NO_THROW(values = fe::displacement_at_points(mapping, u.dofs, u.values, points));
  // the corner (25, 25) mm is the nearest point of the mesh to (1, 1) m
  EXPECT_LT((values[0] - field.at(Point<2>(0.025, 0.025))).norm(), 1e-15);
  for (const auto &v : values)
    EXPECT_TRUE(std::isfinite(v.norm()));
  // x = 30 mm is 5 mm beyond the edge x = 25 mm: projected onto it
  EXPECT_NEAR(values[2][0], field.at(Point<2>(0.025, 0))[0], 1e-15);

  ASSERT_NO_THROW(fe::stress_at_point(mapping, u.dofs, u.values, make_material(), Point<2>(0, 0)));
}

TEST(PointEvaluation, StressAtHoleEdgeVertexAveragesAdjacentCells)
{
  dealii::Triangulation<2> tria;
  make_b1_mesh(tria);
  tria.refine_global(1);
  const dealii::MappingQ<2> mapping(2);
  const auto                field    = generic_linear_field();
  const auto                material = make_material();
  const InterpolatedField   u(tria, 2, mapping, field);
  const auto                exact = fe::stress(material, dealii::symmetrize(field.A));
  for (const auto &p : {Point<2>(0.005, 0), Point<2>(0, -0.005), Point<2>(0.025, 0.025)})
    EXPECT_LT((fe::stress_at_point(mapping, u.dofs, u.values, material, p) - exact).norm(), 1e-8 * exact.norm())
      << "at " << p;
}

TEST(StressPostprocessor, PlaneStressAndVonMises)
{
  const auto                    material = make_material(30e9, 0.25, 1e-3);
  const fe::StressPostprocessor postprocessor(material);
  EXPECT_EQ(postprocessor.get_names(), (std::vector<std::string>{"sigma_xx", "sigma_yy", "sigma_xy", "von_mises"}));

  // uniaxial stress sigma: strain (sigma/E, -nu sigma/E); pure shear tau
  const double                               sigma = 10e6, E = material.youngs_modulus, nu = material.poissons_ratio;
  const double                               tau = 4e6, G = material.lame_mu();
  dealii::DataPostprocessorInputs::Vector<2> inputs;
  inputs.solution_gradients.assign(2, std::vector<dealii::Tensor<1, 2>>(2));
  inputs.solution_gradients[0][0][0] = sigma / E;
  inputs.solution_gradients[0][1][1] = -nu * sigma / E;
  inputs.solution_gradients[1][0][1] = tau / G; // du_x/dy = 2 eps_xy
  std::vector<dealii::Vector<double>> out(2, dealii::Vector<double>(4));
  postprocessor.evaluate_vector_field(inputs, out);

  EXPECT_NEAR(out[0](0) / sigma, 1, 1e-12);
  EXPECT_NEAR(out[0](1) / sigma, 0, 1e-12);
  EXPECT_NEAR(out[0](2) / sigma, 0, 1e-12);
  EXPECT_NEAR(out[0](3) / sigma, 1, 1e-12);
  EXPECT_NEAR(out[1](2) / tau, 1, 1e-12);
  EXPECT_NEAR(out[1](3) / tau, std::sqrt(3.), 1e-12);
}

TEST(StressPostprocessor, WritesFieldsThroughDataOut)
{
  dealii::Triangulation<2> tria;
  dealii::GridGenerator::hyper_cube(tria, 0, 0.01);
  const dealii::MappingQ<2>     mapping(1);
  const InterpolatedField       u(tria, 1, mapping, generic_linear_field());
  const fe::StressPostprocessor postprocessor(make_material());
  dealii::DataOut<2>            data_out;
  data_out.attach_dof_handler(u.dofs);
  data_out.add_data_vector(u.values, postprocessor);
  data_out.build_patches();
  std::ostringstream vtu;
  data_out.write_vtu(vtu);
  for (const char *name : {"sigma_xx", "sigma_yy", "sigma_xy", "von_mises"})
    EXPECT_NE(vtu.str().find(name), std::string::npos) << name;
}
