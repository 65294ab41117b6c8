// pdfe_adr_ranks: the distributed ADR (doc/theory.md §18) on a scene's mesh,
// for the rank and thread comparisons of benchmarks/parallel/README.md.
//
// Every rank builds the scene's mesh and particles, takes its 256-aligned
// range of them, finds its ghosts, builds its bonds (with the scene's
// correction) and runs a fixed number of ADR iterations at load factor 1.
// Rank 0 prints the set-up and iteration times (the slowest rank's), the
// ghosts and halo traffic per iteration, each rank's peak memory, and the
// bits of the exact sum of the displacements: equal bits across runs mean
// bitwise equal fields.
//
//   mpirun -np 2 pdfe_adr_ranks b1_locally_refined.prm --iterations 2000
//   pdfe_adr_ranks b1_locally_refined.prm --threads 2 --iterations 2000
#include <pdfe/base/exact_sum.h>
#include <pdfe/base/memory.h>
#include <pdfe/base/parallel.h>
#include <pdfe/base/timing.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/loading.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/adr.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <tbb/global_control.h>

#include <CLI/CLI.hpp>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

using namespace pdfe;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           world = MPI_COMM_WORLD;
  const unsigned int                       rank  = dealii::Utilities::MPI::this_mpi_process(world);
  const unsigned int                       np    = dealii::Utilities::MPI::n_mpi_processes(world);

  CLI::App                 app("pdfe_adr_ranks: the distributed ADR on a scene's mesh");
  std::string              scene_file, csv;
  std::vector<std::string> overrides;
  unsigned int             iterations = 1000, threads = 1;
  app.add_option("scene", scene_file, "scene file (its mesh, material, horizon, correction and tractions)")->required();
  app.add_option("--set", overrides, "Section/Entry=value, as for pdfe");
  app.add_option("--iterations", iterations, "ADR iterations to time");
  app.add_option("--threads", threads, "threads per rank");
  app.add_option("--csv", csv, "append a row to this CSV file");
  CLI11_PARSE(app, argc, argv);
  dealii::MultithreadInfo::set_thread_limit(threads);
  tbb::global_control thread_limit(tbb::global_control::max_allowed_parallelism, threads);

  try
    {
      const auto start = Clock::now();
      // an existing folder as output: nothing is written, and no rank creates a test folder
      const scene::Scene s = scene::read_scene(scene_file, overrides, std::filesystem::temp_directory_path().string());
      dealii::Triangulation<2> tria;
      mesh::build(s.mesh, tria);
      const pd::Particles    all   = pd::make_particles(tria, s.material.thickness);
      const double           delta = s.peridynamics.horizon_for(all.reference_spacing());
      const pd::Micromodulus c(s.peridynamics.micromodulus, s.material.youngs_modulus, s.material.thickness, delta);
      const auto             ranges = pd::Ranges::aligned(all.size(), np, parallel::reduction_block);
      const std::uint64_t    first = ranges.first[rank], last = ranges.first[rank + 1];
      const pd::Particles    owned        = pd::particle_range(all, first, last);
      const double           mesh_seconds = seconds_since(start);

      const auto               set_up = Clock::now();
      const pd::LocalParticles local  = pd::distribute(owned, first, delta, world);
      const pd::Halo           halo(local, world);
      pd::Bonds                bonds = pd::make_bonds(local.particles, local.family, c, s.peridynamics.partial_volume);
      pd::apply_stiffness_correction(s.peridynamics.correction, local.particles, local.family,
                                     s.material.youngs_modulus, bonds, &halo);
      const std::vector<double>         force_all = pd::traction_body_force(tria, all, s.loads.tractions);
      const std::vector<double>         force(force_all.begin() + 2 * first, force_all.begin() + 2 * last);
      const pd::DisplacementConstraints constraints(tria, all, s.loads.displacements, s.loads.layer_depth);
      solvers::FixedDofs                fixed;
      const std::vector<double>         held = constraints.values(1);
      for (std::size_t k = 0; k < constraints.dofs().size(); ++k)
        if (const unsigned int d = constraints.dofs()[k]; d / 2 >= first && d / 2 < last)
          {
            fixed.dofs.push_back(d - 2 * first);
            fixed.values.push_back(held[k]);
          }
      solvers::Parameters parameters = s.solver;
      parameters.tolerance           = 0; // exactly `iterations` iterations
      parameters.max_iterations      = iterations;
      solvers::AdrSolver adr(local, bonds, parameters, c.peak(), halo);
      const double       set_up_seconds = dealii::Utilities::MPI::max(seconds_since(set_up), world);

      std::vector<double> u(2 * (local.n_owned + local.n_ghosts()), 0.);
      MPI_Barrier(world);
      const auto solve = Clock::now();
      adr.solve(force, fixed, s.loads.pure_traction(), u, nullptr);
      const double solve_seconds = dealii::Utilities::MPI::max(seconds_since(solve), world);

      // the fields' fingerprint: the exact sum of every owned displacement
      ExactSum checksum;
      for (std::size_t d = 0; d < 2 * local.n_owned; ++d)
        checksum.add(u[d] * (1 + 1e-3 * static_cast<double>((first * 2 + d) % 7))); // weights: not just the mean
      ExactSum::all_reduce(&checksum, 1, world);
      const double  value = checksum.value();
      std::uint64_t bits;
      std::memcpy(&bits, &value, sizeof bits);

      const unsigned int  ghosts = local.n_ghosts(), sources = halo.n_source_ranks();
      const auto          ghost_total = dealii::Utilities::MPI::sum<std::uint64_t>(ghosts, world);
      const auto          ghost_max   = dealii::Utilities::MPI::max(ghosts, world);
      const auto          messages    = dealii::Utilities::MPI::sum(sources, world);
      const double        peak_mib    = status_mib("VmHWM");
      std::vector<double> peaks(np);
      MPI_Gather(&peak_mib, 1, MPI_DOUBLE, peaks.data(), 1, MPI_DOUBLE, 0, world);
      if (rank == 0)
        {
          std::printf("ranks %u x threads %u: %u particles, %" PRIu64 " ghosts (largest rank %u), %u messages of "
                      "the halo per iteration, %.0f halo bytes per iteration\n",
                      np, threads, all.size(), ghost_total, ghost_max, messages, 16. * ghost_total);
          std::printf("mesh and particles %.3f s (every rank), set-up %.3f s, %u ADR iterations %.3f s: %.3f ms per "
                      "iteration\n",
                      mesh_seconds, set_up_seconds, iterations, solve_seconds, 1e3 * solve_seconds / iterations);
          std::printf("peak memory per rank [MiB]:");
          for (const double p : peaks)
            std::printf(" %.0f", p);
          std::printf("\nfingerprint of u: %016" PRIx64 " (%.17g)\n", bits, value);
          if (!csv.empty())
            {
              std::ofstream out(csv, std::ios::app);
              out << np << ',' << threads << ',' << all.size() << ',' << iterations << ',' << ghost_total << ','
                  << messages << ',' << set_up_seconds << ',' << solve_seconds << ','
                  << 1e3 * solve_seconds / iterations << ',' << *std::max_element(peaks.begin(), peaks.end()) << ','
                  << std::hex << bits << std::dec << '\n';
            }
        }
    }
  catch (const std::exception &e)
    {
      std::fprintf(stderr, "pdfe_adr_ranks: error: %s\n", e.what());
      MPI_Abort(world, 2);
    }
  return 0;
}
