// The "Mesh" subsection of a scene: declaration, parsing and range checks.
#include <pdfe/base/exceptions.h>
#include <pdfe/mesh/abaqus.h>
#include <pdfe/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pdfe::mesh
{
  namespace
  {
    using Source = Parameters::Source;

    /// The plate with hole's default refinement: the B1 mesh schemes.
    constexpr unsigned int plate_refinements = 4;


    /// A whole number in [min_value, max_value].
    unsigned int
    get_count(const scene::Entries &entries, const std::string &name, const unsigned int min_value,
              const unsigned int max_value)
    {
      const std::string text = entries.get(name);
      if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
        entries.fail(name, "must be a whole number");
      const unsigned long value = std::stoul(text);
      if (value < min_value || value > max_value)
        entries.fail(name, "must lie in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]");
      return static_cast<unsigned int>(value);
    }

    dealii::Point<2>
    get_point(const scene::Entries &entries, const std::string &name)
    {
      const auto xy = entries.get_doubles(name, 2);
      return {xy[0], xy[1]};
    }

    void
    parse_plate(Parameters &p, scene::Entries &entries)
    {
      entries.enter_subsection("Plate with hole");
      p.centre      = get_point(entries, "Centre");
      p.hole_radius = entries.get_double_above("Hole radius", 0);
      p.half_width  = entries.get_double_above("Half width", 0);
      if (!(p.hole_radius < p.half_width))
        entries.fail("Hole radius",
                     "the hole must be smaller than the plate (Half width = " + scene::to_text(p.half_width) + " m)");
      if (entries.get("Hole block half width") == "auto")
        p.hole_block_half_width = std::min(2 * p.hole_radius, p.half_width);
      else
        {
          p.hole_block_half_width = entries.get_double("Hole block half width");
          if (!(p.hole_block_half_width > p.hole_radius && p.hole_block_half_width <= p.half_width))
            entries.fail("Hole block half width", "must lie in (Hole radius, Half width] = (" +
                                                    scene::to_text(p.hole_radius) + ", " +
                                                    scene::to_text(p.half_width) + "] m");
        }
      entries.leave_subsection();
    }

    void
    parse_rectangle(Parameters &p, scene::Entries &entries)
    {
      entries.enter_subsection("Rectangle");
      p.lower_left  = get_point(entries, "Lower left corner");
      p.upper_right = get_point(entries, "Upper right corner");
      if (!(p.upper_right[0] > p.lower_left[0] && p.upper_right[1] > p.lower_left[1]))
        entries.fail("Upper right corner", "must lie above and to the right of the "
                                           "Lower left corner " +
                                             scene::point_text(p.lower_left));
      const auto pieces = scene::split(entries.get("Subdivisions"), ',');
      if (pieces.size() != 2)
        entries.fail("Subdivisions", "must be two whole numbers NX, NY");
      p.subdivisions.clear();
      for (const auto &piece : pieces)
        {
          if (piece.empty() || piece.size() > 6 || piece.find_first_not_of("0123456789") != std::string::npos ||
              std::stoul(piece) == 0)
            entries.fail("Subdivisions", "'" + piece + "' is not a whole number >= 1");
          p.subdivisions.push_back(static_cast<unsigned int>(std::stoul(piece)));
        }
      if (p.source == Source::rectangle)
        if (const auto why = cell_count_problem(static_cast<double>(p.subdivisions[0]) * p.subdivisions[1] *
                                                std::pow(4., p.global_refinements));
            !why.empty())
          entries.fail("Subdivisions",
                       why + (p.global_refinements > 0 ?
                                " (with Mesh/Global refinements = " + std::to_string(p.global_refinements) + ")" :
                                ""));
      entries.leave_subsection();
    }

    void
    parse_file(Parameters &p, scene::Entries &entries, const std::string &scene_folder)
    {
      namespace fs  = std::filesystem;
      p.file        = entries.get("File");
      p.file_origin = entries.where("File");
      p.file_format = entries.get("File format");
      p.length_unit = entries.get_double_above("Length unit", 0);
      if (p.source != Source::file)
        return;
      if (p.file.empty())
        entries.fail("File", "is empty; Source = file needs a mesh file");
      fs::path path(p.file);
      if (path.is_relative())
        path = fs::path(scene_folder) / path;
      p.file = fs::absolute(path).lexically_normal().string();
    }

    void
    parse_local_refinement(Parameters &p, scene::Entries &entries)
    {
      entries.enter_subsection("Local refinement");
      p.refinement_origin   = entries.where("Box");
      const std::string box = entries.get("Box");
      if (box == "auto")
        p.refinement_box = p.source == Source::plate_with_hole ?
                             std::vector<double>{p.centre[0] - p.half_width, p.centre[1] - p.hole_radius,
                                                 p.centre[0] + p.half_width, p.centre[1] + p.hole_radius} :
                             std::vector<double>{};
      else if (box.empty())
        p.refinement_box.clear();
      else
        {
          p.refinement_box = entries.get_doubles("Box", 4);
          if (!(p.refinement_box[0] < p.refinement_box[2] && p.refinement_box[1] < p.refinement_box[3]))
            entries.fail("Box", "must be 'xmin, ymin, xmax, ymax' with xmin < xmax and ymin < ymax");
        }
      p.refinement_levels        = get_count(entries, "Levels", 0, 8);
      p.refinement_area_fraction = entries.get_double_above("Area fraction", 0, true);
      if (!(p.refinement_area_fraction < 1))
        entries.fail("Area fraction", "must lie in [0, 1)");
      entries.leave_subsection();
    }
  } // namespace

  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Selection;
    prm.enter_subsection("Mesh");
    prm.declare_entry("Source", "plate with hole", Selection(enum_names<Source>()),
                      "Where the quadrilateral mesh comes from: deal.II's plate with a "
                      "central hole, a rectangle, or a mesh file.");
    prm.declare_entry("File", "", Anything(),
                      "Mesh file for Source = file, relative to the scene file's folder: "
                      "Gmsh .msh (ASCII 2.2 or 4.1; physical line tags become boundary "
                      "ids, their names select boundaries), Abaqus .inp (*NSET, *ELSET and "
                      "*SURFACE names select boundaries), "
                      "UCD .ucd or VTK .vtk. Every cell must be a quadrilateral.");
    prm.declare_entry("File format", "auto", Selection(file_format_names()),
                      "Format of the mesh file; auto = from its extension "
                      "(.msh, .inp = Abaqus, .ucd, .vtk).");
    prm.declare_entry("Length unit", "1", Double(),
                      "Metres per length unit of the mesh file [m], e.g. 1e-3 for a "
                      "mesh drawn in millimetres. The generators take metres.");
    prm.declare_entry("Circular boundaries", "", Anything(),
                      "For a mesh file: boundaries that lie on circles, 'ID: CX, CY' "
                      "(centre [m], after the length unit), separated by ';', e.g. "
                      "'4: 0, 0' for the B1 hole. Refined cells (the FE reference) then "
                      "follow the circle instead of the polygon of the file.");
    prm.declare_entry("Global refinements", "auto", Anything(),
                      "Uniform refinements of the mesh [-]; auto = 4 for the plate with "
                      "hole (10,240 cells for the B1 plate, 14,032 with the default "
                      "fine band), 0 otherwise.");
    prm.declare_entry("Random distortion", "0", Double(),
                      "After global refinement, every interior vertex moves this fraction "
                      "of its shortest adjacent edge in a random direction "
                      "(GridTools::distort_random) [-], in [0, 1). A cell that inverts or "
                      "stops being convex is an error: skewed cells go first (the B1 plate "
                      "takes 0.2, a square grid about 0.35).");
    prm.declare_entry("Distortion seed", "1", Anything(), "Seed of the random distortion [-].");

    prm.enter_subsection("Plate with hole");
    prm.declare_entry("Centre", "0, 0", Anything(), "Centre of the plate and of the hole [m].");
    prm.declare_entry("Hole radius", "0.005", Double(), "Radius of the hole [m].");
    prm.declare_entry("Half width", "0.025", Double(), "Half side of the square plate [m].");
    prm.declare_entry("Hole block half width", "auto", Anything(),
                      "Half side of the square around the hole whose 8 coarse cells follow "
                      "the circle; the rest of the plate is padded with rectangular cells "
                      "of about this size [m]. auto = 2 x Hole radius (at most Half width).");
    prm.leave_subsection();

    prm.enter_subsection("Rectangle");
    prm.declare_entry("Lower left corner", "-0.025, -0.025", Anything(), "x, y [m].");
    prm.declare_entry("Upper right corner", "0.025, 0.025", Anything(), "x, y [m].");
    prm.declare_entry("Subdivisions", "10, 10", Anything(), "Number of cells along x and along y [-].");
    prm.leave_subsection();

    prm.enter_subsection("Local refinement");
    prm.declare_entry("Box", "auto", Anything(),
                      "Cells whose barycentre lies in the box 'xmin, ymin, xmax, ymax' [m] "
                      "are refined (hanging nodes); empty = no local refinement; auto = "
                      "for the plate with hole the band |y - centre y| <= Hole radius across "
                      "the plate (B1's crack plane), for the other sources none.");
    prm.declare_entry("Levels", "1", Anything(), "How many times the box is refined [-].");
    prm.declare_entry("Area fraction", "0.55", Anything(),
                      "At refinement level k = 0, 1, ..., only cells in the box larger than "
                      "this fraction of S_max / 4^k are refined (S_max: the largest cell "
                      "before local refinement), so cells that are already fine, as around "
                      "the hole, are left alone [-], in [0, 1); 0 = every cell in the box.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void
  Parameters::parse_parameters(scene::Entries &entries, const std::string &scene_folder)
  {
    entries.enter_subsection("Mesh");
    source = enum_value<Source>(entries.get("Source"));

    parse_file(*this, entries, scene_folder);
    circular_boundaries.clear();
    for (const auto &item : scene::split(entries.get("Circular boundaries"), ';'))
      {
        if (item.empty())
          continue;
        const auto colon = item.find(':');
        const auto xy    = scene::split(colon == std::string::npos ? "" : item.substr(colon + 1), ',');
        const auto id    = scene::trim(item.substr(0, colon));
        double     x = 0, y = 0;
        if (colon == std::string::npos || id.empty() || id.find_first_not_of("0123456789") != std::string::npos ||
            id.size() > 4 || xy.size() != 2 || !scene::parse_double(xy[0], x) || !scene::parse_double(xy[1], y))
          entries.fail("Circular boundaries", "'" + item + "' is not 'ID: CX, CY'");
        circular_boundaries.emplace_back(static_cast<dealii::types::boundary_id>(std::stoi(id)),
                                         dealii::Point<2>(x, y));
      }
    if (!circular_boundaries.empty() && source != Source::file)
      entries.fail("Circular boundaries", "applies to a mesh file (Source = file); the generated meshes bring "
                                          "their own curves");
    boundary_names.clear();
    if (source == Source::file)
      {
        check_mesh_file(*this); // a missing file fails before any work
        if (const auto format = resolved_file_format(*this); format == "msh")
          boundary_names = gmsh_boundary_names(file);
        else if (format == "abaqus")
          boundary_names = abaqus_boundary_names(file, length_unit);
      }
    global_refinements = entries.get("Global refinements") == "auto" ?
                           (source == Source::plate_with_hole ? plate_refinements : 0) :
                           get_count(entries, "Global refinements", 0, 10);
    // the plate with hole has about 20 coarse cells
    if (source == Source::plate_with_hole)
      if (const auto why = cell_count_problem(20 * std::pow(4., global_refinements)); !why.empty())
        entries.fail("Global refinements", why);
    random_distortion = entries.get_double_above("Random distortion", 0, true);
    if (!(random_distortion < 1))
      entries.fail("Random distortion", "must lie in [0, 1)");
    distortion_origin = entries.where("Random distortion");
    distortion_seed   = get_count(entries, "Distortion seed", 0, 999999999);

    parse_plate(*this, entries);
    parse_rectangle(*this, entries);
    parse_local_refinement(*this, entries);
    entries.leave_subsection();
  }
} // namespace pdfe::mesh
