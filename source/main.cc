// pdfe: peridynamic fracture on the barycentres of a quad finite-element mesh
// (Ni, Zhu, Zhao & Li, Eng. Fract. Mech. 2017), with an FE reference.
//
// Sample runs:
//   pdfe                                   the built-in scene (B2, locally refined, m = 3)
//   pdfe benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm
//   pdfe scene.prm --set "Peridynamics/Horizon factor=4" --output /tmp/run4
//   pdfe --restart /tmp/run4               continue a run from its checkpoint
//   pdfe --print-parameters                every entry, its default and help
//
// Exit status: 0 done, 1 numerical failure, 2 bad input, 3 stopped by SIGINT/SIGTERM.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/scene/scene.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <csignal>
#include <iostream>
#include <pthread.h>
#include <memory>

namespace
{
  /// SIGINT and SIGTERM ask to stop from the program's first line (and again after MPI_Init below)
  const pdfe::StopSignalGuard early_stop_guard;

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

  /// The command line; InputError with one line on a bad one (exit 0 after --help).
  Arguments
  parse_arguments(const int argc, char **argv)
  {
    Arguments a;
    CLI::App  app("pdfe: peridynamic fracture on finite-element meshes, with an FE reference.", "pdfe");
    app.add_option("scene", a.scene_file, "the scene file (a deal.II parameter file); none: the built-in B2 scene");
    app.add_option("-s,--set", a.overrides, "override an entry: \"Section/Entry=value\" (repeatable)");
    app.add_option("-o,--output", a.output_directory, "the output folder (default: named after the scene)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.add_option("--threads", a.threads, "worker threads (default: all cores)")->check(CLI::Range(1u, 4096u));
    app.add_option("--restart", a.restart, "continue the run in FOLDER from its checkpoint.h5")
      ->excludes("scene");
    app.add_option("--stop-after", a.stop_after,
                   "stop after N load steps as SIGTERM would (with a checkpoint when Output/Checkpoint every > 0)")
      ->check(CLI::PositiveNumber);
    app.add_flag("--print-parameters", a.print_parameters,
                 "print every entry with its default and help; with a scene, its effective values");
    app.set_version_flag("--version", std::string("pdfe ") + PDFE_VERSION + " (deal.II " + DEAL_II_PACKAGE_VERSION + ")");
    app.footer("Exit status: 0 done (a fracture test whose specimen failed included), 1 numerical failure, "
               "2 bad input, 3 stopped by SIGINT/SIGTERM.");
    try
      {
        app.parse(argc, argv);
      }
    catch (const CLI::CallForHelp &)
      {
        std::cout << app.help();
        std::exit(0);
      }
    catch (const CLI::CallForVersion &e)
      {
        std::cout << e.what() << std::endl;
        std::exit(0);
      }
    catch (const CLI::ExtrasError &)
      {
        const auto extra = app.remaining().front();
        throw pdfe::InputError(!extra.empty() && extra[0] == '-' ?
                                 "command line: unknown option '" + extra + "' (see pdfe --help)" :
                                 "command line: more than one scene file ('" + a.scene_file + "', '" + extra + "')");
      }
    catch (const CLI::ParseError &e)
      {
        throw pdfe::InputError("command line: " + std::string(e.what()) + " (see pdfe --help)");
      }
    return a;
  }
} // namespace

int
main(int argc, char **argv)
{
  try
    {
      // MPI_Init sets handlers of its own: SIGINT and SIGTERM wait (blocked)
      // until ours are back, then ask to stop
      sigset_t stop_signals;
      sigemptyset(&stop_signals);
      sigaddset(&stop_signals, SIGINT);
      sigaddset(&stop_signals, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const pdfe::StopSignalGuard              stop_guard;
      pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
      const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      try
        {
          // 1. the command line, and one process until the distributed version
          const Arguments args = parse_arguments(argc, argv);
          if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
            throw pdfe::InputError("mpirun -np " +
                                   std::to_string(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) +
                                   ": this pdfe runs on one MPI process; start it without mpirun "
                                   "(threads: --threads N)");
          if (args.print_parameters && !args.scene_file.empty())
            {
              std::cout << pdfe::scene::read_scene(args.scene_file, args.overrides, args.output_directory)
                             .effective_parameters;
              return 0;
            }
          if (args.print_parameters)
            {
              dealii::ParameterHandler prm;
              pdfe::scene::declare_parameters(prm);
              prm.print_parameters(std::cout,
                                   dealii::ParameterHandler::PRM | dealii::ParameterHandler::KeepDeclarationOrder);
              return 0;
            }
          std::unique_ptr<tbb::global_control> thread_limit;
          if (args.threads > 0)
            {
              dealii::MultithreadInfo::set_thread_limit(args.threads);
              thread_limit =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
            }

          // 2. the scene, checked whole before anything is computed; a restart
          //    reads the effective parameters its run left
          const pdfe::scene::Scene scene =
            args.restart.empty() ?
              pdfe::scene::read_scene(args.scene_file, args.overrides, args.output_directory) :
              pdfe::scene::read_scene(args.restart + "/parameters.prm", args.overrides, args.restart);

          // 3. build, solve, compare, write
          pdfe::simulator::Simulator simulator(scene, MPI_COMM_WORLD, std::cout, args.restart, args.stop_after);
          return simulator.run();
        }
      catch (const pdfe::InputError &e)
        {
          if (root)
            std::cerr << "pdfe: error: " << e.what() << std::endl;
          return 2;
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "pdfe: internal error: " << e.what() << std::endl;
      return 1;
    }
}
