// pdfe: peridynamic fracture on the barycentres of a quad finite-element mesh
// (Ni, Zhu, Zhao & Li, Eng. Fract. Mech. 2017), with an FE reference.
//
// Sample runs:
//   pdfe                                   the built-in scene (B1, locally refined, m = 3)
//   pdfe benchmarks/b1_plate_hole_elastic/b1_local.prm
//   pdfe scene.prm --set "Peridynamics/Horizon factor=4" --output /tmp/run4
//   pdfe --print-parameters                every entry, its default and help
//
// Exit status: 0 done, 1 numerical failure, 2 bad input, 3 stopped by SIGINT/SIGTERM.
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/simulation.h>
#include <pdfe/scene/scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <tbb/global_control.h>

#include <iostream>
#include <memory>

namespace
{
  const char *const usage =
    "usage: pdfe [SCENE.prm] [--set Section/Entry=value]... [--output DIR]\n"
    "            [--threads N] [--print-parameters] [--help]\n";

  struct Arguments
  {
    std::string              scene_file;
    std::vector<std::string> overrides;
    std::string              output_directory;
    unsigned int             threads = 0;
    bool                     print_parameters = false;
  };

  Arguments
  parse_arguments(const int argc, char **argv)
  {
    Arguments a;
    for (int k = 1; k < argc; ++k)
      {
        const std::string arg  = argv[k];
        const auto        next = [&]() -> std::string {
          if (k + 1 >= argc)
            throw pdfe::InputError("command line: " + arg + " needs a value");
          return argv[++k];
        };
        if (arg == "--set" || arg == "-s")
          a.overrides.push_back(next());
        else if (arg == "--output" || arg == "-o")
          a.output_directory = next();
        else if (arg == "--threads")
          {
            const std::string n = next();
            if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos ||
                n.size() > 4 || std::stoi(n) < 1)
              throw pdfe::InputError("command line: --threads " + n + ": must be a positive integer");
            a.threads = std::stoi(n);
          }
        else if (arg == "--print-parameters")
          a.print_parameters = true;
        else if (arg == "--help" || arg == "-h")
          {
            std::cout << usage;
            std::exit(0);
          }
        else if (!arg.empty() && arg[0] == '-')
          throw pdfe::InputError("command line: unknown option '" + arg + "' (see pdfe --help)");
        else if (!a.scene_file.empty())
          throw pdfe::InputError("command line: more than one scene file ('" + a.scene_file +
                                 "', '" + arg + "')");
        else
          a.scene_file = arg;
      }
    return a;
  }
} // namespace

int
main(int argc, char **argv)
{
  try
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
      try
        {
          // 1. the command line
          const Arguments args = parse_arguments(argc, argv);
          if (args.print_parameters)
            {
              dealii::ParameterHandler prm;
              pdfe::scene::declare_parameters(prm);
              prm.print_parameters(std::cout, dealii::ParameterHandler::PRM |
                                                dealii::ParameterHandler::KeepDeclarationOrder);
              return 0;
            }
          std::unique_ptr<tbb::global_control> thread_limit;
          if (args.threads > 0)
            {
              dealii::MultithreadInfo::set_thread_limit(args.threads);
              thread_limit = std::make_unique<tbb::global_control>(
                tbb::global_control::max_allowed_parallelism, args.threads);
            }

          // 2. the scene, checked whole before anything is computed
          const pdfe::scene::Scene scene =
            pdfe::scene::read_scene(args.scene_file, args.overrides, args.output_directory);

          // 3. build, solve, compare, write
          pdfe::coupling::Simulation simulation(scene, std::cout);
          return simulation.run();
        }
      catch (const pdfe::InputError &e)
        {
          std::cerr << "pdfe: error: " << e.what() << std::endl;
          return 2;
        }
      catch (const pdfe::NumericalFailure &e)
        {
          std::cerr << "pdfe: numerical failure: " << e.what() << std::endl;
          return 1;
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "pdfe: internal error: " << e.what() << std::endl;
      return 1;
    }
}
