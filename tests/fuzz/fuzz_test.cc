// A deterministic fuzz test of pdfe's input (doc/theory.md §13: every run
// ends well). From a fixed seed, a few thousand scenes and mesh files mutated
// from a small corpus of valid ones run through the whole command line,
// simulator::run_command_line(), in process: starting a pdfe costs 0.8 s of
// library loading, a run of these tiny scenes a few milliseconds. Each run
// must end with status 0, 1, 2 or 3, without a crash and in time: bad input
// (2) with one line "pdfe: error: ..." and nothing written; a run (0, 1, 3)
// with its summary.json and no half-written file (io::write_atomically's
// ".tmp"). An internal error is a finding. A watchdog asks a slow run to stop
// after a time budget, as SIGTERM would, so that status 3 is an end too.
//
// A third suite restarts a stopped run (`pdfe --restart`) from its
// checkpoint.h5 and parameters.prm, mutated (flipped, inserted, deleted
// bytes, a cut, zeroed blocks, edited entries, options): each must end in
// bad input (2, one line on stderr, C's included, and the folder as it was)
// or in the uninterrupted run's bytes.
//
// The inputs depend on the seed only, not on the outcomes (a slow run may end
// as 3 on a busy machine and as 0 on an idle one). For a finding, the test
// leaves the input in fuzz_findings/ of its working folder. Environment:
// PDFE_FUZZ_CASE=N runs only case N (the same input as in the full sequence);
// by hand, PDFE_FUZZ_SEED and PDFE_FUZZ_RUNS explore other sequences, and
// PDFE_FUZZ_SKIP=N,M,... passes over cases that crash or hang, to look further.
#include <pdfe/base/messages.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/command_line.h>

#include <deal.II/base/mpi.h>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using Clock  = std::chrono::steady_clock;

namespace
{
  constexpr std::uint32_t default_seed         = 20240917;
  constexpr unsigned int  default_scene_runs   = 2000;
  constexpr unsigned int  default_mesh_runs    = 1000; // each forks a reader (source/mesh/mesh.cc): ~40 ms
  constexpr unsigned int  default_restart_runs = 300;

  /// A run longer than this is asked to stop (status 3): mutated load steps and iteration limits.
  constexpr auto time_budget = std::chrono::milliseconds(500);
  /// A run still going this long after its stop request hangs: the test aborts, naming the case.
  constexpr auto hang_limit = std::chrono::seconds(10);

  /**
   * Bounds on what a mutated scene may ask for (cells, bonds, FE unknowns).
   * pdfe does not refuse enormous meshes yet (Subdivisions = 999999, 999999
   * passes its checks) and builds them before any stop request is polled;
   * such cases are counted as "too large" and not run, until pdfe refuses them
   * itself.
   */
  constexpr double max_cells = 20000, max_bonds = 2e6, max_fe_dofs = 2e5;

  /// The address space of the test while it fuzzes: a mutated count may ask for an enormous allocation.
  constexpr rlim_t address_space_limit = rlim_t(8) << 30;

  unsigned long
  from_environment(const char *name, const unsigned long fallback)
  {
    const char *value = std::getenv(name);
    return value && *value ? std::stoul(value) : fallback;
  }

  // ---------------------------------------------------------------- corpus

  /// Small valid scenes, each a run of milliseconds; @DATA@ is tests/data.
  const std::vector<std::pair<std::string, std::string>> scene_corpus = {
    {"elastic", R"(# tests/cli/scenes/small.prm: ADR, traction on two edges
subsection Mesh
  set Source = rectangle
  subsection Rectangle
    set Lower left corner  = 0, 0
    set Upper right corner = 0.01, 0.01
    set Subdivisions       = 8, 8
  end
end
subsection Loads
  set Traction = y=max: normal 1e6; y=min: normal 1e6
end
subsection FE reference
  set Enabled = false
end
subsection Output
  set Plots = false
end
)"},
    {"fracture", R"(# an edge pre-crack, displacement control in load steps, frames and damage maps
subsection Mesh
  set Source = rectangle
  subsection Rectangle
    set Lower left corner  = 0, -0.004
    set Upper right corner = 0.01, 0.004
    set Subdivisions       = 10, 8
  end
end
subsection Material
  set Fracture energy = 30
end
subsection Peridynamics
  set Horizon factor       = 3
  set Stiffness correction = tensor
end
subsection Fracture
  set Enabled       = true
  set Pre-cracks    = -0.001, 0; 0.004, 0
  set No-fail zones = y=max: 0.001; y=min: 0.001
end
subsection Loads
  set Prescribed displacement = y=min: free, -2e-5*t; y=max: free, 2e-5*t
end
subsection Loading
  set Protocol   = steps
  set Load steps = 3
end
subsection FE reference
  set Enabled = false
end
subsection Output
  set Plots         = false
  set Frames        = every step
  set Edge profiles =
  set Damage maps   = 0.5, 1
end
subsection Postprocessing
  set Expected crack line    = 0
  set Stress-strain boundary = y=max
end
)"},
    {"implicit", R"(# the implicit solver with the direct solver, fracture under traction, a checkpoint
subsection Mesh
  set Source = rectangle
  subsection Rectangle
    set Lower left corner  = 0, 0
    set Upper right corner = 0.008, 0.004
    set Subdivisions       = 8, 4
  end
end
subsection Peridynamics
  set Micromodulus         = constant
  set Stiffness correction = energy
end
subsection Fracture
  set Enabled = true
end
subsection Loads
  set Traction = x=max: normal 1e6; x=min: normal 1e6
end
subsection Solver
  set Method        = implicit
  set Linear solver = direct
end
subsection Loading
  set Protocol   = steps
  set Load steps = 2
end
subsection FE reference
  set Enabled = false
end
subsection Output
  set Plots            = false
  set Format           = hdf5
  set Checkpoint every = 1
end
)"},
    {"fe_reference", R"(# the FE reference on a 4 x 4 grid, stress concentration points, HDF5
subsection Mesh
  set Source = rectangle
  subsection Rectangle
    set Lower left corner  = -0.002, -0.002
    set Upper right corner = 0.002, 0.002
    set Subdivisions       = 4, 4
  end
end
subsection Loads
  set Traction = y=max: 0, 1e6; y=min: 0, -1e6
end
subsection FE reference
  set Enabled     = true
  set Degree      = 1
  set Refinements = 0
end
subsection Output
  set Plots  = false
  set Format = hdf5
end
subsection Postprocessing
  set Stress concentration points = 0, 0; 0.001, 0
  set Nominal stress              = 1e6
end
)"},
    {"plate", R"(# a small plate with a hole, local refinement, FE reference Q2, a clamped edge
subsection Mesh
  set Source             = plate with hole
  set Global refinements = 1
  subsection Plate with hole
    set Hole radius = 0.001
    set Half width  = 0.003
  end
  subsection Local refinement
    set Box    = auto
    set Levels = 1
  end
end
subsection Loads
  set Traction                = y=max: normal 1e6
  set Prescribed displacement = y=min: 0, 0
end
subsection FE reference
  set Enabled     = true
  set Degree      = 2
  set Refinements = 0
end
subsection Output
  set Plots = false
end
)"},
    {"mesh_file", R"(# a Gmsh file in mm, refined and distorted, the FE reference on it
subsection Mesh
  set Source             = file
  set File               = @DATA@/rectangle_3x2_mm.msh
  set Length unit        = 1e-3
  set Global refinements = 1
  set Random distortion  = 0.1
end
subsection Loads
  set Traction = id 5: normal 1e6; id 6: normal 1e6
end
subsection FE reference
  set Enabled     = true
  set Degree      = 1
  set Refinements = 0
end
subsection Output
  set Plots = false
end
)"},
  };

  /// Small valid mesh files (tests/data), each run with mesh_scene.
  const std::vector<std::string> mesh_corpus = {"rectangle_3x2_mm.msh",     "rectangle_3x2_mm.inp",
                                                "rectangle_3x2_mm.ucd",     "rectangle_3x2_mm.vtk",
                                                "rectangle_4x2_mm_v41.msh", "rectangle_3x2_mm_sets.inp"};

  /// The scene of a mutated mesh file @MESH@ (in mm): boundaries by position, which every format has.
  const std::string mesh_scene = R"(subsection Mesh
  set Source             = file
  set File               = @MESH@
  set Length unit        = 1e-3
  set Global refinements = 1
end
subsection Loads
  set Traction = x=min: normal 1e6; x=max: normal 1e6
end
subsection FE reference
  set Enabled     = true
  set Degree      = 1
  set Refinements = 0
end
subsection Output
  set Plots = false
end
)";

  /// The run the restart suite stops after step 1 of 3 and continues: fracture, frames, damage maps, a checkpoint every step.
  const std::string restart_scene = R"(subsection Mesh
  set Source = rectangle
  subsection Rectangle
    set Lower left corner  = 0, -0.004
    set Upper right corner = 0.01, 0.004
    set Subdivisions       = 10, 8
  end
end
subsection Material
  set Fracture energy = 30
end
subsection Peridynamics
  set Stiffness correction = tensor
end
subsection Fracture
  set Enabled       = true
  set Pre-cracks    = -0.001, 0; 0.004, 0
  set No-fail zones = y=max: 0.001; y=min: 0.001
end
subsection Loads
  set Prescribed displacement = y=min: free, -2e-5*t; y=max: free, 2e-5*t
end
subsection Loading
  set Protocol   = steps
  set Load steps = 3
end
subsection FE reference
  set Enabled = false
end
subsection Output
  set Plots            = false
  set Frames           = every step
  set Damage maps      = 0.5, 1
  set Checkpoint every = 1
end
)";

  std::string
  replace_all(std::string text, const std::string &what, const std::string &by)
  {
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + by.size()))
      text.replace(at, what.size(), by);
    return text;
  }

  std::string
  read_file(const fs::path &path)
  {
    std::ifstream      in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  void
  write_file(const fs::path &path, const std::string &text)
  {
    std::ofstream(path, std::ios::binary) << text;
  }

  std::vector<std::string>
  split_lines(const std::string &text)
  {
    std::vector<std::string> lines;
    std::istringstream       in(text);
    for (std::string line; std::getline(in, line);)
      lines.push_back(line);
    return lines;
  }

  std::string
  join_lines(const std::vector<std::string> &lines)
  {
    std::string text;
    for (const auto &line : lines)
      text += line + "\n";
    return text;
  }

  // -------------------------------------------------------------- mutation

  /// Values that break parsers and checks: limits, non-numbers, nothing, too much, bytes.
  const std::vector<std::string> &
  special_values()
  {
    static const std::vector<std::string> values = {"0",
                                                    "-1",
                                                    "1",
                                                    "1e308",
                                                    "-1e308",
                                                    "1e-300",
                                                    "nan",
                                                    "inf",
                                                    "-inf",
                                                    "",
                                                    "100000",
                                                    "4294967296",
                                                    "18446744073709551616",
                                                    "-2147483648",
                                                    "0x10",
                                                    "1,",
                                                    ",",
                                                    ";",
                                                    ":",
                                                    "|",
                                                    "=",
                                                    "1, 2, 3",
                                                    std::string(5000, 'x'),
                                                    "../../x",
                                                    "/dev/zero",
                                                    "\xc3\xa4\xe2\x82\xac",
                                                    "\xff\xfe",
                                                    std::string("1\0"
                                                                "2",
                                                                3),
                                                    "true",
                                                    "false",
                                                    "auto",
                                                    "free",
                                                    "x=max",
                                                    "y=min: 0, 0",
                                                    "id 4294967295",
                                                    "x=1e308: normal 1",
                                                    "t/0",
                                                    "sqrt(-1)*t",
                                                    "steps",
                                                    "ramp",
                                                    "implicit",
                                                    "cg-amg",
                                                    "file",
                                                    "plate with hole",
                                                    "hdf5",
                                                    "every step"};
    return values;
  }

  /// Numbers for a mesh file: counts, indices and coordinates off by a little and by a lot.
  const std::vector<std::string> &
  special_numbers()
  {
    static const std::vector<std::string> numbers = {"0",
                                                     "-1",
                                                     "1",
                                                     "2",
                                                     "3",
                                                     "100000",
                                                     "4294967296",
                                                     "4294967295",
                                                     "2147483648",
                                                     "-2147483648",
                                                     "99999999999999999999",
                                                     "1e308",
                                                     "-1e308",
                                                     "1e-300",
                                                     "nan",
                                                     "inf",
                                                     "-inf",
                                                     "1.5",
                                                     "",
                                                     "x"};
    return numbers;
  }

  /// Bytes that mean something to a parameter file or a mesh reader.
  constexpr std::array<char, 14> special_bytes = {'\0', '\n', '\r', '\t', ' ', '=', ';',
                                                  ',',  '#',  '\\', '$',  '*', '-', '\xff'};

  /// One input of the fuzz test: a scene (and a mesh file), and the extra command-line arguments.
  struct Case
  {
    std::string              scene;
    std::string              mesh;           ///< empty: the scene names its mesh itself
    std::string              mesh_extension; ///< of the mesh file, which selects its reader
    std::vector<std::string> arguments;
    std::string              description; ///< corpus entry and mutations, for the report
  };

  /// One input of the restart suite: a stopped run's checkpoint.h5 and parameters.prm, and the extra arguments.
  struct RestartCase
  {
    std::string              checkpoint;
    std::string              parameters;
    std::vector<std::string> arguments; ///< "@OTHER@": a second folder
    std::string              description;
  };

  /**
   * Mutations from mt19937 alone (its sequence is fixed by the standard,
   * std::uniform_int_distribution's is not): the same seed gives the same cases
   * with any standard library.
   */
  class Mutator
  {
  public:
    explicit Mutator(const std::uint32_t seed)
      : random(seed)
    {}

    /// A number in [0, n), n > 0.
    std::size_t
    below(const std::size_t n)
    {
      return random() % n;
    }

    const std::string &
    pick(const std::vector<std::string> &from)
    {
      return from[below(from.size())];
    }

    /// A scene of the corpus with one to three mutations.
    Case
    scene_case(const std::string &data_folder)
    {
      const auto &[name, text] = scene_corpus[below(scene_corpus.size())];
      Case c;
      c.scene       = replace_all(text, "@DATA@", data_folder);
      c.description = "scene '" + name + "'";
      for (std::size_t n = 1 + below(3); n > 0; --n)
        mutate_scene(c);
      return c;
    }

    /// A mesh file of the corpus with one to three mutations.
    Case
    mesh_case(const std::string &data_folder)
    {
      const auto &name = mesh_corpus[below(mesh_corpus.size())];
      Case        c;
      c.scene          = mesh_scene;
      c.mesh           = read_file(fs::path(data_folder) / name);
      c.mesh_extension = fs::path(name).extension().string();
      c.description    = "mesh '" + name + "'";
      for (std::size_t n = 1 + below(3); n > 0; --n)
        mutate_mesh(c);
      return c;
    }

    /// The stopped run's @p checkpoint and @p parameters with one or two mutations.
    RestartCase
    restart_case(const std::string &checkpoint, const std::string &parameters)
    {
      RestartCase r{checkpoint, parameters, {}, "stopped run"};
      for (std::size_t n = 1 + below(2); n > 0; --n)
        switch (below(5))
          {
            case 0:
            case 1:
              mutate_checkpoint(r.checkpoint, r.description);
              break;
            case 2:
            case 3:
              {
                // the scene's mutations, options among them
                Case c{r.parameters, "", "", r.arguments, r.description + ", parameters.prm"};
                mutate_scene(c);
                r.parameters  = c.scene;
                r.arguments   = c.arguments;
                r.description = c.description;
                break;
              }
            default:
              {
                // what a restart may change, and what it may not
                static const std::vector<std::string> options = {"--output=@OTHER@",
                                                                 "--stop-after=1",
                                                                 "--stop-after=2",
                                                                 "--threads=2",
                                                                 "--set=Output/Checkpoint every=2",
                                                                 "--set=Output/Progress interval=0",
                                                                 "--set=Loading/Load steps=4",
                                                                 "--set=Material/Fracture energy=31"};
                const std::string                    &option  = pick(options);
                r.description += ", option " + option;
                r.arguments.push_back(option);
              }
          }
      return r;
    }

  private:
    std::mt19937 random;

    /// The bytes of a checkpoint: flipped, inserted, deleted or cut, 2000 of them zeroed, all removed, some added.
    void
    mutate_checkpoint(std::string &bytes, std::string &description)
    {
      description += ", checkpoint.h5";
      switch (below(5))
        {
          case 0:
            {
              const std::size_t at = below(bytes.size() + 1), n = std::min<std::size_t>(2000, bytes.size() - at);
              std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(at), n, '\0');
              description += ", " + std::to_string(n) + " zero bytes at " + std::to_string(at);
              break;
            }
          case 1:
            bytes.clear();
            description += " emptied";
            break;
          case 2:
            {
              const std::size_t n = 1 + below(600);
              for (std::size_t k = 0; k < n; ++k)
                bytes.push_back(static_cast<char>(below(256)));
              description += ", " + std::to_string(n) + " bytes appended";
              break;
            }
          default:
            mutate_bytes(bytes, description);
        }
    }

    /// The line mutations of scenes and meshes: line @p l deleted (@p kind 0),
    /// duplicated (1) or swapped with a random line (2).
    void
    edit_line(std::vector<std::string> &lines, const std::size_t l, const unsigned int kind, std::string &description)
    {
      if (kind == 0)
        {
          description += ", line " + std::to_string(l + 1) + " deleted";
          lines.erase(lines.begin() + l);
        }
      else if (kind == 1)
        {
          description += ", line " + std::to_string(l + 1) + " duplicated";
          lines.insert(lines.begin() + l, lines[l]);
        }
      else
        {
          const std::size_t m = below(lines.size());
          description += ", lines " + std::to_string(l + 1) + " and " + std::to_string(m + 1) + " swapped";
          std::swap(lines[l], lines[m]);
        }
    }

    void
    mutate_scene(Case &c)
    {
      auto lines = split_lines(c.scene);
      if (lines.empty())
        lines.emplace_back();
      const std::size_t  l    = below(lines.size());
      const unsigned int kind = below(12);
      switch (kind)
        {
          case 0:
          case 1:
          case 2:
            edit_line(lines, l, kind, c.description);
            break;
          case 3:
          case 4:
            {
              // the value of an entry: the checks of each parameter
              const auto        entries = entry_lines(lines);
              const std::size_t e       = entries.empty() ? l : entries[below(entries.size())];
              const auto        equal   = lines[e].find('=');
              const std::string value   = pick(special_values());
              c.description += ", value of line " + std::to_string(e + 1) + " = '" + printable(value) + "'";
              lines[e] = (equal == std::string::npos ? lines[e] + " =" : lines[e].substr(0, equal + 1)) + " " + value;
              break;
            }
          case 5:
            {
              // a number inside a value ("y=max: normal 1e6"): the parsers of lists and expressions
              const auto numbers = number_positions(lines[l]);
              if (numbers.empty())
                return mutate_scene(c);
              const auto [at, length] = numbers[below(numbers.size())];
              const std::string value = pick(special_numbers());
              c.description += ", a number of line " + std::to_string(l + 1) + " = '" + printable(value) + "'";
              lines[l].replace(at, length, value);
              break;
            }
          case 6:
            {
              // sections in the wrong place: entries that do not exist there
              std::vector<std::size_t> sections;
              for (std::size_t k = 0; k < lines.size(); ++k)
                if (lines[k].find("subsection ") != std::string::npos)
                  sections.push_back(k);
              if (sections.size() < 2)
                return mutate_scene(c);
              const std::size_t a = sections[below(sections.size())], b = sections[below(sections.size())];
              c.description +=
                ", sections of lines " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " swapped";
              std::swap(lines[a], lines[b]);
              break;
            }
          case 7:
            {
              // the same entry through --set: apply_override and the origin "command line"
              const auto        paths = entry_paths(lines);
              const std::string value = pick(special_values());
              const std::string path  = paths.empty() ? "Material/Thickness" : pick(paths);
              c.description += ", --set '" + path + "=" + printable(value) + "'";
              c.arguments.push_back("--set");
              c.arguments.push_back(path + "=" + value);
              break;
            }
          case 8:
            {
              static const std::vector<std::string> options = {
                "--threads=1", "--threads=0", "--threads=2", "--stop-after=1", "--print-parameters",     "--help",
                "--version",   "--colour",    "--set",       "--restart=.",    "--stop-after=4294967296"};
              const std::string &option = pick(options);
              c.description += ", option " + option;
              c.arguments.push_back(option);
              break;
            }
          default:
            return mutate_bytes(c.scene, c.description);
        }
      c.scene = join_lines(lines);
    }

    void
    mutate_mesh(Case &c)
    {
      auto lines = split_lines(c.mesh);
      if (lines.empty())
        return mutate_bytes(c.mesh, c.description);
      const std::size_t  l    = below(lines.size());
      const unsigned int kind = below(10);
      switch (kind)
        {
          case 0:
          case 1:
          case 2:
            edit_line(lines, l, kind, c.description);
            break;
          case 3:
          case 4:
          case 5:
          case 6:
            {
              // counts, node indices of a cell, coordinates, tags: off by one or far off
              const auto numbers = number_positions(lines[l]);
              if (numbers.empty())
                return mutate_mesh(c);
              const auto [at, length] = numbers[below(numbers.size())];
              const std::string old   = lines[l].substr(at, length);
              std::string       value;
              switch (below(3))
                {
                  case 0:
                    value = pick(special_numbers());
                    break;
                  case 1:
                    value = old.find_first_not_of("0123456789") == std::string::npos ?
                              std::to_string(std::stoull("0" + old.substr(0, 18)) + 1) :
                              "-" + old;
                    break;
                  default:
                    value = old.find_first_not_of("0123456789") == std::string::npos && old.size() < 18 ?
                              std::to_string(std::stoull(old) > 0 ? std::stoull(old) - 1 : 0) :
                              old + "0";
                }
              c.description +=
                ", number '" + old + "' of line " + std::to_string(l + 1) + " = '" + printable(value) + "'";
              lines[l].replace(at, length, value);
              break;
            }
          case 7:
            {
              static const std::vector<std::string> garbage = {"",
                                                               "1 2 3",
                                                               "$EndNodes",
                                                               "$Elements",
                                                               "*ELEMENT, TYPE=CPS4",
                                                               "CELLS 1 5",
                                                               "1 0 quad 1 2 3 4",
                                                               "$EndElements",
                                                               "end"};
              const std::string                    &line    = pick(garbage);
              c.description += ", line '" + line + "' inserted before line " + std::to_string(l + 1);
              lines.insert(lines.begin() + l, line);
              break;
            }
          default:
            return mutate_bytes(c.mesh, c.description);
        }
      c.mesh = join_lines(lines);
    }

    /// A byte flipped, inserted or deleted, or the text cut short.
    void
    mutate_bytes(std::string &text, std::string &description)
    {
      if (text.empty())
        text = " ";
      const std::size_t at = below(text.size());
      switch (below(4))
        {
          case 0:
            text[at] = static_cast<char>(text[at] ^ (1 << below(8)));
            description += ", byte " + std::to_string(at) + " flipped";
            break;
          case 1:
            text.insert(text.begin() + at, special_bytes[below(special_bytes.size())]);
            description += ", a byte inserted at " + std::to_string(at);
            break;
          case 2:
            text.erase(at, 1);
            description += ", byte " + std::to_string(at) + " deleted";
            break;
          default:
            text.resize(at);
            description += ", cut after " + std::to_string(at) + " bytes";
        }
    }

    /// The lines that set an entry.
    static std::vector<std::size_t>
    entry_lines(const std::vector<std::string> &lines)
    {
      std::vector<std::size_t> entries;
      for (std::size_t k = 0; k < lines.size(); ++k)
        if (lines[k].find("set ") != std::string::npos)
          entries.push_back(k);
      return entries;
    }

    /// "Section/Entry" of each entry the scene sets, for --set.
    static std::vector<std::string>
    entry_paths(const std::vector<std::string> &lines)
    {
      std::vector<std::string> sections, paths;
      for (const auto &line : lines)
        {
          std::istringstream words(line);
          std::string        keyword, rest;
          words >> keyword;
          std::getline(words, rest);
          rest = rest.empty() ? rest : rest.substr(1);
          if (keyword == "subsection")
            sections.push_back(rest);
          else if (keyword == "end" && !sections.empty())
            sections.pop_back();
          else if (keyword == "set")
            {
              std::string path;
              for (const auto &s : sections)
                path += s + "/";
              const auto  equal = rest.find('=');
              std::string entry = rest.substr(0, equal);
              while (!entry.empty() && entry.back() == ' ')
                entry.pop_back();
              paths.push_back(path + entry);
            }
        }
      return paths;
    }

    /// Where the numbers of @p line are: {first character, length}.
    static std::vector<std::pair<std::size_t, std::size_t>>
    number_positions(const std::string &line)
    {
      std::vector<std::pair<std::size_t, std::size_t>> numbers;
      for (std::size_t k = 0; k < line.size();)
        {
          const bool starts = std::isdigit(static_cast<unsigned char>(line[k])) &&
                              (k == 0 || !std::isalpha(static_cast<unsigned char>(line[k - 1])));
          if (!starts)
            {
              ++k;
              continue;
            }
          std::size_t end = k;
          while (end < line.size() && (std::isdigit(static_cast<unsigned char>(line[end])) ||
                                       std::string(".eE+-").find(line[end]) != std::string::npos))
            ++end;
          numbers.emplace_back(k, end - k);
          k = end;
        }
      return numbers;
    }

  public:
    /// @p text with control and non-ASCII bytes as \xNN, shortened, for one line of a report.
    static std::string
    printable(const std::string &text)
    {
      std::string p;
      for (const char c : text.substr(0, 40))
        if (c >= ' ' && c < 127)
          p += c;
        else
          {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
            p += hex;
          }
      return text.size() > 40 ? p + "...(" + std::to_string(text.size()) + " bytes)" : p;
    }
  };

  // ------------------------------------------------------------------ runs

  /// Asks the run to stop (as SIGTERM would) after time_budget; aborts the test if it then hangs.
  class Watchdog
  {
  public:
    explicit Watchdog(const std::string &label_)
      : label(label_)
      , thread([this] { watch(); })
    {}

    ~Watchdog()
    {
      {
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
      }
      wake.notify_one();
      thread.join();
    }

    bool
    fired() const
    {
      return stopped;
    }

  private:
    const std::string       label;
    std::mutex              mutex;
    std::condition_variable wake;
    bool                    done = false;
    std::atomic<bool>       stopped{false};
    std::thread             thread; // last: starts when the rest is ready

    void
    watch()
    {
      std::unique_lock<std::mutex> lock(mutex);
      if (wake.wait_for(lock, time_budget, [this] { return done; }))
        return;
      stopped = true;
      pdfe::request_stop(SIGTERM);
      if (wake.wait_for(lock, hang_limit, [this] { return done; }))
        return;
      std::fprintf(stderr, "fuzz: %s does not end %lld s after a stop request\n", label.c_str(),
                   static_cast<long long>(hang_limit.count()));
      std::abort();
    }
  };

  /// Limits the address space of the test process while it lives (not under AddressSanitizer, which reserves terabytes).
  class AddressSpaceLimit
  {
  public:
    AddressSpaceLimit()
    {
#ifndef __SANITIZE_ADDRESS__
      getrlimit(RLIMIT_AS, &old);
      rlimit limited   = old;
      limited.rlim_cur = std::min(old.rlim_cur, address_space_limit);
      setrlimit(RLIMIT_AS, &limited);
#endif
    }
    ~AddressSpaceLimit()
    {
#ifndef __SANITIZE_ADDRESS__
      setrlimit(RLIMIT_AS, &old);
#endif
    }

  private:
    rlimit old{};
  };

  std::size_t
  count_lines(const std::string &text)
  {
    return std::count(text.begin(), text.end(), '\n');
  }

  /**
   * Whether the scene asks for more than max_cells, max_bonds or max_fe_dofs
   * (an estimate from above). A scene that read_scene() refuses is not too
   * large: its run must refuse it the same way.
   */
  bool
  too_large(const fs::path &scene_file, const std::vector<std::string> &arguments, const fs::path &output)
  {
    std::vector<std::string> overrides;
    for (std::size_t k = 0; k + 1 < arguments.size(); ++k)
      if (arguments[k] == "--set")
        overrides.push_back(arguments[k + 1]);
    pdfe::scene::Scene scene;
    try
      {
        const pdfe::StreamCapture quiet(std::cerr);
        scene = pdfe::scene::read_scene(scene_file.string(), overrides, output.string());
      }
    catch (...)
      {
        return false;
      }
    const auto &m = scene.mesh;
    double      cells;
    using Source = pdfe::mesh::Parameters::Source;
    if (m.source == Source::rectangle)
      cells = double(m.subdivisions[0]) * m.subdivisions[1];
    else if (m.source == Source::plate_with_hole)
      {
        // 8 cells around the hole, padding cells about as large as the hole's square
        const double n = std::ceil((m.half_width - m.hole_block_half_width) / m.hole_block_half_width) + 1;
        cells          = 8 + (2 * n + 2) * (2 * n + 2);
      }
    else
      cells = count_lines(read_file(m.file)); // a cell takes a line in every format
    const double local = m.refinement_box.empty() ? 1 : std::pow(4., m.refinement_levels);
    cells *= std::pow(4., m.global_refinements) * local;
    const auto  &pd = scene.peridynamics;
    const double neighbours =
      pd.horizon > 0 ? cells : std::min(cells, 4 * pd.horizon_factor * pd.horizon_factor * local);
    const double fe_dofs = scene.fe_reference.enabled ? cells * std::pow(4., scene.fe_reference.refinements) * 2 *
                                                          std::pow(scene.fe_reference.degree + 1, 2) :
                                                        0;
    return !(cells <= max_cells) || (pd.enabled && !(cells * neighbours <= max_bonds)) || !(fe_dofs <= max_fe_dofs);
  }

  bool
  has_temporary_file(const fs::path &folder)
  {
    std::error_code ec;
    for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".tmp")
        return true;
    return false;
  }

  /// The tally of a suite: runs per status and the findings.
  struct Tally
  {
    std::map<std::string, unsigned int> outcomes;
    std::vector<std::string>            findings;
    unsigned int                        runs = 0;
  };

  /**
   * Runs case @p number in @p work and checks how it ended. Returns what is
   * wrong with the end, or nothing.
   */
  std::string
  run_case(const Case &c, const std::string &label, const fs::path &work, Tally &tally)
  {
    const fs::path scene_file = work / "fuzz_scene.prm";
    const fs::path mesh_file  = work / ("fuzz_mesh" + c.mesh_extension);
    const fs::path output     = work / "fuzz_out";
    fs::remove_all(output);
    write_file(scene_file, replace_all(c.scene, "@MESH@", mesh_file.string()));
    if (!c.mesh.empty())
      write_file(mesh_file, c.mesh);
    // what a crash leaves: the case it happened in
    write_file(work / "fuzz_current.txt", label + ": " + c.description + "\n");

    // --output last: a mutated option without its value ("--set") cannot take it and write elsewhere
    std::vector<std::string> arguments{scene_file.string()};
    arguments.insert(arguments.end(), c.arguments.begin(), c.arguments.end());
    arguments.insert(arguments.end(), {"--output", output.string()});
    if (too_large(scene_file, c.arguments, output))
      {
        ++tally.outcomes["too large, not run"];
        return "";
      }

    pdfe::clear_stop_request();
    std::ostringstream out, err;
    std::string        captured; // what the run printed on std::cerr and std::cout
    int                status = -1;
    bool               stopped_by_watchdog;
    std::string        escaped;
    {
      const pdfe::StreamCapture cerr_capture(std::cerr), cout_capture(std::cout);
      Watchdog                  watchdog(label);
      try
        {
          status = pdfe::simulator::run_command_line(arguments, MPI_COMM_WORLD, out, err);
        }
      catch (const std::exception &e)
        {
          escaped = e.what();
        }
      catch (...)
        {
          escaped = "an exception not derived from std::exception";
        }
      stopped_by_watchdog = watchdog.fired();
      captured            = cerr_capture.text() + cout_capture.text();
    }
    pdfe::clear_stop_request();
    ++tally.runs;
    ++tally.outcomes[status >= 0 ? "status " + std::to_string(status) : "exception"];
    if (stopped_by_watchdog)
      ++tally.outcomes["stopped by the watchdog"];

    const std::string error_text = err.str();
    std::string       problem;
    const bool        informational = std::any_of(c.arguments.begin(), c.arguments.end(), [](const std::string &a) {
      return a == "--help" || a == "--version" || a == "--print-parameters";
    });
    const fs::path    summary       = output / "summary.json";
    if (!escaped.empty())
      problem = "exception escaped run_command_line: " + escaped;
    else if (status < 0 || status > 3)
      problem = "exit status " + std::to_string(status);
    else if (error_text.find("internal error") != std::string::npos ||
             captured.find("internal error") != std::string::npos)
      problem = "internal error: " + error_text + captured;
    else if (status == 2)
      {
        if (count_lines(error_text) != 1 || error_text.back() != '\n' || error_text.rfind("pdfe: error: ", 0) != 0)
          problem = "status 2 with error output '" + error_text + "'";
        else if (!captured.empty())
          problem = "status 2 with more output on std::cerr: '" + captured + "'";
        else if (fs::exists(output))
          problem = "status 2 but the output folder was written: " + error_text;
      }
    else if (status == 3 && !fs::exists(output))
      {
        // stopped before the output folder: one line, and nothing written
        if (!stopped_by_watchdog)
          problem = "status 3 before any output without a stop request";
        else if (count_lines(error_text) != 1 || error_text.find("nothing was written") == std::string::npos)
          problem = "status 3 before any output with error output '" + error_text + "'";
      }
    else if (status == 0 && informational)
      {
        if (fs::exists(output))
          problem = "--help, --version or --print-parameters wrote the output folder";
      }
    else if (!fs::exists(summary))
      problem = "status " + std::to_string(status) + " without summary.json" +
                (error_text.empty() ? std::string() : ": " + error_text);
    else if (has_temporary_file(output))
      problem = "status " + std::to_string(status) + ": a temporary (.tmp) file is left";
    else if (read_file(summary).find("\"status\": \"internal_error\"") != std::string::npos)
      problem = "summary.json says internal_error";
    else if (status == 3 && !stopped_by_watchdog &&
             std::none_of(c.arguments.begin(), c.arguments.end(),
                          [](const std::string &a) { return a.rfind("--stop-after", 0) == 0; }))
      problem = "status 3 without a stop request";
    if (!problem.empty())
      {
        // the input, to reproduce the finding with pdfe
        const fs::path findings = work / "fuzz_findings";
        fs::create_directories(findings);
        const std::string stem      = label.substr(0, label.find(' ')) + "_" + label.substr(label.rfind(' ') + 1);
        const fs::path    mesh_copy = findings / (stem + c.mesh_extension);
        write_file(findings / (stem + ".prm"),
                   replace_all(c.scene, "@MESH@", c.mesh.empty() ? "" : mesh_copy.filename().string()));
        if (!c.mesh.empty())
          write_file(mesh_copy, c.mesh);
        std::string command = "pdfe " + stem + ".prm";
        for (const auto &a : c.arguments)
          command += " '" + a + "'";
        command += " --output out";
        write_file(findings / (stem + ".txt"), c.description + "\n" + command + "\n" + problem + "\n");
      }
    fs::remove_all(output);
    return problem;
  }

  // -------------------------------------------------------------- restarts

  /// What the process writes to its file descriptor 2 while it lives: C's stderr (HDF5's diagnostics), not std::cerr's.
  class DescriptorCapture
  {
  public:
    explicit DescriptorCapture(const fs::path &file_)
      : file(file_)
    {
      std::fflush(stderr);
      saved          = ::dup(2);
      const int into = ::open(file.c_str(), O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
      ::dup2(into, 2);
      ::close(into);
    }
    ~DescriptorCapture()
    {
      std::fflush(stderr);
      ::dup2(saved, 2);
      ::close(saved);
    }
    DescriptorCapture(const DescriptorCapture &) = delete;
    DescriptorCapture &
    operator=(const DescriptorCapture &) = delete;

    /// What was written so far.
    std::string
    text() const
    {
      std::fflush(stderr);
      return read_file(file);
    }

  private:
    const fs::path file;
    int            saved;
  };

  /// Every file under @p folder, by its path relative to it, with its bytes (none: an empty map).
  std::map<std::string, std::string>
  folder_contents(const fs::path &folder)
  {
    std::map<std::string, std::string> files;
    std::error_code                    ec;
    for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file())
        files[fs::relative(it->path(), folder).string()] = read_file(it->path());
    return files;
  }

  /// @p text without the lines that hold @p what.
  std::string
  without_lines(const std::string &text, const std::string &what)
  {
    std::string kept;
    for (const auto &line : split_lines(text))
      if (line.find(what) == std::string::npos)
        kept += line + "\n";
    return kept;
  }

  /// summary.json without what differs between two runs of the same scene (times, memory, threads).
  std::string
  comparable_summary(const std::string &text)
  {
    static const std::vector<std::string> varying = {"\"ranks\"",
                                                     "\"threads\"",
                                                     "\"peak_memory_mib\"",
                                                     "\"wall_seconds\"",
                                                     "\"solver_setup_seconds\"",
                                                     "\"solver_solve_seconds\"",
                                                     "\"bond_evaluations_per_second\"",
                                                     "_seconds\""};
    std::string                           kept    = text;
    for (const auto &v : varying)
      kept = without_lines(kept, v);
    return kept;
  }

  /// Where the result files of @p run differ from those of @p full ("": nowhere).
  std::string
  differs_from(const std::map<std::string, std::string> &full, const std::map<std::string, std::string> &run)
  {
    for (const auto &[name, bytes] : full)
      {
        // what a restart writes anew or keeps for itself
        if (name == "parameters.prm" || name == "checkpoint.h5" || name == ".pdfe-manifest" || name == ".pdfe.lock")
          continue;
        const auto it = run.find(name);
        if (it == run.end())
          return name + " is missing";
        const bool same = name == "summary.json" ? comparable_summary(it->second) == comparable_summary(bytes) :
                          name == "fields.pvd"   ? without_lines(it->second, "generated by the deal.II library") ==
                                                   without_lines(bytes, "generated by the deal.II library") :
                                                 it->second == bytes;
        if (!same)
          return name + " differs from the uninterrupted run's";
      }
    return "";
  }

  /// The restart suite's corpus: a run stopped after step 1 (its folder, checkpoint.h5, parameters.prm) and the uninterrupted run's files.
  struct RestartCorpus
  {
    fs::path                           stopped;
    std::string                        checkpoint, parameters;
    std::map<std::string, std::string> full;
  };

  RestartCorpus
  make_restart_corpus(const fs::path &folder)
  {
    fs::remove_all(folder);
    fs::create_directories(folder);
    write_file(folder / "scene.prm", restart_scene);
    const auto run = [&](const std::vector<std::string> &extra, const fs::path &output) {
      std::vector<std::string> arguments{(folder / "scene.prm").string(), "--output", output.string()};
      arguments.insert(arguments.end(), extra.begin(), extra.end());
      std::ostringstream out, err;
      pdfe::clear_stop_request();
      return pdfe::simulator::run_command_line(arguments, MPI_COMM_WORLD, out, err);
    };
    RestartCorpus corpus;
    corpus.stopped = folder / "stopped";
    EXPECT_EQ(run({}, folder / "full"), 0);
    EXPECT_EQ(run({"--stop-after", "1"}, corpus.stopped), 3);
    pdfe::clear_stop_request();
    corpus.full       = folder_contents(folder / "full");
    corpus.checkpoint = read_file(corpus.stopped / "checkpoint.h5");
    corpus.parameters = read_file(corpus.stopped / "parameters.prm");
    return corpus;
  }

  /**
   * Restarts the stopped run of @p corpus with the files and arguments of
   * @p c in a copy of its folder in @p work. Returns what is wrong with the
   * end, or nothing.
   */
  std::string
  run_restart_case(const RestartCase &c, const std::string &label, const fs::path &work, const RestartCorpus &corpus,
                   Tally &tally)
  {
    const fs::path folder = work / "restart", other = work / "restart_other";
    fs::remove_all(folder);
    fs::remove_all(other);
    fs::copy(corpus.stopped, folder, fs::copy_options::recursive);
    write_file(folder / "checkpoint.h5", c.checkpoint);
    write_file(folder / "parameters.prm", c.parameters);
    write_file(work / "fuzz_current.txt", label + ": " + c.description + "\n");
    const auto               before = folder_contents(folder);
    std::vector<std::string> arguments{"--restart", folder.string()};
    bool                     elsewhere = false, stop_after = false;
    for (const auto &a : c.arguments)
      {
        arguments.push_back(replace_all(a, "@OTHER@", other.string()));
        elsewhere |= a.find("@OTHER@") != std::string::npos;
        stop_after |= a.rfind("--stop-after", 0) == 0;
      }

    pdfe::clear_stop_request();
    std::ostringstream out, err;
    std::string        captured, escaped;
    int                status = -1;
    bool               stopped_by_watchdog;
    {
      const DescriptorCapture   descriptor(work / "fuzz_stderr.txt");
      const pdfe::StreamCapture cerr_capture(std::cerr), cout_capture(std::cout);
      Watchdog                  watchdog(label);
      try
        {
          status = pdfe::simulator::run_command_line(arguments, MPI_COMM_WORLD, out, err);
        }
      catch (const std::exception &e)
        {
          escaped = e.what();
        }
      stopped_by_watchdog = watchdog.fired();
      captured            = cerr_capture.text() + cout_capture.text() + descriptor.text();
    }
    pdfe::clear_stop_request();
    ++tally.runs;
    ++tally.outcomes[status >= 0 ? "status " + std::to_string(status) : "exception"];
    if (stopped_by_watchdog)
      ++tally.outcomes["stopped by the watchdog"];

    const std::string error_text    = err.str();
    const bool        informational = std::any_of(c.arguments.begin(), c.arguments.end(), [](const std::string &a) {
      return a == "--help" || a == "--version" || a == "--print-parameters";
    });
    const fs::path    results       = elsewhere ? other : folder;
    std::string       problem;
    if (!escaped.empty())
      problem = "exception escaped run_command_line: " + escaped;
    else if (status < 0 || status > 3 || status == 1)
      problem = "exit status " + std::to_string(status) + ": " + error_text + captured;
    else if (status == 2)
      {
        if (count_lines(error_text) != 1 || error_text.rfind("pdfe: error: ", 0) != 0)
          problem = "status 2 with error output '" + error_text + "'";
        else if (!captured.empty())
          problem = "status 2 with more output on stderr: '" + captured + "'";
        else if (folder_contents(folder) != before || fs::exists(other))
          problem = "status 2 but a folder was written: " + error_text;
      }
    else if (informational)
      {
        if (folder_contents(folder) != before || fs::exists(other))
          problem = "--help, --version or --print-parameters wrote a folder";
      }
    else if (elsewhere && folder_contents(folder) != before)
      problem = "a restart into another folder (--output) changed the stopped run's";
    else if (status == 3 && !stopped_by_watchdog && !stop_after)
      problem = "status 3 without a stop request";
    else if (status == 3 && !fs::exists(results / "summary.json"))
      problem = "status 3 without summary.json";
    else if (status == 0)
      {
        const std::string differs = differs_from(corpus.full, folder_contents(results));
        if (!differs.empty())
          problem = "status 0, but " + differs;
      }
    if (!problem.empty())
      {
        // the input, to reproduce the finding with pdfe
        const fs::path findings =
          work / "fuzz_findings" / (label.substr(0, label.find(' ')) + "_" + label.substr(label.rfind(' ') + 1));
        fs::remove_all(findings);
        fs::create_directories(findings.parent_path());
        fs::copy(corpus.stopped, findings, fs::copy_options::recursive);
        write_file(findings / "checkpoint.h5", c.checkpoint);
        write_file(findings / "parameters.prm", c.parameters);
        std::string command = "pdfe --restart " + findings.filename().string();
        for (const auto &a : c.arguments)
          command += " '" + a + "'";
        write_file(findings.string() + ".txt", c.description + "\n" + command + "\n" + problem + "\n");
      }
    fs::remove_all(folder);
    fs::remove_all(other);
    return problem;
  }

  /// Runs @p n cases that @p make draws (@p run: run_case or run_restart_case), reports the tally, and expects no finding.
  template <typename MakeCase, typename RunCase>
  void
  fuzz(const std::string &suite, const unsigned int default_runs, MakeCase make, RunCase run)
  {
    const auto              seed = static_cast<std::uint32_t>(from_environment("PDFE_FUZZ_SEED", default_seed));
    const auto              n    = from_environment("PDFE_FUZZ_RUNS", default_runs);
    const auto              only = from_environment("PDFE_FUZZ_CASE", ~0ul);
    std::set<unsigned long> skip;
    if (const char *list = std::getenv("PDFE_FUZZ_SKIP"))
      for (std::istringstream in(list); in.good();)
        {
          unsigned long k;
          if (in >> k)
            skip.insert(k);
          in.ignore(1);
        }
    const fs::path work = fs::absolute("fuzz_" + suite);
    fs::remove_all(work);
    fs::create_directories(work);

    Mutator           mutator(seed);
    Tally             tally;
    const auto        start = Clock::now();
    AddressSpaceLimit limit;
    for (unsigned long k = 0; k < n; ++k)
      {
        const auto c = make(mutator);
        if ((only != ~0ul && k != only) || skip.count(k) > 0)
          continue;
        const std::string label   = suite + " case " + std::to_string(k);
        const std::string problem = run(c, label, work, tally);
        if (!problem.empty())
          tally.findings.push_back(label + " (" + c.description + "): " + problem);
      }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();

    std::ostringstream line;
    line << "fuzz " << suite << ": seed " << seed << ", " << tally.runs << " runs in " << seconds << " s:";
    for (const auto &[outcome, count] : tally.outcomes)
      line << " " << outcome << " " << count << ";";
    line << " findings " << tally.findings.size();
    std::cout << line.str() << std::endl;
    for (const auto &f : tally.findings)
      ADD_FAILURE() << f;
    if (tally.findings.empty())
      fs::remove_all(work);
  }
} // namespace

// The corpus itself: every scene and mesh runs (status 0), so that the
// mutations start from valid input and reach past the first check.
TEST(Corpus, EveryEntryRuns)
{
  const fs::path work = fs::absolute("fuzz_corpus");
  fs::remove_all(work);
  fs::create_directories(work);
  std::vector<Case> cases;
  for (const auto &[name, text] : scene_corpus)
    cases.push_back({replace_all(text, "@DATA@", PDFE_TEST_DATA), "", "", {}, "scene '" + name + "'"});
  for (const auto &name : mesh_corpus)
    cases.push_back({mesh_scene,
                     read_file(fs::path(PDFE_TEST_DATA) / name),
                     fs::path(name).extension().string(),
                     {},
                     "mesh '" + name + "'"});
  for (const auto &c : cases)
    {
      Tally             tally;
      const auto        start   = Clock::now();
      const std::string problem = run_case(c, "corpus case 0", work, tally);
      EXPECT_EQ(problem, "") << c.description;
      EXPECT_EQ(tally.outcomes["status 0"], 1u) << c.description;
      EXPECT_EQ(tally.outcomes["stopped by the watchdog"], 0u) << c.description;
      std::cout << c.description << ": " << std::chrono::duration<double>(Clock::now() - start).count() << " s"
                << std::endl;
    }
  fs::remove_all(work);
}

std::size_t
open_file_descriptors()
{
  return std::distance(fs::directory_iterator("/proc/self/fd"), fs::directory_iterator());
}

// What the fuzz test takes for granted: run_command_line() can run again in
// the same process, into the same folder, and leaves no file open.
TEST(InProcess, RunsAgainIntoTheSameFolderAndLeavesNoFileOpen)
{
  const fs::path work = fs::absolute("fuzz_in_process");
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path scene = work / "elastic.prm";
  write_file(scene, scene_corpus.front().second);
  const std::vector<std::string> arguments{scene.string(), "--output", (work / "out").string()};
  const std::size_t              open_before = open_file_descriptors();
  for (int run = 0; run < 2; ++run)
    {
      std::ostringstream out, err;
      EXPECT_EQ(pdfe::simulator::run_command_line(arguments, MPI_COMM_WORLD, out, err), 0)
        << "run " << run << ": " << err.str();
    }
  fs::remove_all(work / "out");
  EXPECT_EQ(open_file_descriptors(), open_before);
  fs::remove_all(work);
}

TEST(Scenes, EveryRunEndsWell)
{
  fuzz(
    "scenes", default_scene_runs, [](Mutator &m) { return m.scene_case(PDFE_TEST_DATA); }, run_case);
}

// The stopped run's checkpoint and parameters, mutated: bad input in one
// line, or the uninterrupted run's bytes. The unmutated restart first.
TEST(Restarts, EveryRunEndsWell)
{
  const RestartCorpus corpus = make_restart_corpus(fs::absolute("fuzz_restart_corpus"));
  {
    const fs::path work = fs::absolute("fuzz_restart_unmutated");
    fs::remove_all(work);
    fs::create_directories(work);
    Tally tally;
    EXPECT_EQ(run_restart_case({corpus.checkpoint, corpus.parameters, {}, "stopped run"}, "restarts case -1", work,
                               corpus, tally),
              "");
    EXPECT_EQ(tally.outcomes["status 0"], 1u);
    fs::remove_all(work);
  }
  fuzz(
    "restarts", default_restart_runs, [&](Mutator &m) { return m.restart_case(corpus.checkpoint, corpus.parameters); },
    [&](const RestartCase &c, const std::string &label, const fs::path &work, Tally &tally) {
      return run_restart_case(c, label, work, corpus, tally);
    });
  fs::remove_all(fs::absolute("fuzz_restart_corpus"));
}

TEST(Meshes, EveryRunEndsWell)
{
  fuzz(
    "meshes", default_mesh_runs, [](Mutator &m) { return m.mesh_case(PDFE_TEST_DATA); }, run_case);
}
