// copy_mesh: a copy of a locally refined, distorted plate with a hole that
// refines on its own exactly as the original (transfinite transition included).
#include <pdfe/fe/mesh_copy.h>

#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

using dealii::Point;

namespace
{
  /// B1 plate refined twice near the hole (hanging nodes).
  std::unique_ptr<dealii::Triangulation<2>>
  make_scene_mesh()
  {
    auto tria = std::make_unique<dealii::Triangulation<2>>();
    dealii::GridGenerator::plate_with_a_hole(*tria, 0.005, 0.01, 0.015, 0.015, 0.015, 0.015);
    tria->refine_global(1);
    for (const double r : {0.012, 0.008})
      {
        for (const auto &cell : tria->active_cell_iterators())
          if (cell->center().norm() < r)
            cell->set_refine_flag();
        tria->execute_coarsening_and_refinement();
      }
    return tria;
  }

  /// The used vertices, sorted, to compare meshes whose numbering may differ.
  std::vector<Point<2>>
  sorted_vertices(const dealii::Triangulation<2> &tria)
  {
    std::vector<Point<2>> v;
    for (unsigned int i = 0; i < tria.n_vertices(); ++i)
      if (tria.get_used_vertices()[i])
        v.push_back(tria.get_vertices()[i]);
    std::sort(v.begin(), v.end(),
              [](const Point<2> &a, const Point<2> &b) { return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]); });
    return v;
  }

  double
  max_distance(const std::vector<Point<2>> &a, const std::vector<Point<2>> &b)
  {
    double d = 0;
    for (unsigned int i = 0; i < a.size(); ++i)
      d = std::max(d, a[i].distance(b[i]));
    return d;
  }
} // namespace

TEST(MeshCopy, CopyRefinesLikeTheOriginal)
{
  auto                     source = make_scene_mesh();
  dealii::Triangulation<2> copy;
  pdfe::fe::copy_mesh(*source, copy);
  ASSERT_EQ(copy.n_active_cells(), source->n_active_cells());
  ASSERT_EQ(copy.n_used_vertices(), source->n_used_vertices());
  EXPECT_EQ(max_distance(sorted_vertices(copy), sorted_vertices(*source)), 0);

  source->refine_global(2);
  const auto   refined_source = sorted_vertices(*source);
  const double area_source    = dealii::GridTools::volume(*source, dealii::MappingQ<2>(2));
  source.reset(); // the copy must not depend on it

  copy.refine_global(2);
  ASSERT_EQ(copy.n_used_vertices(), refined_source.size());
  EXPECT_LT(max_distance(sorted_vertices(copy), refined_source), 1e-15);
  EXPECT_NEAR(dealii::GridTools::volume(copy, dealii::MappingQ<2>(2)), area_source, 1e-15);
  // the hole edge follows the circle
  for (const auto &cell : copy.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->center().norm() < 0.006)
        {
          EXPECT_NEAR(cell->face(f)->vertex(0).norm(), 0.005, 1e-15);
          EXPECT_NEAR(cell->face(f)->vertex(1).norm(), 0.005, 1e-15);
        }
  std::cout << copy.n_active_cells() << " cells; plate area " << area_source << " m^2 (exact "
            << 0.05 * 0.05 - M_PI * 0.005 * 0.005 << ")" << std::endl;
}

TEST(MeshCopy, KeepsVerticesMovedAfterRefinementAndIds)
{
  dealii::Triangulation<2> source;
  dealii::GridGenerator::hyper_rectangle(source, Point<2>(0, 0), Point<2>(0.04, 0.02),
                                         /*colorize=*/true);
  source.refine_global(2);
  source.begin_active()->set_refine_flag();
  source.execute_coarsening_and_refinement();
  dealii::GridTools::distort_random(0.2, source, /*keep_boundary=*/false, 9);
  source.begin_active()->set_material_id(4);

  dealii::Triangulation<2> copy;
  pdfe::fe::copy_mesh(source, copy);
  ASSERT_EQ(copy.n_active_cells(), source.n_active_cells());
  EXPECT_EQ(max_distance(sorted_vertices(copy), sorted_vertices(source)), 0);
  EXPECT_EQ(copy.begin_active()->material_id(), 4);
  for (auto a = source.begin_active(), b = copy.begin_active(); a != source.end(); ++a, ++b)
    for (const auto f : a->face_indices())
      if (a->face(f)->at_boundary())
        {
          EXPECT_EQ(a->face(f)->boundary_id(), b->face(f)->boundary_id());
        }
}
