// Generated meshes: the default B1 plate, rectangles, local refinement in a box,
// random distortion and its validity check.
#include <pdfe/base/exceptions.h>

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include "mesh_testing.h"

#include <cmath>

using namespace pdfe;

namespace
{
  mesh::Parameters
  unit_square(const unsigned int n)
  {
    mesh::Parameters p;
    p.source             = mesh::Parameters::Source::rectangle;
    p.lower_left         = dealii::Point<2>(0, 0);
    p.upper_right        = dealii::Point<2>(1, 1);
    p.subdivisions       = {n, n};
    p.global_refinements = 0;
    p.refinement_box.clear();
    return p;
  }

  bool
  in_box(const std::vector<double> &b, const dealii::Point<2> &x)
  {
    return b[0] <= x[0] && x[0] <= b[2] && b[1] <= x[1] && x[1] <= b[3];
  }
} // namespace

TEST(MeshGenerate, DefaultIsTheLocallyRefinedB1Plate)
{
  dealii::Triangulation<2> tria;
  mesh::build(mesh::Parameters(), tria);
  // paper Table 1: 14,077 elements
  EXPECT_NEAR(tria.n_active_cells(), 14077., 0.02 * 14077.);
  EXPECT_TRUE(tria.has_hanging_nodes());
  EXPECT_EQ(test::n_invalid_cells(tria), 0u);

  // Straight-sided cells: the area exceeds the exact one by at most that of 128 hole
  // segments.
  const double r = 0.005, exact = 0.05 * 0.05 - M_PI * r * r;
  const double chord_error = M_PI * r * r * std::pow(2 * M_PI / 128, 2) / 6;
  EXPECT_GT(test::total_area(tria), exact);
  EXPECT_LT(test::total_area(tria), exact + 1.01 * chord_error);

  EXPECT_EQ(mesh::boundary_ids(tria), (std::vector<dealii::types::boundary_id>{0, 1, 2, 3, 4}));
  EXPECT_EQ(test::misplaced_edge_faces(tria, {-0.025, -0.025}, {0.025, 0.025}, {0, 1, 2, 3}), 0u);
  // a hole face's midpoint lies inside the circle by at most the sagitta of a 1/32 arc
  EXPECT_EQ(test::misplaced_faces(tria, 4,
                                  [&](const auto &c) {
                                    return c.norm() <= r * (1 + 1e-12) && c.norm() > r * std::cos(M_PI / 64);
                                  }),
            0u);
}

TEST(MeshGenerate, FineBandLiesInTheBoxAndKeepsFineCells)
{
  const mesh::Parameters   p;
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  double       largest = 0, largest_in_band = 0;
  unsigned int n_refined = 0, n_refined_outside = 0;
  for (const auto &cell : tria.active_cell_iterators())
    {
      largest = std::max(largest, cell->measure());
      if (in_box(p.refinement_box, cell->barycenter()))
        largest_in_band = std::max(largest_in_band, cell->measure());
      if (cell->level() > 4)
        {
          ++n_refined;
          n_refined_outside += in_box(p.refinement_box, cell->parent()->barycenter()) ? 0 : 1;
        }
    }
  // every band cell is at most 0.55 of the largest cell; only band cells were refined
  EXPECT_LE(largest_in_band, 0.55 * largest);
  EXPECT_EQ(3 * n_refined / 4,
            tria.n_active_cells() - 10240u); // refined once, no balancing
  EXPECT_EQ(n_refined_outside, 0u);
}

TEST(MeshGenerate, OrientedPlateHasRowsAlongTheCrackPlane)
{
  mesh::Parameters p;
  p.refinement_box.clear();
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  EXPECT_NEAR(tria.n_active_cells(), 10371., 0.02 * 10371.); // paper Table 1
  EXPECT_FALSE(tria.has_hanging_nodes());
  // cell edges on y = 0 cover the plate's width outside the hole: 50 - 10 mm
  double length_on_x_axis = 0;
  for (const auto &cell : tria.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (std::abs(cell->face(f)->vertex(0)[1]) < 1e-12 && std::abs(cell->face(f)->vertex(1)[1]) < 1e-12)
        length_on_x_axis += cell->face(f)->measure() / 2; // each face seen from 2 cells
  EXPECT_NEAR(length_on_x_axis, 0.040, 1e-12);
}

TEST(MeshGenerate, RectangleIsColorized)
{
  dealii::Triangulation<2> tria;
  mesh::build(unit_square(4), tria);
  EXPECT_EQ(tria.n_active_cells(), 16u);
  EXPECT_EQ(mesh::boundary_ids(tria), (std::vector<dealii::types::boundary_id>{0, 1, 2, 3}));
  EXPECT_EQ(test::misplaced_edge_faces(tria, {0, 0}, {1, 1}, {0, 1, 2, 3}), 0u);
}

TEST(MeshGenerate, LocalRefinementRefinesExactlyTheBox)
{
  auto p                     = unit_square(10);
  p.refinement_box           = {0, 0, 0.5, 0.5};
  p.refinement_levels        = 1;
  p.refinement_area_fraction = 0;
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  EXPECT_TRUE(tria.has_hanging_nodes());
  EXPECT_EQ(tria.n_active_cells(), 75u + 4 * 25u);
  for (const auto &cell : tria.active_cell_iterators())
    EXPECT_EQ(cell->level() == 1, in_box(p.refinement_box, cell->barycenter())) << cell->barycenter();
}

TEST(MeshGenerate, TwoLevelsMakeCellsSixteenTimesSmaller)
{
  auto p              = unit_square(8);
  p.refinement_box    = {0.25, 0.25, 0.75, 0.75};
  p.refinement_levels = 2;
  dealii::Triangulation<2> tria;
  mesh::build(p, tria);
  for (const auto &cell : tria.active_cell_iterators())
    if (in_box({0.3, 0.3, 0.7, 0.7}, cell->barycenter()))
      {
        EXPECT_NEAR(cell->measure(), 1. / 64 / 16, 1e-15);
      }
}

TEST(MeshGenerate, BoxWithoutCellsIsAnError)
{
  auto p           = unit_square(4);
  p.refinement_box = {2, 2, 3, 3};
  dealii::Triangulation<2> tria;
  try
    {
      mesh::build(p, tria);
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("Mesh/Local refinement/Box = 2, 2, 3, 3: no cell "
                                           "barycentre lies in the box"),
                std::string::npos)
        << e.what();
    }
}

TEST(MeshGenerate, DistortionKeepsAreaBoundaryAndValidity)
{
  auto p              = unit_square(20);
  p.random_distortion = 0.3;
  p.distortion_seed   = 7;
  dealii::Triangulation<2> straight, distorted;
  mesh::build(unit_square(20), straight);
  mesh::build(p, distorted);
  EXPECT_EQ(test::n_invalid_cells(distorted), 0u);
  EXPECT_NEAR(test::total_area(distorted), 1., 1e-12);

  double largest_boundary_move = 0, largest_move = 0;
  for (unsigned int v = 0; v < straight.n_vertices(); ++v)
    {
      const double move                              = straight.get_vertices()[v].distance(distorted.get_vertices()[v]);
      const auto  &x                                 = straight.get_vertices()[v];
      const bool   outer                             = x[0] == 0 || x[0] == 1 || x[1] == 0 || x[1] == 1;
      (outer ? largest_boundary_move : largest_move) = std::max(outer ? largest_boundary_move : largest_move, move);
    }
  EXPECT_EQ(largest_boundary_move, 0.);
  EXPECT_NEAR(largest_move, 0.3 / 20,
              1e-12); // distort_random moves by exactly factor x edge
}

TEST(MeshGenerate, DistortedPlateKeepsItsArea)
{
  mesh::Parameters p;
  p.refinement_box.clear();
  dealii::Triangulation<2> straight, distorted, distorted_band;
  mesh::build(p, straight);
  p.random_distortion = 0.2;
  mesh::build(p, distorted);
  EXPECT_EQ(test::n_invalid_cells(distorted), 0u);
  EXPECT_NEAR(test::total_area(distorted), test::total_area(straight), 1e-12 * 2.5e-3);
  // the fine band refines the distorted cells along the plate's manifolds
  mesh::Parameters band;
  band.random_distortion = 0.2;
  mesh::build(band, distorted_band);
  EXPECT_EQ(test::n_invalid_cells(distorted_band), 0u);
  EXPECT_TRUE(distorted_band.has_hanging_nodes());
}

TEST(MeshGenerate, SameSeedSameMeshOtherSeedOtherMesh)
{
  auto p              = unit_square(6);
  p.random_distortion = 0.2;
  dealii::Triangulation<2> a, b, c;
  mesh::build(p, a);
  mesh::build(p, b);
  p.distortion_seed = 2;
  mesh::build(p, c);
  EXPECT_EQ(a.get_vertices(), b.get_vertices());
  EXPECT_NE(a.get_vertices(), c.get_vertices());
}

TEST(MeshGenerate, InvertingDistortionIsRejected)
{
  auto p              = unit_square(20);
  p.random_distortion = 0.6;
  p.distortion_origin = "scene.prm:9: Mesh/Random distortion";
  dealii::Triangulation<2> tria;
  try
    {
      mesh::build(p, tria);
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("scene.prm:9: Mesh/Random distortion = 0.6: ", 0), 0u) << message;
      EXPECT_NE(message.find("of 400 cells are inverted or not convex"), std::string::npos) << message;
    }
}

TEST(MeshGenerate, VertexJacobianOfSquareAndDart)
{
  dealii::Triangulation<2> square, dart;
  dealii::GridGenerator::hyper_cube(square, 0, 2);
  EXPECT_DOUBLE_EQ(mesh::min_vertex_jacobian(square.begin_active()), 4.);
  // vertex 3 pulled inside the triangle of the other three: not convex
  const std::vector<dealii::Point<2>> v{{0, 0}, {2, 0}, {0, 2}, {0.5, 0.5}};
  std::vector<dealii::CellData<2>>    cells(1);
  cells[0].vertices = {0, 1, 2, 3};
  dart.create_triangulation(v, cells, dealii::SubCellData());
  EXPECT_LT(mesh::min_vertex_jacobian(dart.begin_active()), 0.);
}
