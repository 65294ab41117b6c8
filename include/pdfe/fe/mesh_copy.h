#pragma once

#include <deal.II/grid/tria.h>

namespace pdfe::fe
{
  /**
   * Copies @p source into the empty @p target so that @p target can be
   * refined further on its own: same active cells, vertex positions, refinement
   * hierarchy, material, boundary and manifold ids, and manifold objects.
   *
   * Why not Triangulation::copy_triangulation(): it clones each manifold, and
   * the clone of a TransfiniteInterpolationManifold (the transition region
   * of GridGenerator::plate_with_a_hole) is re-initialised on the *source*
   * triangulation, taking its finest level as the coarse level. On a locally
   * refined source the refined copy then fails ("transformation of point to
   * reference space failed"), and the copy keeps a pointer into the source.
   * Here the coarse mesh is rebuilt, every transfinite manifold is
   * initialised on @p target's own coarse mesh, the source's refinement is
   * replayed level by level through parent/child correspondence (with flat
   * geometry), and finally vertex positions and ids are copied cell by cell
   * (so a distortion applied after refinement is kept). @p source may be
   * destroyed afterwards.
   *
   * @note Refining a mesh whose vertices in a transfinite region were moved
   * (GridTools::distort_random) can fail inside deal.II, in the source as in
   * the copy: the manifold may not find the coarse cell of a moved point.
   */
  void
  copy_mesh(const dealii::Triangulation<2> &source, dealii::Triangulation<2> &target);
} // namespace pdfe::fe
