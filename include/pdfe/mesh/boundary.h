#pragma once

#include <deal.II/grid/tria.h>

#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace pdfe::mesh
{
  /// An active cell of the mesh.
  using ActiveCell = dealii::Triangulation<2>::active_cell_iterator;

  /// A boundary face of the mesh: its cell and local face number.
  using BoundaryFace = std::pair<ActiveCell, unsigned int>;

  /// An edge of the coarse mesh, by its end points on a grid of step `step`
  /// (EdgeKey of a, b and of b, a are the same).
  using EdgeKey = std::array<long long, 4>;

  /// The key of the edge from @p a to @p b [m] on the grid of spacing @p step [m].
  EdgeKey
  edge_key(const dealii::Point<2> &a, const dealii::Point<2> &b, double step);

  /**
   * A boundary that a mesh file names: a Gmsh physical group of dimension 1
   * (the boundary id it gives its faces), or an Abaqus node set, element set
   * or element surface (the edges of the file's elements it covers: for a
   * node set the edges whose two nodes it holds, for an element set the
   * edges of its elements, for a surface its element faces).
   */
  struct NamedBoundary
  {
    dealii::types::boundary_id               id = dealii::numbers::invalid_boundary_id; ///< Gmsh
    std::shared_ptr<const std::set<EdgeKey>> edges;                                     ///< Abaqus; null for Gmsh
    double                                   step = 1;                                  ///< of the edges' grid [m]
  };

  /// The boundaries a mesh file names, by name.
  using BoundaryNames = std::map<std::string, NamedBoundary>;

  /// The names of the physical groups of dimension 1 in the $PhysicalNames section of the Gmsh file @p file.
  BoundaryNames
  gmsh_boundary_names(const std::string &file);


  /**
   * Picks boundary faces of a mesh, by boundary id (`id 3`, or just `3`), by
   * a name of the mesh file (a Gmsh physical group, an Abaqus set or
   * surface: `top`; matched regardless of case when no name matches
   * exactly), or by a geometric rule: `x=min`, `x=max`, `y=min`, `y=max` (the extreme edge of
   * the mesh's bounding box) or `x=VALUE`, `y=VALUE` (in metres). A face is
   * selected when both its vertices lie on the line, so an imported mesh
   * without boundary sets can still be loaded.
   */
  class BoundarySelector
  {
  public:
    /**
     * @param text the selector, as written in the scene
     * @param where the origin for error messages (e.g. "scene.prm:12: Loads/Traction")
     * @param names the boundary names of the mesh file
     */
    static BoundarySelector
    parse(const std::string &text, const std::string &where, const BoundaryNames &names = {});

    /**
     * The active boundary faces of @p tria that this selector picks, in cell
     * order. Throws InputError when there are none, listing the boundary ids
     * the mesh has.
     */
    std::vector<BoundaryFace>
    select(const dealii::Triangulation<2> &tria) const;

    /// The selector as the user wrote it (normalised).
    const std::string &
    description() const
    {
      return text;
    }

  private:
    enum class Kind
    {
      boundary_id,
      named_edges,
      x_line,
      y_line
    };
    enum class Extreme
    {
      none,
      min,
      max
    };
    Kind                       kind    = Kind::boundary_id;
    Extreme                    extreme = Extreme::none;
    double                     value   = 0;
    dealii::types::boundary_id id      = 0;
    NamedBoundary              named; ///< for named_edges
    std::string                text;
    std::string                where;
  };

  /// The boundary ids that occur on active boundary faces of @p tria, sorted.
  std::vector<dealii::types::boundary_id>
  boundary_ids(const dealii::Triangulation<2> &tria);
} // namespace pdfe::mesh
