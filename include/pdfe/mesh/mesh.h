#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/mesh/boundary.h>
#include <pdfe/scene/entries.h>

#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace pdfe::mesh
{
  /**
   * How the quad mesh of a scene is made (subsection "Mesh"): a deal.II
   * generator or an imported file, then optional global refinement, random
   * vertex distortion and local refinement in a box (hanging nodes).
   * Coordinates inside pdfe are in metres.
   *
   * The defaults give the B1 plate (50 mm x 50 mm, hole radius 5 mm) as the
   * locally refined mesh of benchmarks/b1_plate_hole_elastic/meshes: 14,032
   * cells, fine band |y| <= 5 mm. The defaults of the struct are those of the
   * plate with hole; parse_parameters() resolves the entries whose default is
   * "auto" for the chosen source (a rectangle or a file gets no refinement).
   */
  struct Parameters
  {
    /// Where the mesh comes from (Mesh/Source).
    enum class Source
    {
      plate_with_hole,
      rectangle,
      file
    };
    Source source = Source::plate_with_hole; ///< Mesh/Source

    // plate with a hole: square plate centred at `centre`
    dealii::Point<2> centre;              ///< of the plate (and its hole) [m]
    double           hole_radius = 0.005; ///< [m]
    double           half_width  = 0.025; ///< of the square plate [m]
    /// half side of the square around the hole whose cells follow the circle
    /// (GridGenerator::plate_with_a_hole's `outer_radius`); sets the cell count
    double hole_block_half_width = 0.010;

    // rectangle
    dealii::Point<2>          lower_left{-0.025, -0.025}; ///< of the rectangle [m]
    dealii::Point<2>          upper_right{0.025, 0.025};  ///< of the rectangle [m]
    std::vector<unsigned int> subdivisions{10, 10};       ///< cells of the rectangle in x and y

    // file: Gmsh .msh (ASCII 2.2 or 4.1), Abaqus .inp, UCD .ucd, VTK .vtk
    std::string   file;                 ///< absolute, or resolved against the scene's folder
    std::string   file_format = "auto"; ///< auto | msh | abaqus | ucd | vtk
    double        length_unit = 1;      ///< metres per mesh-file unit
    std::string   file_origin;          ///< where the file entry came from, for messages
    BoundaryNames boundary_names;       ///< of a Gmsh file's physical groups of dimension 1
    /// file: boundary ids whose faces lie on a circle of the given centre [m];
    /// refinement (e.g. of the FE reference) then follows the circle
    std::vector<std::pair<dealii::types::boundary_id, dealii::Point<2>>> circular_boundaries;

    unsigned int global_refinements = 4; ///< "auto": 4 for the plate with hole, else 0
    double       random_distortion  = 0; ///< fraction of the shortest adjacent edge
    unsigned int distortion_seed    = 1; ///< of the random distortion
    std::string  distortion_origin;      ///< where the distortion came from, for messages

    // local refinement: the active cells whose barycentre lies in the box, `levels` times
    /// xmin, ymin, xmax, ymax [m]; empty = none; default: the B1 band |y| <= 5 mm
    std::vector<double> refinement_box{-0.025, -0.005, 0.025, 0.005};
    unsigned int        refinement_levels = 1; ///< times the cells in the box are refined
    /// at level k only cells larger than this fraction of S_max / 4^k are refined
    /// (S_max: largest cell before local refinement); 0 = every cell in the box
    double      refinement_area_fraction = 0.55;
    std::string refinement_origin; ///< where the box came from, for messages

    /// Declares the entries of the subsection Mesh.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @param scene_folder folder against which a relative mesh file is resolved
    void
    parse_parameters(scene::Entries &entries, const std::string &scene_folder);
  };

  /**
   * Builds the mesh described by @p parameters into the empty @p tria.
   * Throws InputError for an unreadable or unknown file, cells that are not
   * quadrilaterals, an empty mesh, a refinement box without cells, or a
   * distortion that inverts a cell.
   */
  void
  build(const Parameters &parameters, dealii::Triangulation<2> &tria);

  /// Names of the mesh file formats ("auto|msh|abaqus|ucd|vtk"), for Patterns::Selection.
  std::string
  file_format_names();

  /**
   * The format in which build() reads the mesh file of @p parameters: its
   * `file_format`, or for "auto" the one its extension names (.msh, .inp =
   * Abaqus, .ucd, .vtk). Throws InputError naming the file for an unknown
   * extension or format.
   */
  std::string
  resolved_file_format(const Parameters &parameters);

  /**
   * Throws InputError unless the mesh file of @p parameters is a regular file
   * that can be opened and has a known format: "cannot read mesh file '/abs/path'
   * (from scene.prm:7: Mesh/File): no such file" and the like. parse_parameters()
   * calls it for Source = file, so that a bad file fails before any work.
   */
  void
  check_mesh_file(const Parameters &parameters);

  /**
   * The smallest Jacobian determinant of the bilinear map of the quadrilateral
   * @p cell, over its four vertices [m^2]. It is positive exactly when the cell
   * is convex and not inverted; pdfe rejects a mesh with a cell where it is not.
   */
  double
  min_vertex_jacobian(const dealii::Triangulation<2>::cell_iterator &cell);

  /**
   * Why a mesh of @p n_cells cells cannot be built here, empty when it can:
   * more cells than deal.II's 32-bit indices hold, or more memory than is
   * available (at least mesh_bytes_per_cell per cell for the mesh, the
   * particles and the solver state). Checked before the cells are made.
   */
  std::string
  cell_count_problem(double n_cells);

  /// The least memory per cell of a run [bytes]: the triangulation, a particle and its ADR state.
  constexpr double mesh_bytes_per_cell = 1500;
} // namespace pdfe::mesh

PDFE_ENUM_NAMES(pdfe::mesh::Parameters::Source, {pdfe::mesh::Parameters::Source::plate_with_hole, "plate with hole"},
                {pdfe::mesh::Parameters::Source::rectangle, "rectangle"},
                {pdfe::mesh::Parameters::Source::file, "file"})
