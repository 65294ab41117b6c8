#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/command_line.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <memory>
#include <optional>

namespace pdfe::simulator
{
  namespace
  {
    struct Arguments
    {
      std::string              scene_file;
      std::vector<std::string> overrides;
      std::string              output_directory;
      std::string              restart;
      unsigned int             threads          = 0;
      unsigned int             stop_after       = 0;
      bool                     print_parameters = false;
    };

    constexpr const char *footer =
      "Exit status: 0 done (a fracture test whose specimen failed included), 1 numerical failure or internal "
      "error, 2 bad input (one line on stderr naming the value and where it came from; nothing written), "
      "3 stopped by SIGINT/SIGTERM (with complete outputs, and a checkpoint when Output/Checkpoint every > 0).\n\n"
      "The output folder: a new run removes only the files a pdfe run wrote there (listed in its .pdfe-manifest); "
      "a file of yours where pdfe would write (summary.json, checkpoint.h5, ...) is refused (exit 2).\n\n"
      "Examples:\n"
      "  pdfe                                   run the built-in scene (B2, locally refined, m = 3)\n"
      "  pdfe scene.prm --set \"Peridynamics/Horizon factor=4\" --output /tmp/run4\n"
      "  pdfe --restart /tmp/run4               continue a stopped run from its checkpoint\n"
      "  pdfe --restart /tmp/run4 --output /tmp/run4b --stop-after 12   continue it into a new folder, to step 12\n"
      "  mpirun -np 2 pdfe scene.prm            on 2 ranks: ADR's results bit for bit, the FE reference and implicit CG\n"
      "                                         to their tolerance (a SIGTERM goes to the ranks)\n"
      "  pdfe scene.prm --print-parameters      the scene's effective values, every entry";

    /// The command line; nullopt after --help or --version (printed to @p out), InputError on a bad one.
    std::optional<Arguments>
    parse_arguments(const std::vector<std::string> &arguments, std::ostream &out)
    {
      Arguments a;
      CLI::App  app("pdfe: peridynamic fracture on finite-element meshes, with an FE reference.", "pdfe");
      app.add_option("scene", a.scene_file, "the scene file (a deal.II parameter file); none: the built-in B2 scene");
      app.add_option("-s,--set", a.overrides, "override an entry: \"Section/Entry=value\" (repeatable)");
      app.add_option("-o,--output", a.output_directory, "the output folder (default: named after the scene)")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
      app.add_option("--threads", a.threads, "worker threads (default: all cores)")->check(CLI::Range(1u, 4096u));
      std::string may_change;
      for (const std::string e : entries_a_restart_may_change)
        may_change += e + (e == "Output/Directory" ? " (with --output: the run goes on in a new folder, with copies "
                                                     "of what FOLDER has so far; FOLDER stays as it is), " :
                                                     ", ");
      app
        .add_option("--restart", a.restart,
                    "continue the run in FOLDER from its checkpoint.h5, to the bytes of one uninterrupted run. The "
                    "scene is FOLDER/parameters.prm; of its entries a restart may change only " +
                      may_change +
                      "and the options --threads and --stop-after (and the MPI ranks): any other changed entry "
                      "(--set, an edited parameters.prm) is refused")
        ->excludes("scene");
      app
        .add_option("--stop-after", a.stop_after,
                    "stop after load step N of the load protocol as SIGTERM would (with a checkpoint when "
                    "Output/Checkpoint every > 0); with --restart N counts the same steps and must be past the "
                    "checkpoint's step; N at or past the last step: the run ends as usual")
        ->check(CLI::PositiveNumber);
      app.add_flag("--print-parameters", a.print_parameters,
                   "print every entry with its default and help; with a scene, its effective values");
      app.set_version_flag("--version",
                           std::string("pdfe ") + PDFE_VERSION + " (deal.II " + DEAL_II_PACKAGE_VERSION + ")");
      app.footer(footer);
      try
        {
          // CLI11 takes the arguments in reverse order
          std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());
          app.parse(reversed);
        }
      catch (const CLI::CallForHelp &)
        {
          out << app.help();
          return std::nullopt;
        }
      catch (const CLI::CallForVersion &e)
        {
          out << e.what() << std::endl;
          return std::nullopt;
        }
      catch (const CLI::ExtrasError &)
        {
          const auto extra = app.remaining().front();
          throw InputError(!extra.empty() && extra[0] == '-' ?
                             "command line: unknown option '" + extra + "' (see pdfe --help)" :
                             "command line: more than one scene file ('" + a.scene_file + "', '" + extra + "')");
        }
      catch (const CLI::ParseError &e)
        {
          throw InputError("command line: " + std::string(e.what()) + " (see pdfe --help)");
        }
      return a;
    }

    int
    run(const Arguments &args, const MPI_Comm communicator, std::ostream &out, std::ostream &err)
    {
      if (args.print_parameters && !args.scene_file.empty())
        {
          out << scene::read_scene(args.scene_file, args.overrides, args.output_directory).effective_parameters;
          return 0;
        }
      if (args.print_parameters)
        {
          dealii::ParameterHandler prm;
          scene::declare_parameters(prm);
          prm.print_parameters(out, dealii::ParameterHandler::PRM | dealii::ParameterHandler::KeepDeclarationOrder);
          return 0;
        }
      std::unique_ptr<tbb::global_control> thread_limit;
      if (args.threads > 0)
        {
          dealii::MultithreadInfo::set_thread_limit(args.threads);
          thread_limit =
            std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
        }

      // the scene, checked whole before anything is computed; a restart reads
      // the effective parameters its run left, and goes on in its folder or in --output
      const scene::Scene scene =
        args.restart.empty() ? scene::read_scene(args.scene_file, args.overrides, args.output_directory) :
                               scene::read_scene(args.restart + "/parameters.prm", args.overrides,
                                                 args.output_directory.empty() ? args.restart : args.output_directory);

      // build, solve, compare, write; under mpirun every rank runs the scene
      // step for step (doc/theory.md §18.6), and a stop request anywhere stops all
      const struct SharedStops
      {
        explicit SharedStops(const MPI_Comm c)
        {
          share_stop_requests(c);
        }
        ~SharedStops()
        {
          share_stop_requests(MPI_COMM_NULL);
        }
      } shared_stops(communicator);
      Simulator simulator(scene, communicator, out, err, args.restart, args.stop_after);
      return simulator.run();
    }
  } // namespace

  int
  run_command_line(const std::vector<std::string> &arguments, const MPI_Comm communicator, std::ostream &out,
                   std::ostream &err)
  {
    // under mpirun, rank 0 prints (every rank reads, checks and runs the same)
    const bool    root = dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
    std::ostream  silent(nullptr);
    std::ostream &log = root ? out : silent, &errors = root ? err : silent;
    try
      {
        const auto args = parse_arguments(arguments, log);
        return args ? run(*args, communicator, log, errors) : 0;
      }
    catch (const InputError &e)
      {
        errors << "pdfe: error: " << one_line(e.what()) << std::endl;
        return 2;
      }
    catch (const std::exception &e)
      {
        err << "pdfe: internal error: " << one_line(e.what()) << std::endl;
        return 1;
      }
  }
} // namespace pdfe::simulator
