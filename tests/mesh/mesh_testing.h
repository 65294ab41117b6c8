#pragma once
// Helpers for the mesh tests: scene text -> mesh::Parameters, mesh measures.

#include <pdfe/mesh/boundary.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/scene/entries.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <cmath>
#include <string>

namespace pdfe::test
{
  /// The Mesh parameters of the scene @p text, read as file "scene.prm" in @p folder;
  /// with @p whole_scene the other subsections of a full scene are skipped.
  inline mesh::Parameters
  parse_mesh(const std::string &text, const std::string &folder = PDFE_TEST_DATA, const bool whole_scene = false)
  {
    dealii::ParameterHandler prm;
    mesh::Parameters::declare_parameters(prm);
    prm.parse_input_from_string(text, "", whole_scene);
    scene::EntryOrigins origins;
    origins.index_scene_text(text, "scene.prm");
    scene::Entries   entries(prm, origins);
    mesh::Parameters parameters;
    parameters.parse_parameters(entries, folder);
    return parameters;
  }

  /// Parameters that read @p file of tests/data, without refinement.
  inline mesh::Parameters
  file_mesh(const std::string &file, const double length_unit)
  {
    mesh::Parameters p;
    p.source             = mesh::Parameters::Source::file;
    p.file               = std::string(PDFE_TEST_DATA) + "/" + file;
    p.length_unit        = length_unit;
    p.global_refinements = 0;
    p.refinement_box.clear();
    return p;
  }

  inline double
  total_area(const dealii::Triangulation<2> &tria)
  {
    double area = 0;
    for (const auto &cell : tria.active_cell_iterators())
      area += cell->measure();
    return area;
  }

  /// Number of active boundary faces with id @p id that do not satisfy @p on_edge(face
  /// centre).
  template <typename Predicate>
  unsigned int
  misplaced_faces(const dealii::Triangulation<2> &tria, const dealii::types::boundary_id id, const Predicate &on_edge)
  {
    unsigned int n = 0;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id && !on_edge(cell->face(f)->center()))
          ++n;
    return n;
  }

  /**
   * Number of active boundary faces with the ids @p ids (of x=min, x=max,
   * y=min, y=max) that do not lie on that edge of the box @p lower -- @p upper.
   */
  inline unsigned int
  misplaced_edge_faces(const dealii::Triangulation<2> &tria, const dealii::Point<2> &lower,
                       const dealii::Point<2> &upper, const std::array<dealii::types::boundary_id, 4> &ids)
  {
    const double tol = 1e-9 * lower.distance(upper);
    unsigned int n   = 0;
    for (unsigned int axis = 0; axis < 2; ++axis)
      {
        n += misplaced_faces(tria, ids[2 * axis],
                             [&](const dealii::Point<2> &c) { return std::abs(c[axis] - lower[axis]) < tol; });
        n += misplaced_faces(tria, ids[2 * axis + 1],
                             [&](const dealii::Point<2> &c) { return std::abs(c[axis] - upper[axis]) < tol; });
      }
    return n;
  }

  /// Counts the cells whose Jacobian determinant is not positive at some vertex.
  inline unsigned int
  n_invalid_cells(const dealii::Triangulation<2> &tria)
  {
    unsigned int n = 0;
    for (const auto &cell : tria.active_cell_iterators())
      n += mesh::min_vertex_jacobian(cell) > 0 ? 0 : 1;
    return n;
  }
} // namespace pdfe::test
