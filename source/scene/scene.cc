#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/io/files.h>
#include <pdfe/scene/names.h>
#include <pdfe/scene/scene.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace pdfe::scene
{
  namespace
  {
    /// The largest scene file pdfe reads [bytes]: a scene is a short text.
    constexpr std::uintmax_t max_scene_bytes = 16 << 20;

    /// The text of scene file @p file: a regular file of sane size, without a UTF-8 byte-order mark.
    std::string
    read_text(const std::string &file)
    {
      std::error_code error;
      if (!std::filesystem::exists(file, error))
        throw InputError("cannot read scene file '" + file + "': no such file");
      if (!std::filesystem::is_regular_file(file, error))
        throw InputError("cannot read scene file '" + file + "': not a regular file (a folder, a device or a pipe)");
      if (const auto size = std::filesystem::file_size(file, error); !error && size > max_scene_bytes)
        throw InputError("scene file '" + file + "' has " + std::to_string(size) +
                         " bytes: more than a scene (at most " + std::to_string(max_scene_bytes) + ")");
      std::ifstream in(file);
      if (!in)
        throw InputError("cannot read scene file '" + file + "'");
      std::ostringstream text;
      text << in.rdbuf();
      std::string t = text.str();
      // a byte-order mark (Notepad writes one) is not part of the first line
      if (t.rfind("\xEF\xBB\xBF", 0) == 0)
        t.erase(0, 3);
      return t;
    }

    /**
     * Checks the `include` lines of @p text (read from @p label) and of the
     * files they include, resolved as ParameterHandler does (relative to the
     * working folder): each a readable scene file, and none including itself.
     * @p chain: the files including this one.
     */
    void
    check_includes(const std::string &text, const std::string &label, std::vector<std::string> chain)
    {
      chain.push_back(label);
      std::istringstream lines(text);
      unsigned int       number = 0;
      for (std::string line; std::getline(lines, line);)
        {
          ++number;
          std::istringstream words(line);
          std::string        keyword, name;
          if (!(words >> keyword) || (keyword != "include" && keyword != "INCLUDE") || !(words >> name))
            continue;
          const std::string where = label + ":" + std::to_string(number) + ": include " + name;
          std::error_code   error;
          const std::string path = std::filesystem::weakly_canonical(name, error).string();
          for (const auto &outer : chain)
            if (std::filesystem::weakly_canonical(outer, error).string() == path)
              throw InputError(where + ": the file includes itself (through " + std::to_string(chain.size()) + " file" +
                               (chain.size() > 1 ? "s" : "") + ")");
          if (chain.size() > 20)
            throw InputError(where + ": includes nested deeper than 20 files");
          std::string included;
          try
            {
              included = read_text(name);
            }
          catch (const InputError &e)
            {
              throw InputError(where + ": " + e.what());
            }
          check_includes(included, name, chain);
        }
    }

    /// Applies "Section/Sub/Entry=value" to @p prm, whose names are @p declared.
    void
    apply_override(dealii::ParameterHandler &prm, const std::string &assignment, const DeclaredNames &declared)
    {
      const auto equal = assignment.find('=');
      if (equal == std::string::npos)
        throw InputError("command line: --set '" + assignment + "' is not of the form Section/Entry=value");
      const std::string path  = trim(assignment.substr(0, equal));
      const std::string value = trim(assignment.substr(equal + 1));
      auto              parts = split(path, '/');
      const std::string entry = parts.back();
      parts.pop_back();
      // a name that is not declared, with the closest declared ones
      for (std::size_t k = 0; k <= parts.size(); ++k)
        {
          const std::vector<std::string> outer(parts.begin(), parts.begin() + std::min(k, parts.size()));
          std::string                    section;
          for (const auto &s : outer)
            section += (section.empty() ? "" : "/") + s;
          if (const auto why = declared.unknown(section, k < parts.size() ? parts[k] : entry, k < parts.size());
              !why.empty())
            throw InputError("command line (--set " + path + "): " + why);
        }
      unsigned int depth = 0;
      try
        {
          for (const auto &section : parts)
            {
              prm.enter_subsection(section);
              ++depth;
            }
          prm.set(entry, value);
        }
      catch (const dealii::ExceptionBase &e)
        {
          for (; depth > 0; --depth)
            prm.leave_subsection();
          throw InputError("command line (--set " + path + "): " + library_message(e));
        }
      for (; depth > 0; --depth)
        prm.leave_subsection();
    }
  } // namespace

  void
  Output::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Output");
    prm.declare_entry("Directory", "", Patterns::Anything(),
                      "Folder for all results; empty = a folder named after the "
                      "scene in the working folder. The --output option overrides it.");
    prm.declare_entry("Format", "vtu", Patterns::Selection("vtu|hdf5"),
                      "Field files: vtu = VTU + PVD; hdf5 = HDF5 + XDMF.");
    prm.declare_entry("Plots", "true", Patterns::Bool(), "Write PNG plots (gnuplot).");
    prm.declare_entry("Edge profiles", "y=max; x=min", Patterns::Anything(),
                      "Boundaries along which PD and FE displacements are tabulated "
                      "and plotted (paper Fig. 6), separated by ';'.");
    prm.declare_entry("Frames", "final", Patterns::Anything(),
                      "Field files of a load protocol: final = the last state only; "
                      "every step; or N = every N-th load step (and the last), as a PVD "
                      "time series over the load factor.");
    prm.declare_entry("Damage maps", "1", Patterns::Anything(),
                      "Load factors 'f1, f2, ...' at whose first reached state a PNG map "
                      "of the damage is drawn (with fracture; the final state always).");
    prm.declare_entry("Progress interval", "5", Patterns::Double(0),
                      "Seconds between progress lines inside a load step [s].");
    prm.declare_entry("Checkpoint every", "0", Patterns::Integer(0),
                      "Load steps between checkpoints (checkpoint.h5: the whole state, "
                      "continued by pdfe --restart FOLDER); with N > 0 a SIGINT/SIGTERM "
                      "also leaves one, of the last completed step. 0 = none.");
    prm.leave_subsection();
  }

  void
  Output::parse_parameters(Entries &entries, const mesh::BoundaryNames &names)
  {
    entries.enter_subsection("Output");
    directory = entries.get("Directory");
    hdf5      = entries.get("Format") == "hdf5";
    plots     = entries.get_bool("Plots");
    edge_profiles.clear();
    edge_profiles_origin = entries.where("Edge profiles");
    for (const auto &item : split(entries.get("Edge profiles"), ';'))
      if (!item.empty())
        edge_profiles.push_back(mesh::BoundarySelector::parse(item, entries.where("Edge profiles"), names));
    const std::string frames = trim(entries.get("Frames"));
    long              every  = 0;
    if (frames == "final")
      frame_interval = 0;
    else if (frames == "every step")
      frame_interval = 1;
    else if (std::istringstream in(frames); (in >> every) && in.eof() && every >= 1)
      frame_interval = every;
    else
      entries.fail("Frames", "'" + frames + "' is none of final, every step, or a step interval N >= 1");
    damage_maps.clear();
    for (const auto &item : split(entries.get("Damage maps"), ','))
      {
        double f = 0;
        if (item.empty())
          continue;
        if (!parse_double(item, f) || f <= 0)
          entries.fail("Damage maps", "'" + item + "' is not a load factor > 0");
        damage_maps.push_back(f);
      }
    checkpoint_interval = entries.get_integer("Checkpoint every", 0);
    progress_interval   = entries.get_double_above("Progress interval", 0, true);
    entries.leave_subsection();
  }

  void
  Postprocessing::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Postprocessing");
    prm.declare_entry("Stress concentration points", "", Patterns::Anything(),
                      "Points 'x, y; x, y' [m] where sigma_yy / nominal stress is "
                      "reported from FE and from PD (paper Fig. 25).");
    prm.declare_entry("Nominal stress", "0", Patterns::Double(),
                      "The nominal stress sigma [Pa] of the stress concentration; "
                      "0 = report none.");
    prm.declare_entry("Expected crack line", "", Patterns::Anything(),
                      "y_expected [m] of the crack-path error indicator (26), "
                      "Delta_c = mean |y_i - y_expected| over the damaged particles; "
                      "empty = not computed.");
    prm.declare_entry("Stress-strain boundary", "", Patterns::Anything(),
                      "A loaded boundary (x=max, y=max, ...) whose layer gives the "
                      "macroscopic strain (Delta - Delta_opposite) / L and stress (27)-(28) of every load "
                      "step; empty = the first loaded boundary.");
    prm.leave_subsection();
  }

  void
  Postprocessing::parse_parameters(Entries &entries, const mesh::BoundaryNames &names)
  {
    entries.enter_subsection("Postprocessing");
    stress_points.clear();
    for (const auto &item : split(entries.get("Stress concentration points"), ';'))
      {
        if (item.empty())
          continue;
        const auto xy = split(item, ',');
        double     x = 0, y = 0;
        if (xy.size() != 2 || !parse_double(xy[0], x) || !parse_double(xy[1], y))
          entries.fail("Stress concentration points", "'" + item + "' is not a point 'x, y'");
        stress_points.emplace_back(x, y);
      }
    nominal_stress = entries.get_double("Nominal stress");
    if (nominal_stress == 0 && !stress_points.empty())
      entries.fail("Nominal stress", "must be non-zero when stress concentration points are given");
    const std::string line  = trim(entries.get("Expected crack line"));
    has_expected_crack_line = !line.empty();
    if (has_expected_crack_line && !parse_double(line, expected_crack_line))
      entries.fail("Expected crack line", "'" + line + "' is not a finite y [m]");
    stress_strain_boundary.clear();
    const std::string boundary = trim(entries.get("Stress-strain boundary"));
    if (!boundary.empty())
      stress_strain_boundary.push_back(
        mesh::BoundarySelector::parse(boundary, entries.where("Stress-strain boundary"), names));
    entries.leave_subsection();
  }

  void
  declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Name", "", dealii::Patterns::Anything(),
                      "Scene name, used for the output folder; empty = the scene "
                      "file's name without extension.");
    mesh::Parameters::declare_parameters(prm);
    Material::declare_parameters(prm);
    pd::Parameters::declare_parameters(prm);
    pd::FractureParameters::declare_parameters(prm);
    Loads::declare_parameters(prm);
    solvers::Parameters::declare_parameters(prm);
    solvers::Loading::declare_parameters(prm);
    fe::Parameters::declare_parameters(prm);
    coupling::Parameters::declare_parameters(prm);
    Output::declare_parameters(prm);
    Postprocessing::declare_parameters(prm);
  }

  Scene
  read_scene(const std::string &file, const std::vector<std::string> &overrides, const std::string &output_directory)
  {
    Scene scene;
    scene.file              = file;
    const std::string text  = file.empty() ? std::string(default_scene) : read_text(file);
    const std::string label = file.empty() ? "built-in scene" : file;
    if (const auto nul = text.find('\0'); nul != std::string::npos)
      throw InputError(label + ":" + std::to_string(1 + std::count(text.begin(), text.begin() + nul, '\n')) +
                       ": a NUL byte: a scene is a text file");
    check_includes(text, label, {});

    dealii::ParameterHandler prm;
    declare_parameters(prm);
    EntryOrigins origins;
    origins.index_scene_text(text, label);
    try
      {
        std::istringstream in(text);
        prm.parse_input(in, label, "", false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        // an unknown name, with the closest declared ones; else deal.II's diagnosis
        const auto unknown = DeclaredNames().first_unknown(text, label);
        throw InputError(unknown.empty() ? library_message(e) : unknown);
      }
    const DeclaredNames declared;
    for (const auto &assignment : overrides)
      {
        apply_override(prm, assignment, declared);
        origins.mark_command_line(trim(assignment.substr(0, assignment.find('='))));
      }

    Entries entries(prm, origins);
    scene.name = entries.get("Name");
    if (scene.name.find('/') != std::string::npos || scene.name == "." || scene.name == "..")
      entries.fail("Name", "a scene name is a plain folder name, without '/' (to write elsewhere, set "
                           "Output/Directory or --output)");
    if (scene.name.empty())
      scene.name = file.empty() ? "pdfe_default" : std::filesystem::path(file).stem().string();
    const std::string folder = file.empty() ? std::string(".") : std::filesystem::absolute(file).parent_path().string();
    scene.mesh.parse_parameters(entries, folder);
    scene.material.parse_parameters(entries);
    scene.peridynamics.parse_parameters(entries);
    scene.fracture.parse_parameters(entries, scene.mesh.boundary_names);
    scene.loads.parse_parameters(entries, scene.mesh.boundary_names);
    scene.solver.parse_parameters(entries);
    scene.loading.parse_parameters(entries, scene.solver.method);
    scene.fe_reference.parse_parameters(entries);
    scene.coupling.parse_parameters(entries);
    scene.output.parse_parameters(entries, scene.mesh.boundary_names);
    scene.postprocessing.parse_parameters(entries, scene.mesh.boundary_names);

    if (scene.peridynamics.enabled && std::abs(scene.material.poissons_ratio - 1. / 3.) > 1e-6)
      {
        entries.enter_subsection("Material");
        entries.fail("Poisson's ratio", "the bond-based PD model in plane stress has nu = 1/3 "
                                        "(set 0.3333333333333333, or disable Peridynamics for an FE-only scene)");
      }
    if (scene.fracture.bilinear && scene.coupling.method == coupling::Parameters::Method::splice)
      {
        // softening bonds in the hybrid are not done yet (doc/theory.md §3.2)
        entries.enter_subsection("Fracture");
        entries.fail("Bond law", "bilinear bonds are followed by all-PD ADR and the all-PD implicit solver; the PD/FE "
                                 "hybrid (Coupling/Method = splice) breaks brittle bonds only");
      }
    if (scene.fracture.bilinear && scene.solver.method != "implicit")
      {
        // the saw-tooth serves the sequentially linear analysis; ADR follows the envelope
        if (scene.fracture.teeth != 32)
          {
            entries.enter_subsection("Fracture");
            entries.fail("Teeth", "applies to the implicit solver (Solver/Method = implicit); ADR follows the "
                                  "softening envelope itself");
          }
        scene.fracture.teeth = 0;
      }
    if (scene.coupling.method == coupling::Parameters::Method::splice)
      {
        // what the splice hybrid of doc/theory.md §17 supports so far
        const auto refuse = [&](const std::string &subsection, const std::string &entry, const std::string &why) {
          entries.enter_subsection(subsection);
          entries.fail(entry, why + " (Coupling/Method = splice)");
        };
        if (!scene.peridynamics.enabled)
          refuse("Peridynamics", "Enabled", "the hybrid needs the PD model");
        if (scene.peridynamics.correction != "tensor" && scene.peridynamics.correction != "tensor+consistent")
          refuse(
            "Peridynamics", "Stiffness correction",
            "the hybrid needs 'tensor' or 'tensor+consistent': the PD and FE materials must agree, or the fields near the "
            "interface are wrong");
        if (scene.solver.method != "implicit" && scene.solver.method != "adr")
          refuse("Solver", "Method", "the hybrid is solved by 'implicit' (one linear solve per stage) or 'adr'");
        if (scene.solver.method == "implicit" && scene.solver.linear_solver == solvers::LinearSolver::cg_amg)
          refuse("Solver", "Linear solver",
                 "the hybrid matrix is not symmetric, so neither CG nor Cholesky applies; the hybrid solves "
                 "with 'direct' (UMFPACK) or 'gmres-amg'");
        if (scene.fracture.enabled && scene.solver.method != "adr")
          refuse("Solver", "Method",
                 "fracture in the hybrid is followed by ADR (set 'adr'); the implicit hybrid is elastic only");
        if (scene.coupling.adaptive && !scene.fracture.enabled)
          refuse("Coupling", "Adaptive",
                 "switching is driven by the critical stretch s0: it needs Fracture/Enabled = true");
        if (scene.coupling.refinement_levels > 0 && scene.peridynamics.correction == "tensor+consistent")
          refuse("Peridynamics", "Stiffness correction",
                 "with Coupling/Refinement levels the cells outside the refined zone are coarser than the horizon, "
                 "where 'tensor+consistent' has no consistent weights: use 'tensor'");
        if (scene.coupling.adaptive && scene.loading.protocol == "ramp")
          refuse("Loading", "Protocol",
                 "with Coupling/Adaptive a switch re-solves the state at the same load, which a ramp, raising the "
                 "load every iteration, does not have: use 'steps' or 'once'");
      }
    else if (scene.coupling.adaptive)
      {
        entries.enter_subsection("Coupling");
        entries.fail("Adaptive", "switching FE cells to PD needs the hybrid: set Coupling/Method = splice");
      }
    else if (scene.solver.method == "implicit" && scene.solver.linear_solver == solvers::LinearSolver::gmres_amg)
      {
        entries.enter_subsection("Solver");
        entries.fail("Linear solver", "gmres-amg is for the non-symmetric PD/FE hybrid (Coupling/Method = splice); "
                                      "the PD stiffness is symmetric: set 'cg-amg' or 'direct'");
      }
    if (!scene.peridynamics.enabled && !scene.fe_reference.enabled)
      {
        entries.enter_subsection("Peridynamics");
        entries.fail("Enabled", "nothing to compute: Peridynamics and FE reference are both disabled");
      }
    if (scene.loads.tractions.empty() && scene.loads.displacements.empty())
      {
        entries.enter_subsection("Loads");
        entries.fail("Traction", "the scene has neither a traction nor a prescribed displacement");
      }

    std::string origin = entries.where("Output/Directory");
    if (!output_directory.empty())
      {
        scene.output.directory = output_directory;
        origin                 = "command line (--output)";
      }
    if (scene.output.directory.empty())
      scene.output.directory = scene.name;
    scene.output.directory = io::absolute_path(scene.output.directory);
    io::check_output_directory(scene.output.directory, origin);

    // the effective parameters, to repeat the run (parameters.prm): the
    // folders resolved, so that the file works from anywhere
    prm.set("Name", scene.name);
    prm.enter_subsection("Mesh");
    prm.set("File", scene.mesh.file);
    prm.leave_subsection();
    prm.enter_subsection("Output");
    prm.set("Directory", scene.output.directory);
    prm.leave_subsection();
    std::ostringstream effective;
    prm.print_parameters(effective,
                         dealii::ParameterHandler::ShortPRM | dealii::ParameterHandler::KeepDeclarationOrder);
    scene.effective_parameters = effective.str();
    return scene;
  }
} // namespace pdfe::scene
