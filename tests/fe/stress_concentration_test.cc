// Stress concentration at a circular hole: the Kirsch solution for a small
// hole in a large plate, and the B1 benchmark plate (50 x 50 mm, hole radius
// 5 mm) converging under refinement to the finite-width factor.
#include <pdfe/fe/elasticity.h>

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>

#include "fe_test_tools.h"

using namespace pdfe;
using namespace pdfe::fe::testing;
using dealii::Point;

namespace
{
  /**
   * A plate of half-width @p half_width and half-height @p half_height around
   * a hole of radius @p radius at the origin (the square of half-width
   * @p outer_radius around the hole has the transfinite transition); the
   * cells within @p radii of the centre are refined once more for each entry.
   */
  void
  make_plate_with_hole(dealii::Triangulation<2> &tria, const double radius, const double outer_radius,
                       const double half_width, const double half_height, const std::vector<double> &radii)
  {
    const double pad_x = half_width - outer_radius, pad_y = half_height - outer_radius;
    dealii::GridGenerator::plate_with_a_hole(tria, radius, outer_radius, pad_y, pad_y, pad_x, pad_x);
    for (const double r : radii)
      {
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->center().norm() < r)
            cell->set_refine_flag();
        tria.execute_coarsening_and_refinement();
      }
  }

  struct HoleStress
  {
    double       side; ///< sigma_yy / sigma at (+-a, 0), mean of both sides
    double       top;  ///< sigma_xx / sigma at (0, +-a), mean of both sides
    unsigned int n_dofs;
    unsigned int cg_iterations;
    double       solve_seconds;
  };

  /// Uniaxial traction @p sigma along y on the top and bottom edges.
  HoleStress
  hole_stress(const dealii::Triangulation<2> &mesh, const double radius, const scene::Material &material,
              const double sigma, const unsigned int refinements)
  {
    scene::Loads loads;
    loads.tractions.push_back(normal_traction("y=max", sigma));
    loads.tractions.push_back(normal_traction("y=min", sigma));
    fe::ElasticitySolver solver(mesh, make_parameters(2, refinements, 1e-10), material, loads);
    solver.run();
    const auto at = [&](const double x, const double y) {
      return fe::stress_at_point(solver.mapping(), solver.dof_handler(), solver.solution(), material, Point<2>(x, y));
    };
    const auto &s = solver.statistics();
    return {(at(radius, 0)[1][1] + at(-radius, 0)[1][1]) / (2 * sigma),
            (at(0, radius)[0][0] + at(0, -radius)[0][0]) / (2 * sigma), s.n_dofs, s.cg_iterations, s.solve_seconds};
  }
} // namespace

TEST(StressConcentration, KirschSmallHoleInLargePlate)
{
  // d/W = 2 / 80: Howland's finite-width correction is below 0.1 %
  dealii::Triangulation<2> mesh;
  make_plate_with_hole(mesh, 1, 2, 40, 40, {20, 10, 5, 3});
  const auto r = hole_stress(mesh, 1, make_material(), 30e6, 0);
  std::cout << std::fixed << std::setprecision(4) << "Kirsch (Q2, " << r.n_dofs << " DoFs, " << r.cg_iterations
            << " CG iterations): sigma_yy(+-a, 0) / sigma = " << r.side
            << " (exact 3), sigma_xx(0, +-a) / sigma = " << r.top << " (exact -1)" << std::endl;
  EXPECT_NEAR(r.side / 3, 1, 0.02);
  EXPECT_NEAR(r.top / -1, 1, 0.05);
}

TEST(StressConcentration, B1PlateConvergesToFiniteWidthFactor)
{
  // 50 x 50 mm, hole radius 5 mm, E = 30 GPa, nu = 1/3, t = 1 mm, 30 MPa on
  // top and bottom. Howland/Heywood for a hole in a long strip of width W,
  // d/W = 0.2: Kt_gross = (2 + (1 - d/W)^3) / (1 - d/W) = 3.14. The square
  // plate is stiffer in the flow around the hole (the loaded edges are only
  // 2 hole diameters away) and converges to about 3.36 (5 refinements,
  // 330k DoFs: 3.3612); see LongStripMatchesHowland for the strip.
  const double             radius = 0.005, sigma = 30e6;
  dealii::Triangulation<2> mesh;
  make_plate_with_hole(mesh, radius, 0.01, 0.025, 0.025, {0.012});
  const double            d_over_w = 2 * radius / 0.05;
  const double            heywood  = (2 + std::pow(1 - d_over_w, 3)) / (1 - d_over_w);
  std::vector<HoleStress> runs;
  for (const unsigned int refinements : {2u, 3u})
    {
      runs.push_back(hole_stress(mesh, radius, make_material(30e9, 1. / 3., 1e-3), sigma, refinements));
      const auto &r = runs.back();
      std::cout << std::fixed << std::setprecision(4) << "B1 (Q2, " << refinements << " refinements, " << r.n_dofs
                << " DoFs, " << r.cg_iterations << " CG iterations, solve " << std::setprecision(2) << r.solve_seconds
                << " s): sigma_yy(+-5 mm, 0) / sigma = " << std::setprecision(4) << r.side
                << ", sigma_xx(0, +-5 mm) / sigma = " << r.top << std::endl;
    }
  std::cout << "B1: change " << std::setprecision(3) << 100 * std::abs(runs[1].side / runs[0].side - 1)
            << " %; Howland/Heywood strip value " << std::setprecision(4) << heywood << std::endl;
  EXPECT_LT(std::abs(runs[1].side / runs[0].side - 1), 0.01);
  for (const auto &r : runs)
    {
      EXPECT_GT(r.side, 2.9);
      EXPECT_LT(r.side, 3.4);
    }
}

TEST(StressConcentration, LongStripMatchesHowland)
{
  // The B1 cross-section (W = 50 mm, d/W = 0.2) in a strip three times as
  // long as wide: the loaded edges are far enough for Howland's value.
  const double             radius = 0.005, sigma = 30e6;
  dealii::Triangulation<2> mesh;
  make_plate_with_hole(mesh, radius, 0.01, 0.025, 0.075, {});
  const auto   r       = hole_stress(mesh, radius, make_material(), sigma, 3);
  const double heywood = (2 + std::pow(1 - 0.2, 3)) / (1 - 0.2);
  std::cout << std::fixed << std::setprecision(4) << "strip L/W = 3 (Q2, " << r.n_dofs
            << " DoFs): sigma_yy(+-5 mm, 0) / sigma = " << r.side << " (Howland/Heywood " << heywood << ")"
            << std::endl;
  EXPECT_NEAR(r.side / heywood, 1, 0.02);
}
