#pragma once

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
   */
  struct Parameters
  {
    enum class Source
    {
      plate_with_hole,
      rectangle,
      file
    };
    Source source = Source::plate_with_hole;

    // plate with a hole: square plate centred at `centre`
    dealii::Point<2> centre;
    double           hole_radius = 0.005;
    double           half_width  = 0.025;

    // rectangle
    dealii::Point<2>          lower_left{-0.025, -0.025};
    dealii::Point<2>          upper_right{0.025, 0.025};
    std::vector<unsigned int> subdivisions{10, 10};

    // file: Gmsh .msh (ASCII 2.2 or 4.1), Abaqus .inp, UCD .ucd/.inp, VTK .vtk
    std::string file;         ///< absolute, or resolved against the scene's folder
    std::string file_format;  ///< auto | msh | abaqus | ucd | vtk
    double      length_unit = 1;  ///< metres per mesh-file unit
    std::string file_origin;  ///< where the file entry came from, for messages

    unsigned int global_refinements = 0;
    double       random_distortion  = 0;  ///< fraction of the shortest adjacent edge
    unsigned int distortion_seed    = 1;

    // local refinement: every active cell whose barycentre lies in the box, `levels` times
    std::vector<double> refinement_box;  ///< xmin, ymin, xmax, ymax; empty = none
    unsigned int        refinement_levels = 0;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @param scene_folder folder against which a relative mesh file is resolved
    void
    parse_parameters(scene::Entries &entries, const std::string &scene_folder);
  };

  /**
   * Builds the mesh described by @p parameters into the empty @p tria.
   * Throws InputError for an unreadable or unknown file, cells that are not
   * quadrilaterals, or a distortion that inverts a cell.
   */
  void
  build(const Parameters &parameters, dealii::Triangulation<2> &tria);

  /// Names of the mesh sources, for Patterns::Selection.
  std::string
  source_names();
} // namespace pdfe::mesh
