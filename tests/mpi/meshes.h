#pragma once
// Meshes and particle slices of the MPI unit tests: every rank builds the
// same serial mesh and particles, and takes its range of them.
#include <pdfe/pd/particles.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <cstdint>
#include <cstring>
#include <fstream>

namespace pdfe::test
{
  /// Whether @p n doubles at @p a and @p b have the same bits (none: true; memcmp may not see a null pointer).
  inline bool
  same_bits(const double *a, const double *b, const std::size_t n)
  {
    return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0;
  }

  /// A plate with a hole, refined towards the hole and distorted: irregular cells of several sizes.
  inline void
  plate_with_hole(dealii::Triangulation<2> &tria)
  {
    dealii::GridGenerator::hyper_cube_with_cylindrical_hole(tria, 0.25, 1.0);
    tria.refine_global(3);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->center().norm() < 0.5)
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
    dealii::GridTools::distort_random(0.2, tria, true);
  }

  /**
   * A rectangle of 16 x 12 quads distorted at random, then refined once and
   * again near its centre (hanging nodes): every vertex of the refined cells
   * follows from the coarse cells by refinement, as a fully distributed
   * triangulation rebuilds them.
   */
  inline void
  refined_distorted_rectangle(dealii::Triangulation<2> &tria)
  {
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, {16, 12}, dealii::Point<2>(0, 0),
                                                      dealii::Point<2>(0.4, 0.3));
    dealii::GridTools::distort_random(0.25, tria, true, 4);
    tria.refine_global(1);
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->center().distance(dealii::Point<2>(0.2, 0.15)) < 0.08)
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }

  /// The 3 x 2 mm rectangle of tests/data (Gmsh), refined three times.
  inline void
  gmsh_rectangle(dealii::Triangulation<2> &tria)
  {
    dealii::GridIn<2> in(tria);
    std::ifstream     file(PDFE_TEST_DATA "/rectangle_3x2_mm.msh");
    in.read_msh(file);
    tria.refine_global(3);
  }
} // namespace pdfe::test
