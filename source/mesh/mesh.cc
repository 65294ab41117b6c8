// Builds the quad mesh of a scene: generator or file, global refinement,
// random distortion, local refinement in a box, and the checks on the result.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/memory.h>
#include <pdfe/base/messages.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/mesh/abaqus.h>
#include <pdfe/mesh/gmsh.h>
#include <pdfe/mesh/mesh.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace pdfe::mesh
{
  namespace
  {
    using Source = Parameters::Source;

    /// A mesh file format that GridIn reads from a stream.
    struct FileFormat
    {
      const char *name;
      const char *extension;
      const char *label;
      void (*read)(dealii::GridIn<2> &, std::istream &);
      /// why a file of the format is cut short (pdfe's own reading), empty if it is not; null: not checked
      std::string (*truncation)(const std::string &);
    };

    const std::array<FileFormat, 4> file_format_table = {
      {{"msh", ".msh", "Gmsh", [](dealii::GridIn<2> &g, std::istream &in) { g.read_msh(in); }, gmsh_truncation},
       {"abaqus", ".inp", "Abaqus", [](dealii::GridIn<2> &g, std::istream &in) { g.read_abaqus(in); },
        abaqus_truncation},
       {"ucd", ".ucd", "UCD", [](dealii::GridIn<2> &g, std::istream &in) { g.read_ucd(in); }, nullptr},
       {"vtk", ".vtk", "VTK", [](dealii::GridIn<2> &g, std::istream &in) { g.read_vtk(in); }, nullptr}}};


    /// " (from scene.prm:7: Mesh/File)", or nothing for an unknown origin.
    std::string
    from(const std::string &origin)
    {
      return origin.empty() ? "" : " (from " + origin + ")";
    }

    /// "the mesh in '/abs/plate.msh' (from scene.prm:7: Mesh/File)", or "the generated mesh"
    std::string
    mesh_label(const Parameters &p)
    {
      if (p.source == Source::file)
        return "the mesh in '" + p.file + "'" + from(p.file_origin);
      return "the generated mesh";
    }

    void
    make_plate_with_hole(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      const double pad = p.half_width - p.hole_block_half_width;
      // Keeps the polar manifold (id 0) on the hole and the transfinite
      // interpolation (id 1) around it, so that refinement follows the circle.
      dealii::GridGenerator::plate_with_a_hole(tria, p.hole_radius, p.hole_block_half_width, pad, pad, pad, pad,
                                               p.centre, 0, 1, 1., 2,
                                               /*colorize*/ true);
    }

    void
    make_rectangle(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      dealii::GridGenerator::subdivided_hyper_rectangle(tria, p.subdivisions, p.lower_left, p.upper_right,
                                                        /*colorize*/ true);
    }

    const FileFormat &
    file_format(const std::string &name)
    {
      for (const auto &f : file_format_table)
        if (name == f.name)
          return f;
      throw InputError("unknown mesh file format '" + name + "' (one of: " + file_format_names() + ")");
    }

    /**
     * Reads @p file into @p tria; what is wrong with it as one line, empty
     * when it was read. GridIn prints its diagnosis of some broken files on
     * std::cerr and throws an exception that points to it.
     */
    std::string
    read_with_grid_in(const FileFormat &format, const std::string &file, dealii::Triangulation<2> &tria)
    {
      std::ifstream       in(file);
      dealii::GridIn<2>   grid_in(tria);
      const StreamCapture diagnosis;
      try
        {
          format.read(grid_in, in);
          return "";
        }
      catch (const dealii::ExceptionBase &e)
        {
          const std::string printed = diagnosis.text(), tag = "Additional information:";
          const auto        at = printed.find(tag);
          return at == std::string::npos ?
                   library_message(e) :
                   one_line(printed.substr(at + tag.size(), printed.find("\n\n", at) - at - tag.size()));
        }
      catch (const std::bad_alloc &)
        {
          return "reading it needs more memory than there is (a count in the file out of all proportion?)";
        }
      catch (const std::exception &e)
        {
          return one_line(e.what());
        }
    }

    /**
     * deal.II's readers loop forever, exhaust the memory or crash on some
     * corrupt files (tests/data/fuzz/findings/): a child process reads the
     * file first, with half the available memory and a time limit, and only
     * a file that it read is read here. Empty when the child read it, else why not.
     */
    std::string
    trial_read(const FileFormat &format, const std::string &file)
    {
      int channel[2];
      if (pipe(channel) != 0)
        return ""; // no trial: read it here
      const pid_t child = fork();
      if (child < 0)
        {
          close(channel[0]);
          close(channel[1]);
          return "";
        }
      if (child == 0)
        {
          close(channel[0]);
#ifndef __SANITIZE_ADDRESS__ // AddressSanitizer reserves terabytes of address space
          // a valid file needs a few hundred bytes of memory per byte of file
          std::error_code size_error;
          const double    bytes = static_cast<double>(std::filesystem::file_size(file, size_error));
          const auto      cap   = static_cast<rlim_t>(std::min(available_memory_bytes() / 2, 1e9 + 300 * bytes));
          const rlimit    limit{cap, cap};
          setrlimit(RLIMIT_AS, &limit);
#endif
          dealii::Triangulation<2> trial;
          const std::string        why = read_with_grid_in(format, file, trial);
          if (!why.empty() && write(channel[1], why.data(), why.size()) < 0)
            _exit(3);
          _exit(why.empty() ? 0 : 2);
        }
      close(channel[1]);
      // 20 s, and 2 s more per MB: a valid file reads at tens of MB/s
      std::error_code error;
      const double    megabytes = static_cast<double>(std::filesystem::file_size(file, error)) / 1e6;
      const auto      deadline  = std::chrono::steady_clock::now() + std::chrono::duration<double>(20 + 2 * megabytes);
      std::string     why;
      bool            finished = false;
      while (!finished && std::chrono::steady_clock::now() < deadline && !stop_signal_received())
        {
          pollfd ready{channel[0], POLLIN, 0};
          if (poll(&ready, 1, 100) <= 0)
            continue;
          char       buffer[4096];
          const auto n = read(channel[0], buffer, sizeof buffer);
          if (n > 0)
            why.append(buffer, static_cast<std::size_t>(n));
          else
            finished = true; // end of file: the child has ended
        }
      close(channel[0]);
      if (!finished)
        kill(child, SIGKILL);
      int status = 0;
      waitpid(child, &status, 0);
      throw_if_stop_requested();
      if (!finished)
        return "deal.II's reader did not finish within " + std::to_string(static_cast<int>(20 + 2 * megabytes)) +
               " s (a corrupt file it loops on)";
      if (WIFSIGNALED(status))
        return std::string("deal.II's reader crashed on it (") + strsignal(WTERMSIG(status)) + ")";
      return WIFEXITED(status) && WEXITSTATUS(status) == 2 ? why : "";
    }

    void
    read_mesh_file(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      check_mesh_file(p);
      const FileFormat &format = file_format(resolved_file_format(p));
      // a file cut short may read as a part of the mesh (Abaqus) or fail far from the cut (Gmsh)
      if (format.truncation != nullptr)
        if (const auto cut = format.truncation(p.file); !cut.empty())
          throw InputError("mesh file '" + p.file + "'" + from(p.file_origin) + " is cut short: " + cut);
      const std::string invalid =
        "mesh file '" + p.file + "'" + from(p.file_origin) + " is not a valid " + format.label + " file: ";
      std::string why = trial_read(format, p.file);
      if (why.empty())
        why = read_with_grid_in(format, p.file, tria);
      if (!why.empty() && format.name == std::string("abaqus"))
        if (const auto own = abaqus_problem(p.file); !own.empty())
          why = own; // with the line number, which deal.II's reader does not give
      if (!why.empty())
        throw InputError(invalid + why);
    }

    void
    check_quadrilaterals(const Parameters &p, const dealii::Triangulation<2> &tria)
    {
      if (tria.n_active_cells() == 0)
        throw InputError(mesh_label(p) + " has no cells");
      const auto &vertices = tria.get_vertices();
      for (std::size_t v = 0; v < vertices.size(); ++v)
        if (!std::isfinite(vertices[v][0]) || !std::isfinite(vertices[v][1]))
          throw InputError(mesh_label(p) + ": vertex " + std::to_string(v) + " (in the order of the file) is at " +
                           scene::point_text(vertices[v]) + ", not a finite point");
      unsigned int n_triangles = 0, n_other = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->reference_cell() == dealii::ReferenceCells::Triangle)
          ++n_triangles;
        else if (cell->reference_cell() != dealii::ReferenceCells::Quadrilateral)
          ++n_other;
      if (n_triangles > 0)
        throw InputError(mesh_label(p) + " has " + std::to_string(n_triangles) +
                         " triangular cells; pdfe needs quadrilaterals");
      if (n_other > 0)
        throw InputError(mesh_label(p) + " has " + std::to_string(n_other) +
                         " cells that are not quadrilaterals; pdfe needs quadrilaterals");
    }

    /**
     * Throws InputError when an active cell is inverted or not convex. The
     * message starts with @p cause and names how many cells and the first one.
     */
    void
    check_convex(const dealii::Triangulation<2> &tria, const std::string &cause, const std::string &advice)
    {
      unsigned int                                   n_bad = 0;
      dealii::Triangulation<2>::active_cell_iterator first;
      for (const auto &cell : tria.active_cell_iterators())
        if (!(min_vertex_jacobian(cell) > 0) && n_bad++ == 0)
          first = cell;
      if (n_bad == 0)
        return;
      throw InputError(cause + ": " + std::to_string(n_bad) + " of " + std::to_string(tria.n_active_cells()) +
                       " cells are inverted or not convex (Jacobian determinant <= 0 "
                       "at a vertex), the first is cell " +
                       std::to_string(first->active_cell_index()) + " at " + scene::point_text(first->center()) +
                       advice);
    }

    std::string
    distortion_label(const Parameters &p)
    {
      return (p.distortion_origin.empty() ? std::string("Mesh/Random distortion") : p.distortion_origin) + " = " +
             scene::to_text(p.random_distortion);
    }

    /**
     * Lets the cells and interior faces follow straight lines, keeping the
     * manifolds of boundary faces (the hole's circle). A distorted vertex may
     * lie outside the chart of the plate's transfinite interpolation, which
     * could then not refine the cell any more.
     */
    void
    straighten_interior(dealii::Triangulation<2> &tria)
    {
      for (const auto &cell : tria.cell_iterators())
        {
          cell->set_manifold_id(dealii::numbers::flat_manifold_id);
          for (const auto f : cell->face_indices())
            if (!cell->face(f)->at_boundary())
              cell->face(f)->set_manifold_id(dealii::numbers::flat_manifold_id);
        }
    }

    void
    distort(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      if (p.random_distortion == 0)
        return;
      try
        {
          dealii::GridTools::distort_random(p.random_distortion, tria,
                                            /*keep_boundary*/ true, p.distortion_seed);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw InputError(distortion_label(p) + ": " + library_message(e));
        }
      straighten_interior(tria);
      check_convex(tria, distortion_label(p),
                   "; use a smaller factor (skewed cells invert first; the B1 plate takes "
                   "0.2, a square grid about 0.35)");
    }

    bool
    in_box(const std::vector<double> &box, const dealii::Point<2> &x)
    {
      return box[0] <= x[0] && x[0] <= box[2] && box[1] <= x[1] && x[1] <= box[3];
    }

    std::string
    box_label(const Parameters &p)
    {
      const auto &b = p.refinement_box;
      return (p.refinement_origin.empty() ? std::string("Mesh/Local refinement/Box") : p.refinement_origin) + " = " +
             scene::to_text(b[0]) + ", " + scene::to_text(b[1]) + ", " + scene::to_text(b[2]) + ", " +
             scene::to_text(b[3]);
    }

    /// Marks the cells in the box larger than @p threshold; returns {in box, marked}.
    std::pair<unsigned int, unsigned int>
    mark_cells_in_box(const Parameters &p, dealii::Triangulation<2> &tria, const double threshold)
    {
      unsigned int n_in_box = 0, n_marked = 0;
      for (const auto &cell : tria.active_cell_iterators())
        if (in_box(p.refinement_box, cell->barycenter()))
          {
            ++n_in_box;
            if (cell->measure() > threshold)
              {
                cell->set_refine_flag();
                ++n_marked;
              }
          }
      return {n_in_box, n_marked};
    }

    void
    refine_in_box(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      if (p.refinement_box.empty() || p.refinement_levels == 0)
        return;
      double largest = 0;
      for (const auto &cell : tria.active_cell_iterators())
        largest = std::max(largest, cell->measure());

      for (unsigned int level = 0; level < p.refinement_levels; ++level)
        {
          const double threshold          = p.refinement_area_fraction * largest / std::pow(4., level);
          const auto [n_in_box, n_marked] = mark_cells_in_box(p, tria, threshold);
          if (n_marked == 0 && level == 0)
            {
              const auto box = dealii::GridTools::compute_bounding_box(tria);
              throw InputError(box_label(p) + ": " +
                               (n_in_box == 0 ? "no cell barycentre lies in the box (the mesh spans " +
                                                  scene::point_text(box.get_boundary_points().first) + " to " +
                                                  scene::point_text(box.get_boundary_points().second) + " m)" :
                                                "all " + std::to_string(n_in_box) +
                                                  " cells in the box are already smaller than Area fraction x "
                                                  "the largest cell"));
            }
          if (n_marked == 0)
            break;
          if (const auto why = cell_count_problem(tria.n_active_cells() + 3. * n_marked); !why.empty())
            throw InputError(box_label(p) + ", refinement level " + std::to_string(level + 1) + " of " +
                             std::to_string(p.refinement_levels) + ": " + why);
          tria.execute_coarsening_and_refinement();
        }
      check_convex(tria, box_label(p) + ", refined " + std::to_string(p.refinement_levels) + " times",
                   p.random_distortion > 0 ? "; use a smaller Random distortion" : "");
    }
  } // namespace

  std::string
  file_format_names()
  {
    std::string names = "auto";
    for (const auto &f : file_format_table)
      names += "|" + std::string(f.name);
    return names;
  }

  std::string
  resolved_file_format(const Parameters &p)
  {
    if (p.file_format != "auto")
      return file_format(p.file_format).name;
    std::string extension = std::filesystem::path(p.file).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](const unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (const auto &f : file_format_table)
      if (extension == f.extension)
        return f.name;
    throw InputError("mesh file '" + p.file + "'" + from(p.file_origin) + " has an unknown extension '" + extension +
                     "': use .msh (Gmsh), .inp (Abaqus), .ucd or .vtk, or set "
                     "Mesh/File format");
  }

  void
  check_mesh_file(const Parameters &p)
  {
    namespace fs = std::filesystem;
    std::error_code   error;
    const std::string cannot_read = "cannot read mesh file '" + p.file + "'" + from(p.file_origin);
    if (fs::exists(p.file, error) && !fs::is_regular_file(p.file, error))
      throw InputError(cannot_read + ": not a regular file");
    resolved_file_format(p);
    if (!fs::exists(p.file, error))
      throw InputError(cannot_read + ": no such file");
    if (!std::ifstream(p.file))
      throw InputError(cannot_read + ": it cannot be opened");
  }

  double
  min_vertex_jacobian(const dealii::Triangulation<2>::cell_iterator &cell)
  {
    Assert(cell->n_vertices() == 4, dealii::ExcMessage("not a quadrilateral"));
    const auto cross = [](const dealii::Tensor<1, 2> &a, const dealii::Tensor<1, 2> &b) {
      return a[0] * b[1] - a[1] * b[0];
    };
    // deal.II numbers the vertices lexicographically: 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1)
    const dealii::Tensor<1, 2> bottom = cell->vertex(1) - cell->vertex(0);
    const dealii::Tensor<1, 2> top    = cell->vertex(3) - cell->vertex(2);
    const dealii::Tensor<1, 2> left   = cell->vertex(2) - cell->vertex(0);
    const dealii::Tensor<1, 2> right  = cell->vertex(3) - cell->vertex(1);
    return std::min({cross(bottom, left), cross(bottom, right), cross(top, left), cross(top, right)});
  }

  std::string
  cell_count_problem(const double n_cells)
  {
    std::ostringstream why;
    why << std::setprecision(3);
    if (n_cells > std::numeric_limits<int>::max())
      why << n_cells << " cells are more than the " << std::numeric_limits<int>::max()
          << " that deal.II's cell indices hold";
    else if (const auto memory = memory_shortfall(n_cells * mesh_bytes_per_cell); !memory.empty())
      why << n_cells << " cells (about " << static_cast<int>(mesh_bytes_per_cell) << " bytes each) would need "
          << memory;
    return why.str();
  }

  namespace
  {
    /// Puts the faces of each circular boundary on a polar manifold.
    void
    attach_circles(const Parameters &p, dealii::Triangulation<2> &tria)
    {
      for (unsigned int k = 0; k < p.circular_boundaries.size(); ++k)
        {
          const auto [id, centre]                   = p.circular_boundaries[k];
          const dealii::types::manifold_id manifold = 100 + k;
          unsigned int                     n_faces  = 0;
          for (const auto &cell : tria.active_cell_iterators())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
                {
                  cell->face(f)->set_manifold_id(manifold);
                  ++n_faces;
                }
          if (n_faces == 0)
            throw InputError(mesh_label(p) + ": Circular boundaries names boundary id " + std::to_string(id) +
                             ", which the mesh does not have");
          // the faces must lie on a circle about the centre, or refinement would bend them onto one
          double nearest = std::numeric_limits<double>::max(), farthest = 0;
          for (const auto &cell : tria.active_cell_iterators())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
                for (const auto v : cell->face(f)->vertex_indices())
                  {
                    nearest  = std::min(nearest, cell->face(f)->vertex(v).distance(centre));
                    farthest = std::max(farthest, cell->face(f)->vertex(v).distance(centre));
                  }
          if (!(farthest - nearest <= 0.01 * farthest))
            throw InputError(
              mesh_label(p) + ": Circular boundaries = " + std::to_string(id) + ": " + scene::to_text(centre[0]) +
              ", " + scene::to_text(centre[1]) + ": the faces of boundary id " + std::to_string(id) +
              " are not on a circle about that centre (their vertices lie " + scene::to_text(nearest) + " .. " +
              scene::to_text(farthest) + " m from it); give the curved edge a boundary id of its own");
          tria.set_manifold(manifold, dealii::SphericalManifold<2>(centre));
        }
    }
  } // namespace

  void
  build(const Parameters &p, dealii::Triangulation<2> &tria)
  {
    AssertThrow(tria.n_cells() == 0, dealii::ExcMessage("mesh::build needs an empty triangulation"));
    switch (p.source)
      {
        case Source::plate_with_hole:
          make_plate_with_hole(p, tria);
          break;
        case Source::rectangle:
          make_rectangle(p, tria);
          break;
        case Source::file:
          read_mesh_file(p, tria);
          check_quadrilaterals(p, tria);
          dealii::GridTools::scale(p.length_unit, tria);
          attach_circles(p, tria);
          if (const auto why = cell_count_problem(tria.n_active_cells() * std::pow(4., p.global_refinements));
              !why.empty())
            throw InputError(mesh_label(p) + ", refined " + std::to_string(p.global_refinements) +
                             " times (Mesh/Global refinements): " + why);
          break;
      }
    check_convex(tria, mesh_label(p), "");
    tria.refine_global(p.global_refinements);
    distort(p, tria);
    refine_in_box(p, tria);
  }

} // namespace pdfe::mesh
