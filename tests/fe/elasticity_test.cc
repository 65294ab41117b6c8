// FE reference solver: patch tests (a linear displacement is reproduced
// exactly on a distorted mesh with hanging nodes, Q1 and Q2) and the uniform
// tension of a rectangle under pure traction.
#include <pdfe/base/exceptions.h>
#include <pdfe/fe/elasticity.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fe_test_tools.h"

using namespace pdfe;
using namespace pdfe::fe::testing;
using dealii::Point;
using dealii::Tensor;

namespace
{
  /**
   * A 50 x 30 mm rectangle of 5 x 3 cells with randomly moved vertices and
   * two levels of local refinement in the lower-left part (hanging nodes).
   */
  void
  make_distorted_refined_rectangle(dealii::Triangulation<2> &tria, const bool keep_boundary)
  {
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, {5, 3}, Point<2>(0, 0), Point<2>(0.05, 0.03));
    dealii::GridTools::distort_random(0.25, tria, keep_boundary, 42);
    for (unsigned int level = 0; level < 2; ++level)
      {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->center()[0] < 0.025 && cell->center()[1] < 0.02)
            cell->set_refine_flag();
        tria.execute_coarsening_and_refinement();
      }
  }

  /// Each DoF of the solution with the support point and component it belongs to.
  template <typename Check>
  void
  for_each_dof(const fe::ElasticitySolver &solver, const Check &check)
  {
    const auto         &fe = solver.dof_handler().get_fe();
    dealii::FEValues<2> support(solver.mapping(), fe, dealii::Quadrature<2>(fe.get_unit_support_points()),
                                dealii::update_quadrature_points);
    std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : solver.dof_handler().active_cell_iterators())
      {
        support.reinit(cell);
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          check(support.quadrature_point(i), fe.system_to_component_index(i).first, solver.solution()[dofs[i]]);
      }
  }

  /// Random points inside random cells of the solver's mesh.
  std::vector<Point<2>>
  random_points(const fe::ElasticitySolver &solver, const unsigned int n)
  {
    std::mt19937                                                random(7);
    std::uniform_real_distribution<double>                      unit(0.05, 0.95);
    std::vector<dealii::Triangulation<2>::active_cell_iterator> cells;
    for (const auto &cell : solver.triangulation().active_cell_iterators())
      cells.push_back(cell);
    std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
    std::vector<Point<2>>                      points;
    for (unsigned int i = 0; i < n; ++i)
      points.push_back(
        solver.mapping().transform_unit_to_real_cell(cells[pick(random)], Point<2>(unit(random), unit(random))));
    return points;
  }

  void
  run_patch_test(const unsigned int degree)
  {
    dealii::Triangulation<2> mesh;
    make_distorted_refined_rectangle(mesh, /*keep_boundary=*/false);
    const auto   field    = generic_linear_field();
    const auto   material = make_material();
    scene::Loads loads;
    loads.displacements.push_back(prescribed_displacement("id 0", "1e-4 + 2e-3*x - 1e-3*y", "-5e-5 + 5e-4*x + 3e-3*y"));

    fe::ElasticitySolver solver(mesh, make_parameters(degree, 1), material, loads);
    solver.run();

    double max_error = 0, max_value = 0;
    for_each_dof(solver, [&](const Point<2> &x, const unsigned int c, const double u) {
      max_error = std::max(max_error, std::abs(u - field.at(x)[c]));
      max_value = std::max(max_value, std::abs(field.at(x)[c]));
    });
    std::cout << "patch test Q" << degree << ": " << solver.statistics().n_dofs << " DoFs, "
              << solver.statistics().cg_iterations
              << " CG iterations, max DoF error / max |u| = " << max_error / max_value << std::endl;
    EXPECT_LT(max_error / max_value, 1e-10);
    EXPECT_EQ(solver.statistics().n_pinned_dofs, 0u);

    const dealii::SymmetricTensor<2, 2> exact  = fe::stress(material, dealii::symmetrize(field.A));
    const double                        scale  = exact.norm();
    const auto                          points = random_points(solver, 50);
    for (const auto &p : points)
      EXPECT_LT(
        (fe::stress_at_point(solver.mapping(), solver.dof_handler(), solver.solution(), material, p) - exact).norm(),
        1e-8 * scale)
        << "at " << p;
    // at a corner vertex, shared by one cell, and at the hanging-node region
    for (const auto &p : {Point<2>(0.05, 0.03), mesh.begin_active()->vertex(3)})
      EXPECT_LT(
        (fe::stress_at_point(solver.mapping(), solver.dof_handler(), solver.solution(), material, p) - exact).norm(),
        1e-8 * scale)
        << "at " << p;

    const auto values = fe::displacement_at_points(solver.mapping(), solver.dof_handler(), solver.solution(), points);
    for (unsigned int i = 0; i < points.size(); ++i)
      EXPECT_LT((values[i] - field.at(points[i])).norm(), 1e-10 * max_value);
  }
} // namespace

TEST(Elasticity, PatchTestQ1)
{
  run_patch_test(1);
}

TEST(Elasticity, PatchTestQ2)
{
  run_patch_test(2);
}

TEST(Elasticity, UniformTensionUnderPureTraction)
{
  dealii::Triangulation<2> mesh;
  make_distorted_refined_rectangle(mesh, /*keep_boundary=*/true);
  const auto   material = make_material(30e9, 0.25, 2e-3);
  const double sigma    = 30e6;
  scene::Loads loads;
  loads.tractions.push_back(normal_traction("x=max", sigma));
  loads.tractions.push_back(normal_traction("x=min", sigma));
  ASSERT_TRUE(loads.pure_traction());

  fe::ElasticitySolver solver(mesh, make_parameters(2, 1), material, loads);
  solver.run();
  std::cout << "uniform tension: " << solver.statistics().n_dofs << " DoFs, " << solver.statistics().cg_iterations
            << " CG iterations" << std::endl;
  EXPECT_EQ(solver.statistics().n_pinned_dofs, 3u);

  // u_h - u_exact must be a rigid motion (a - w y, b + w x): fit it by least squares.
  const double E = material.youngs_modulus, nu = material.poissons_ratio;
  const auto   exact = [&](const Point<2> &x) { return Tensor<1, 2>({sigma / E * x[0], -nu * sigma / E * x[1]}); };
  std::vector<std::tuple<Point<2>, unsigned int, double>> differences;
  for_each_dof(solver, [&](const Point<2> &x, const unsigned int c, const double u) {
    differences.emplace_back(x, c, u - exact(x)[c]);
  });
  Tensor<2, 3> normal_matrix;
  Tensor<1, 3> normal_rhs;
  for (const auto &[x, c, d] : differences)
    {
      const Tensor<1, 3> row = c == 0 ? Tensor<1, 3>({1., 0., -x[1]}) : Tensor<1, 3>({0., 1., x[0]});
      normal_matrix += dealii::outer_product(row, row);
      normal_rhs += d * row;
    }
  const Tensor<1, 3> rigid        = dealii::invert(normal_matrix) * normal_rhs;
  double             max_residual = 0;
  for (const auto &[x, c, d] : differences)
    {
      const double motion = c == 0 ? rigid[0] - rigid[2] * x[1] : rigid[1] + rigid[2] * x[0];
      max_residual        = std::max(max_residual, std::abs(d - motion));
    }
  const double max_exact = sigma / E * 0.05;
  std::cout << "uniform tension: rigid motion (" << rigid[0] << ", " << rigid[1] << ") m, rotation " << rigid[2]
            << "; max residual / max |u| = " << max_residual / max_exact << std::endl;
  EXPECT_LT(max_residual / max_exact, 1e-9);

  for (const auto &p : random_points(solver, 40))
    {
      const auto s = fe::stress_at_point(solver.mapping(), solver.dof_handler(), solver.solution(), material, p);
      EXPECT_NEAR(s[0][0] / sigma, 1, 1e-8) << "at " << p;
      EXPECT_NEAR(s[1][1] / sigma, 0, 1e-8) << "at " << p;
      EXPECT_NEAR(s[0][1] / sigma, 0, 1e-8) << "at " << p;
    }
}

TEST(Elasticity, RollersLeaveOnlyTheTranslationAlongThemToPin)
{
  // u_y = 0 on the bottom edge, u_x free: the x-translation is pinned at one
  // vertex, and the tension sigma along y is uniaxial
  dealii::Triangulation<2> mesh;
  make_distorted_refined_rectangle(mesh, /*keep_boundary=*/true);
  const auto   material = make_material(30e9, 0.3, 1e-3);
  const double sigma    = 10e6;
  scene::Loads loads;
  loads.tractions.push_back(normal_traction("y=max", sigma));
  loads.displacements.push_back(prescribed_displacement("y=min", "", "0"));
  fe::ElasticitySolver solver(mesh, make_parameters(2, 0), material, loads);
  solver.run();

  const double E = material.youngs_modulus, nu = material.poissons_ratio;
  double       max_error = 0, shift = std::numeric_limits<double>::quiet_NaN();
  for_each_dof(solver, [&](const Point<2> &x, const unsigned int c, const double u) {
    if (c == 1)
      max_error = std::max(max_error, std::abs(u - sigma / E * x[1]));
    else
      {
        // u_x = -nu sigma / E x + a translation
        const double offset = u + nu * sigma / E * x[0];
        if (std::isnan(shift))
          shift = offset;
        max_error = std::max(max_error, std::abs(offset - shift));
      }
  });
  std::cout << "rollers: " << solver.statistics().cg_iterations << " CG iterations, x shift " << shift
            << " m, max error " << max_error << " m" << std::endl;
  EXPECT_LT(max_error, 1e-10 * sigma / E * 0.05);
  EXPECT_EQ(solver.statistics().n_pinned_dofs, 1u);
  for (const auto &p : random_points(solver, 20))
    {
      const auto s = fe::stress_at_point(solver.mapping(), solver.dof_handler(), solver.solution(), material, p);
      EXPECT_NEAR(s[1][1] / sigma, 1, 1e-8) << "at " << p;
      EXPECT_NEAR(s[0][0] / sigma, 0, 1e-8) << "at " << p;
      EXPECT_NEAR(s[0][1] / sigma, 0, 1e-8) << "at " << p;
    }
}

TEST(Elasticity, DisplacementDoesNotDependOnThicknessUnderTraction)
{
  dealii::Triangulation<2> mesh;
  dealii::GridGenerator::subdivided_hyper_rectangle(mesh, {4, 2}, Point<2>(0, 0), Point<2>(0.04, 0.02));
  scene::Loads loads;
  loads.tractions.push_back(normal_traction("y=max", 1e6));
  loads.displacements.push_back(prescribed_displacement("y=min", "0", "0"));
  std::vector<double> tip;
  for (const double thickness : {1e-3, 5e-3})
    {
      fe::ElasticitySolver solver(mesh, make_parameters(2, 1), make_material(30e9, 1. / 3., thickness), loads);
      solver.run();
      tip.push_back(fe::displacement_at_points(solver.mapping(), solver.dof_handler(), solver.solution(),
                                               {Point<2>(0.04, 0.02)})[0][1]);
    }
  EXPECT_GT(tip[0], 0);
  EXPECT_NEAR(tip[1] / tip[0], 1, 1e-9);
}

TEST(Elasticity, NonFiniteLoadIsANumericalFailure)
{
  dealii::Triangulation<2> mesh;
  dealii::GridGenerator::subdivided_hyper_rectangle(mesh, {3, 2}, Point<2>(0, 0), Point<2>(0.03, 0.02));
  scene::Loads loads;
  // the scene parser rejects it, but a NaN that reaches the solver must not
  // come back as a displacement
  loads.tractions.push_back(normal_traction("x=max", std::numeric_limits<double>::quiet_NaN()));
  loads.displacements.push_back(prescribed_displacement("x=min", "0", "0"));
  fe::ElasticitySolver solver(mesh, make_parameters(2, 1), make_material(), loads);
  try
    {
      solver.run();
      FAIL() << "no NumericalFailure";
    }
  catch (const NumericalFailure &failure)
    {
      std::cout << failure.what() << std::endl;
      EXPECT_NE(std::string(failure.what()).find("not finite"), std::string::npos);
    }
}
