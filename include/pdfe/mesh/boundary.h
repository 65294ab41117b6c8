#pragma once

#include <deal.II/grid/tria.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pdfe::mesh
{
  using ActiveCell = dealii::Triangulation<2>::active_cell_iterator;

  /// A boundary face of the mesh: its cell and local face number.
  using BoundaryFace = std::pair<ActiveCell, unsigned int>;

  /// The names of boundary ids in a mesh file (Gmsh physical groups of dimension 1).
  using BoundaryNames = std::map<std::string, dealii::types::boundary_id>;

  /**
   * Picks boundary faces of a mesh, by boundary id (`id 3`, or just `3`), by
   * the name of a boundary id in the mesh file (a Gmsh physical group:
   * `top`), or by a geometric rule: `x=min`, `x=max`, `y=min`, `y=max` (the extreme edge of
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
      x_line,
      y_line
    };
    enum class Extreme
    {
      none,
      min,
      max
    };
    Kind                         kind    = Kind::boundary_id;
    Extreme                      extreme = Extreme::none;
    double                       value   = 0;
    dealii::types::boundary_id   id      = 0;
    std::string                  text;
    std::string                  where;
  };

  /// The boundary ids that occur on active boundary faces of @p tria, sorted.
  std::vector<dealii::types::boundary_id>
  boundary_ids(const dealii::Triangulation<2> &tria);
} // namespace pdfe::mesh
