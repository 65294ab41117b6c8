// The four B1 mesh schemes (benchmarks/b1_plate_hole_elastic/b1_*.prm): each scene's
// Mesh subsection builds an all-quad plate 50 x 50 mm with a hole of radius 5 mm,
// the cell count of the paper's Table 1 within 2 %, and boundary ids 0-4.
#include <gtest/gtest.h>

#include "mesh_testing.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace pdfe;

namespace
{
  const std::string b1_folder = std::string(PDFE_SOURCE_DIR) + "/benchmarks/b1_plate_hole_elastic";

  std::string
  read_text(const std::string &file)
  {
    std::ifstream     in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Builds the mesh of the scene b1_<scheme>.prm, checks it and prints its statistics.
  void
  check_scheme(const std::string &scheme, const double paper_cells)
  {
    const std::string text = read_text(b1_folder + "/b1_" + scheme + ".prm");
    ASSERT_FALSE(text.empty()) << scheme;
    dealii::Triangulation<2> tria;
    mesh::build(test::parse_mesh(text, b1_folder, true), tria);

    EXPECT_NEAR(tria.n_active_cells(), paper_cells, 0.02 * paper_cells) << scheme;
    EXPECT_EQ(test::n_invalid_cells(tria), 0u) << scheme;
    // Straight-sided cells: the hole is a polygon inscribed in the circle, whose
    // area deficit is sum r^2 (t - sin t) / 2 <= 2 pi r^2 t_max^2 / 12 over its edges.
    const double r = 0.005, exact = 0.05 * 0.05 - M_PI * r * r;
    double       longest_hole_edge = 0;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 4)
          longest_hole_edge = std::max(longest_hole_edge, cell->face(f)->measure());
    const double t_max = 2 * std::asin(longest_hole_edge / (2 * r));
    EXPECT_GT(test::total_area(tria), exact) << scheme;
    EXPECT_LT(test::total_area(tria), exact + 2 * M_PI * r * r * t_max * t_max / 12) << scheme;

    EXPECT_EQ(mesh::boundary_ids(tria), (std::vector<dealii::types::boundary_id>{0, 1, 2, 3, 4})) << scheme;
    EXPECT_EQ(test::misplaced_edge_faces(tria, {-0.025, -0.025}, {0.025, 0.025}, {0, 1, 2, 3}), 0u) << scheme;
    EXPECT_EQ(test::misplaced_faces(tria, 4, [&](const auto &c) { return c.norm() < r * 1.001; }), 0u);

    double smallest = 1, largest = 0;
    for (const auto &cell : tria.active_cell_iterators())
      {
        smallest = std::min(smallest, cell->measure());
        largest  = std::max(largest, cell->measure());
      }
    std::cout << scheme << ": " << tria.n_active_cells() << " cells, areas " << smallest * 1e6 << " .. "
              << largest * 1e6 << " mm^2 (ratio " << largest / smallest << ")" << std::endl;
  }
} // namespace

TEST(B1Meshes, IrregularSparse)
{
  check_scheme("irregular_sparse", 11488);
}

TEST(B1Meshes, IrregularDense)
{
  check_scheme("irregular_dense", 18412);
}

TEST(B1Meshes, LocallyRefined)
{
  check_scheme("locally_refined", 14077);
}

TEST(B1Meshes, Oriented)
{
  check_scheme("oriented", 10371);
}

TEST(B1Meshes, RefinedIrregularHoleFollowsTheCircle)
{
  // Circular boundaries = 4: 0, 0 puts the imported polygonal hole on a circle
  dealii::Triangulation<2> tria;
  mesh::build(test::parse_mesh(read_text(b1_folder + "/b1_irregular_sparse.prm"), b1_folder, true), tria);
  tria.refine_global(1);
  unsigned int n_new = 0;
  for (const auto &cell : tria.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == 4)
        for (const unsigned int v : {0u, 1u})
          {
            EXPECT_NEAR(cell->face(f)->vertex(v).norm(), 0.005, 1e-12);
            ++n_new;
          }
  EXPECT_GT(n_new, 0u);
}
