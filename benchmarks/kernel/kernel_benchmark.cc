// pdfe_kernel_benchmark: speed of the PD bond kernel and of an ADR iteration.
//
// For N particles (the barycentres of a randomly distorted n x n quad mesh)
// and horizon factors m, with 1 and 2 threads: interactions per second (one
// particle-family-member force evaluation = one interaction), ns per
// interaction, bytes per bond, time per ADR iteration, family build time, peak
// memory, and the machine's ceiling for the same access pattern (a streaming
// read of the same arrays with a trivial sum instead of the force).
//
// Sample runs:
//   pdfe_kernel_benchmark                          N = 1e4, 1e5, 1e6; m = 3, 5
//   pdfe_kernel_benchmark --sizes 1e4,1e5 --horizons 3 --seconds 0.2
//   pdfe_kernel_benchmark --csv results.csv --markdown results.md
#include <pdfe/base/parallel.h>
#include <pdfe/base/memory.h>
#include <pdfe/base/timing.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/particles.h>
#include <pdfe/solvers/adr.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace pdfe;

namespace
{
  /// Calls @p sweep until @p min_seconds have passed; returns seconds per sweep.
  template <typename Sweep>
  double
  time_per_sweep(const Sweep &sweep, const double min_seconds)
  {
    sweep(); // warm up
    unsigned int n     = 0;
    const auto   start = Clock::now();
    do
      {
        sweep();
        ++n;
      }
    while (seconds_since(start) < min_seconds);
    return seconds_since(start) / n;
  }

  struct Row
  {
    double       n_particles, m, family_seconds, bonds_per_particle, bytes_per_bond, peak_mib;
    unsigned int threads;
    double       interactions_per_second, ceiling_per_second, adr_iteration_seconds;
  };
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  std::vector<double>                      sizes = {1e4, 1e5, 1e6}, horizons = {3, 5};
  double                                   min_seconds = 0.5;
  std::string                              csv_file, markdown_file;
  CLI::App app("Speed of the PD bond kernel and of an ADR iteration", "pdfe_kernel_benchmark");
  app.add_option("--sizes", sizes, "numbers of particles N, 'a,b,...'")->delimiter(',');
  app.add_option("--horizons", horizons, "horizon factors m, 'a,b,...'")->delimiter(',');
  app.add_option("--seconds", min_seconds, "least time per measurement [s]")->capture_default_str();
  app.add_option("--csv", csv_file, "write the results as CSV to this file");
  app.add_option("--markdown", markdown_file, "write the results as a Markdown table to this file");
  try
    {
      app.parse(argc, argv);
    }
  catch (const CLI::ParseError &e)
    {
      if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
        return app.exit(e); // --help
      std::cerr << app.get_name() << ": " << e.what() << "\n";
      return 2;
    }

  std::vector<Row> rows;
  for (const double size : sizes)
    {
      reset_peak_memory();
      const unsigned int       side = static_cast<unsigned int>(std::round(std::sqrt(size)));
      dealii::Triangulation<2> tria;
      dealii::GridGenerator::subdivided_hyper_rectangle(tria, {side, side}, dealii::Point<2>(0, 0),
                                                        dealii::Point<2>(1, 1));
      dealii::GridTools::distort_random(0.25, tria, true, 1);
      const pd::Particles particles = pd::make_particles(tria, 1e-3);
      tria.clear(); // only the particles are needed from here on
      const unsigned int n = particles.size();

      std::mt19937                           random(7);
      std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
      std::vector<double>                    displacement(2 * n), body_force(2 * n);
      for (unsigned int d = 0; d < 2 * n; ++d)
        {
          displacement[d] = jitter(random) / side;
          body_force[d]   = 1e6 * jitter(random);
        }

      for (const double m : horizons)
        {
          const double           delta          = m * particles.reference_spacing();
          const auto             start          = Clock::now();
          const pd::Family       family         = pd::build_family(particles, delta);
          const double           family_seconds = seconds_since(start);
          const pd::Micromodulus c("huang", 30e9, 1e-3, delta);
          const pd::Bonds        bonds   = pd::make_bonds(particles, family, c, pd::PartialVolume::paper);
          const double           entries = static_cast<double>(family.n_entries());
          // what the force kernel reads per family entry: neighbour, length, stiffness, xi
          const pd::ForceKernel kernel(particles, family, bonds);
          const double          bytes_per_bond =
            static_cast<double>(pd::ForceKernel::bytes_per_bond) * kernel.n_stored() / entries;
          std::vector<double> force(2 * n), no_load(2 * n, 0.);
          // the ceiling's arrays: what the kernel stores, the entries with stiffness
          std::vector<unsigned int> stored_neighbour;
          std::vector<double>       stored_length;
          std::vector<float>        stored_stiffness, stored_xi;
          for (unsigned int i = 0; i < n; ++i)
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              if (bonds.stiffness[b] != 0.f)
                {
                  stored_neighbour.push_back(family.neighbours[b]);
                  stored_length.push_back(pd::reference_length(particles.position, i, family.neighbours[b]));
                  stored_stiffness.push_back(bonds.stiffness[b]);
                  const auto xi = pd::reference_vector(particles.position, i, family.neighbours[b]);
                  stored_xi.insert(stored_xi.end(), xi.begin(), xi.end());
                }

          for (const unsigned int threads : {1u, 2u})
            {
              tbb::task_arena arena(threads);
              Row row{static_cast<double>(n), m, family_seconds, entries / n, bytes_per_bond, 0, threads, 0, 0, 0};
              arena.execute([&] {
                const double force_seconds =
                  time_per_sweep([&] { kernel.compute(displacement, no_load, force); }, min_seconds);
                // the machine's ceiling for this access pattern: the same
                // arrays streamed once, u_j gathered, a trivial sum
                const double ceiling_seconds = time_per_sweep(
                  [&] {
                    const auto sums =
                      parallel::sum<2>(stored_neighbour.size(), [&](const std::size_t k, std::array<double, 2> &s) {
                        const unsigned int j = stored_neighbour[k];
                        s[0] += stored_stiffness[k] * stored_xi[2 * k] * displacement[2 * j];
                        s[1] += stored_length[k] * stored_xi[2 * k + 1] * displacement[2 * j + 1];
                      });
                    force[0] = sums[0] + sums[1];
                  },
                  min_seconds);
                // ADR iterations (pure traction, rigid modes removed)
                solvers::Parameters prm;
                prm.tolerance      = 1e-300;
                prm.max_iterations = std::max(5u, static_cast<unsigned int>(2e7 / entries));
                solvers::AdrSolver  adr(particles, family, bonds, prm, c.peak());
                std::vector<double> u(2 * n, 0.);
                const auto          result  = adr.solve(body_force, {}, true, u, nullptr);
                row.interactions_per_second = entries / force_seconds;
                row.ceiling_per_second      = entries / ceiling_seconds;
                row.adr_iteration_seconds   = result.seconds / (result.iterations + 1);
              });
              row.peak_mib = status_mib("VmHWM");
              rows.push_back(row);
              std::printf("N = %8.0f  m = %.0f  threads = %u  family %.3f s  %.1f bonds/particle  "
                          "%.3g interactions/s (%.2f ns)  ceiling %.3g/s  ADR iteration %.3g s  peak %.0f MiB\n",
                          row.n_particles, m, threads, family_seconds, row.bonds_per_particle,
                          row.interactions_per_second, 1e9 / row.interactions_per_second, row.ceiling_per_second,
                          row.adr_iteration_seconds, row.peak_mib);
              std::fflush(stdout);
            }
        }
    }

  if (!csv_file.empty())
    {
      std::ofstream out(csv_file);
      out << "n_particles,m,threads,family_seconds,bonds_per_particle,bytes_per_bond,"
             "interactions_per_second,ns_per_interaction,ceiling_interactions_per_second,"
             "fraction_of_ceiling,adr_iteration_seconds,peak_mib\n";
      for (const auto &r : rows)
        out << r.n_particles << ',' << r.m << ',' << r.threads << ',' << r.family_seconds << ',' << r.bonds_per_particle
            << ',' << r.bytes_per_bond << ',' << r.interactions_per_second << ',' << 1e9 / r.interactions_per_second
            << ',' << r.ceiling_per_second << ',' << r.interactions_per_second / r.ceiling_per_second << ','
            << r.adr_iteration_seconds << ',' << r.peak_mib << '\n';
    }
  if (!markdown_file.empty())
    {
      std::ofstream out(markdown_file);
      out << "| N | m | threads | family build [s] | bonds/particle | bytes/bond (kernel) | "
             "10^6 interactions/s | ns/interaction | ceiling 10^6/s | of ceiling | "
             "ADR iteration [ms] | 2 threads / 1 | peak memory [MiB] |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (std::size_t k = 0; k < rows.size(); ++k)
        {
          const auto &r           = rows[k];
          char        speedup[32] = "";
          if (r.threads == 2 && k > 0)
            std::snprintf(speedup, sizeof(speedup), "%.2f",
                          r.interactions_per_second / rows[k - 1].interactions_per_second);
          char line[512];
          std::snprintf(line, sizeof(line),
                        "| %.0f | %.0f | %u | %.3f | %.1f | %.0f | %.0f | %.2f | %.0f | %.0f %% | %.2f | %s | %.0f |\n",
                        r.n_particles, r.m, r.threads, r.family_seconds, r.bonds_per_particle, r.bytes_per_bond,
                        r.interactions_per_second / 1e6, 1e9 / r.interactions_per_second, r.ceiling_per_second / 1e6,
                        100 * r.interactions_per_second / r.ceiling_per_second, 1e3 * r.adr_iteration_seconds, speedup,
                        r.peak_mib);
          out << line;
        }
    }
}
