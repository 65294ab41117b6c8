// pdfe_speed_vs_error: wall time and peak memory against error for B1.
//
// One fine FE solution is the reference (Q2 on the B1 mesh with the finest
// level of global refinement). Then, on a ladder of mesh densities, every
// configuration runs from scratch (mesh, model, solve) and its displacement
// is compared with the reference, rigid motion removed:
//  - PD (horizon factors, stiffness corrections, solvers): at its particles;
//  - FE (Q1, Q2 on the coarser meshes): at the barycentres of the finest mesh.
// Both errors are area-weighted discrete L2 norms relative to the reference.
//
// Sample runs:
//   pdfe_speed_vs_error --output results                 (the full ladder)
//   pdfe_speed_vs_error --levels 2,3 --reference-level 4 --output /tmp/quick
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/field_transfer.h>
#include <pdfe/coupling/hybrid.h>
#include <pdfe/base/memory.h>
#include <pdfe/base/timing.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/io/files.h>
#include <pdfe/io/tables.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/model.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <memory>
#include <malloc.h>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace pdfe;

namespace
{
  /// Resets the peak resident memory after handing freed heap memory back,
  /// so that the next run's pages are its own.
  void
  reset_peak_memory_of_run()
  {
    malloc_trim(0);
    reset_peak_memory();
  }

  /// CPU model, cores, memory and threads, from /proc.
  std::string
  machine_description()
  {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string   line, model;
    unsigned int  cores = 0;
    while (std::getline(cpuinfo, line))
      if (line.rfind("model name", 0) == 0)
        {
          ++cores;
          model = line.substr(line.find(':') + 2);
        }
    std::ifstream meminfo("/proc/meminfo");
    std::getline(meminfo, line);
    std::ostringstream s;
    s << "Machine: " << model << ", " << cores << " cores, " << std::stod(line.substr(line.find(':') + 1)) / 1024 / 1024
      << " GiB; " << dealii::MultithreadInfo::n_threads() << " threads";
    return s.str();
  }

  struct Run
  {
    std::string  method; ///< "PD adr", "PD implicit", "FE"
    std::string  configuration;
    unsigned int level = 0, n_cells = 0, iterations = 0;
    double       unknowns = 0, seconds = 0, solver_seconds = 0, peak_mib = 0, error = 0;
    bool         converged = true;
  };
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  std::string scene_file = std::string(PDFE_SOURCE_DIR) + "/benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm";
  std::vector<std::string> levels = {"2", "3", "4", "5", "6"}, horizons = {"3", "5"},
                           corrections = {"none", "energy", "tensor"}, methods = {"adr", "implicit"},
                           hybrid_radii = {"0.0075", "0.010"}, hybrid_levels = {"2", "3", "4", "5"};
  // symmetric partial volumes: ADR and the implicit solver then solve the same
  // discrete model (with the paper's, the implicit stiffness averages V_i k_ij and V_j k_ji)
  std::string reference_level = "6", output = "results", partial_volume = "symmetric";
  CLI::App    app("Wall time and peak memory against error for B1", "pdfe_speed_vs_error");
  app.add_option("--scene", scene_file, "the B1 scene file")->capture_default_str();
  app.add_option("--levels", levels, "global refinement levels of the ladder, 'a,b,...'")->delimiter(',');
  app.add_option("--reference-level", reference_level, "refinement level of the FE reference")->capture_default_str();
  app.add_option("--horizons", horizons, "PD horizon factors m, 'a,b,...'")->delimiter(',');
  app.add_option("--methods", methods, "PD solvers, 'adr,implicit'")->delimiter(',');
  app
    .add_option("--hybrid-radii", hybrid_radii, "PD disc radii of the PD/FE hybrid (m = 3, tensor, Q1) [m], 'a,b,...'")
    ->delimiter(',');
  app
    .add_option("--hybrid-levels", hybrid_levels,
                "levels of the hybrid runs, 'a,b,...' (ADR on the hybrid at level 6 takes tens of minutes)")
    ->delimiter(',');
  app.add_option("--partial-volume", partial_volume, "paper or symmetric")->capture_default_str();
  app.add_option("--output", output, "folder of the results")->capture_default_str();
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
  io::create_directory(output);
  const std::string machine = machine_description();
  std::cout << machine << "\n";
  std::ostringstream quiet; // the solvers' own log lines

  const auto scene_at = [&](const std::vector<std::string> &overrides) {
    return scene::read_scene(scene_file, overrides, output);
  };

  // 1. the reference: Q2 on the finest mesh, and its barycentres as sample points
  std::cout << "reference: Q2 at level " << reference_level << std::flush;
  const auto reference_scene = scene_at({"Mesh/Global refinements=" + reference_level, "FE reference/Refinements=0"});
  dealii::Triangulation<2> reference_mesh;
  mesh::build(reference_scene.mesh, reference_mesh);
  fe::ElasticitySolver reference(reference_mesh, reference_scene.fe_reference, reference_scene.material,
                                 reference_scene.loads);
  reference.run();
  const pd::Particles samples = pd::make_particles(reference_mesh, reference_scene.material.thickness);
  const auto          reference_at_samples =
    coupling::fe_to_particles(reference.mapping(), reference.dof_handler(), reference.solution(), samples);
  std::cout << ": " << reference.statistics().n_dofs << " DoFs, " << reference_mesh.n_active_cells() << " cells\n";

  std::vector<Run> runs;
  const auto       report = [&](const Run &r) {
    runs.push_back(r);
    std::printf("%-12s %-26s level %s  %8u cells  %8.3g s  %7.0f MiB  error %.4g  %u iterations%s\n", r.method.c_str(),
                      r.configuration.c_str(), std::to_string(r.level).c_str(), r.n_cells, r.seconds, r.peak_mib, r.error,
                      r.iterations, r.converged ? "" : "  NOT CONVERGED");
    std::fflush(stdout);
  };

  // 2. PD: every level x horizon x correction x solver, from scratch
  for (const auto &level : levels)
    for (const auto &m : horizons)
      for (const auto &correction : corrections)
        for (const auto &method : methods)
          {
            const auto s = scene_at({"Mesh/Global refinements=" + level, "Peridynamics/Horizon factor=" + m,
                                     "Peridynamics/Stiffness correction=" + correction,
                                     "Peridynamics/Partial volume=" + partial_volume, "Solver/Method=" + method});
            reset_peak_memory_of_run();
            const double             baseline = status_mib("VmRSS");
            const auto               start    = Clock::now();
            dealii::Triangulation<2> tria;
            mesh::build(s.mesh, tria);
            const pd::Model     model(tria, s.material, s.peridynamics, s.fracture, s.loads, quiet);
            const auto          solver = solvers::make_solver(model, s.solver);
            std::vector<double> u(2 * model.particles.size(), 0.);
            const auto          result =
              solver->solve(model.body_force, {model.constraints.dofs(), model.constraints.values(1.)},
                            s.loads.pure_traction(), u, nullptr);
            Run r;
            r.seconds               = seconds_since(start);
            r.peak_mib              = status_mib("VmHWM") - baseline;
            r.method                = "PD " + method;
            r.configuration         = "m=" + m + " " + correction;
            r.level                 = std::stoi(level);
            r.n_cells               = tria.n_active_cells();
            r.unknowns              = 2. * model.particles.size();
            r.iterations            = result.iterations;
            r.solver_seconds        = result.seconds;
            r.converged             = result.converged;
            const auto reference_at = coupling::fe_to_particles(reference.mapping(), reference.dof_handler(),
                                                                reference.solution(), model.particles);
            r.error                 = coupling::relative_l2_difference(model.particles, u, reference_at);
            report(r);
          }

  // 3. FE: Q1 and Q2 on the coarser meshes
  for (const std::string degree : {"1", "2"})
    for (const auto &level : levels)
      {
        if (std::stoi(level) >= std::stoi(reference_level))
          continue;
        const auto s =
          scene_at({"Mesh/Global refinements=" + level, "FE reference/Degree=" + degree, "FE reference/Refinements=0"});
        reset_peak_memory_of_run();
        const double             baseline = status_mib("VmRSS");
        const auto               start    = Clock::now();
        dealii::Triangulation<2> tria;
        mesh::build(s.mesh, tria);
        fe::ElasticitySolver solver(tria, s.fe_reference, s.material, s.loads);
        solver.run();
        Run r;
        r.seconds        = seconds_since(start);
        r.peak_mib       = status_mib("VmHWM") - baseline;
        r.method         = "FE";
        r.configuration  = "Q" + degree;
        r.level          = std::stoi(level);
        r.n_cells        = tria.n_active_cells();
        r.unknowns       = solver.statistics().n_dofs;
        r.iterations     = solver.statistics().cg_iterations;
        r.solver_seconds = r.seconds;
        const auto at_samples =
          coupling::fe_to_particles(solver.mapping(), solver.dof_handler(), solver.solution(), samples);
        r.error = coupling::relative_l2_difference(samples, at_samples, reference_at_samples);
        report(r);
      }

  // 4. the PD/FE splice hybrid (doc/theory.md §17): PD in a disc around the
  // hole, Q1 outside, m = 3, tensor; UMFPACK and ADR, from scratch
  for (const auto &level : hybrid_levels)
    for (const auto &radius : hybrid_radii)
      for (const std::string method : {"implicit", "adr"})
        {
          const auto s =
            scene_at({"Mesh/Global refinements=" + level, "Peridynamics/Horizon factor=3",
                      "Peridynamics/Stiffness correction=tensor", "Peridynamics/Partial volume=" + partial_volume,
                      "Solver/Method=" + method, "Solver/Linear solver=direct", "Coupling/Method=splice",
                      "Coupling/PD region=disc 0, 0, " + radius, "Coupling/FE degree=1"});
          reset_peak_memory_of_run();
          const double             baseline = status_mib("VmRSS");
          const auto               start    = Clock::now();
          dealii::Triangulation<2> tria;
          mesh::build(s.mesh, tria);
          pd::Model                               model(tria, s.material, s.peridynamics, s.fracture, s.loads, quiet);
          std::unique_ptr<coupling::HybridSolver> made;
          try
            {
              made = std::make_unique<coupling::HybridSolver>(tria, model, s.loads, s.material, s.solver, s.coupling);
            }
          catch (const InputError &e)
            {
              // e.g. a ring thinner than the horizon of a coarse level
              std::printf("hybrid %s, r <= %s, level %s: refused: %s\n", method.c_str(), radius.c_str(), level.c_str(),
                          e.what());
              continue;
            }
          coupling::HybridSolver &solver = *made;
          std::vector<double>     u(2 * model.particles.size(), 0.);
          const auto result = solver.solve(model.body_force, {model.constraints.dofs(), model.constraints.values(1.)},
                                           s.loads.pure_traction(), u, nullptr);
          Run        r;
          r.seconds               = seconds_since(start);
          r.peak_mib              = status_mib("VmHWM") - baseline;
          r.method                = "hybrid " + method;
          r.configuration         = "PD r<=" + radius + " Q1";
          r.level                 = std::stoi(level);
          r.n_cells               = tria.n_active_cells();
          r.unknowns              = solver.system().n_unknowns();
          r.iterations            = method == "adr" ? result.iterations : result.linear_iterations;
          r.solver_seconds        = result.seconds;
          r.converged             = result.converged;
          const auto reference_at = coupling::fe_to_particles(reference.mapping(), reference.dof_handler(),
                                                              reference.solution(), model.particles);
          r.error                 = coupling::relative_l2_difference(model.particles, u, reference_at);
          report(r);
        }

  // 5. the table, and one CSV file per curve for the Pareto plot
  const std::vector<std::string> columns = {"level",    "n_cells",        "unknowns",   "seconds",
                                            "peak_mib", "error_u_rel_l2", "iterations", "converged"};
  std::ofstream                  md(output + "/speed_vs_error.md");
  md << "# B1 speed against error\n\n"
     << machine
     << ". Wall: mesh, model and solve from scratch; solver: the solve call alone. "
        "Error: relative L2 of u against Q2 FE at level "
     << reference_level << ", rigid motion removed. PD partial volumes: " << partial_volume
     << "; solver tolerance 1e-6 (ADR: ||F|| / ||F_ext||, CG: the same relative residual).\n\n";

  // ADR against implicit on the same mesh and model
  md << "## ADR and implicit on the same model\n\n"
     << "| level | cells | configuration | ADR error | implicit error | ADR solver [s] | implicit solver [s] | "
        "solver time ratio | wall ratio |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto &a : runs)
    for (const auto &b : runs)
      if (a.method == "PD adr" && b.method == "PD implicit" && a.level == b.level && a.configuration == b.configuration)
        {
          char line[320];
          std::snprintf(line, sizeof(line), "| %u | %u | %s | %.4g | %.4g | %.3g | %.3g | %.1f | %.1f |\n", a.level,
                        a.n_cells, a.configuration.c_str(), a.error, b.error, a.solver_seconds, b.solver_seconds,
                        a.solver_seconds / b.solver_seconds, a.seconds / b.seconds);
          md << line;
        }
  md << "\n## Every run\n\n";
  md
    << "| method | configuration | level | cells | unknowns | wall [s] | solver [s] | peak memory [MiB] | error u | iterations |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<std::string, io::Table>> curves;
  for (const auto &r : runs)
    {
      char line[256];
      std::snprintf(line, sizeof(line), "| %s | %s | %u | %u | %.0f | %.3g | %.3g | %.0f | %.3g | %u%s |\n",
                    r.method.c_str(), r.configuration.c_str(), r.level, r.n_cells, r.unknowns, r.seconds,
                    r.solver_seconds, r.peak_mib, r.error, r.iterations, r.converged ? "" : " (not converged)");
      md << line;
      const std::string curve = r.method + ", " + r.configuration;
      auto it = std::find_if(curves.begin(), curves.end(), [&](const auto &c) { return c.first == curve; });
      if (it == curves.end())
        {
          curves.emplace_back(curve, io::Table{columns, {}});
          it = curves.end() - 1;
        }
      it->second.rows.push_back({double(r.level), double(r.n_cells), r.unknowns, r.seconds, r.peak_mib, r.error,
                                 double(r.iterations), r.converged ? 1. : 0.});
    }
  std::ofstream csv(output + "/speed_vs_error.csv");
  csv
    << "method,configuration,level,n_cells,unknowns,seconds,solver_seconds,peak_mib,error_u_rel_l2,iterations,converged\n";
  for (const auto &r : runs)
    csv << r.method << ',' << r.configuration << ',' << r.level << ',' << r.n_cells << ',' << r.unknowns << ','
        << r.seconds << ',' << r.solver_seconds << ',' << r.peak_mib << ',' << r.error << ',' << r.iterations << ','
        << r.converged << '\n';

  for (std::size_t k = 0; k < curves.size(); ++k)
    curves[k].second.write_csv(output + "/curve_" + std::to_string(k) + ".csv");
  // one curve per file: io::plot_csv draws from one file, so this plot has its own script
  std::ofstream gp(output + "/pareto.gp");
  gp << "set terminal pngcairo size 1100,750 enhanced font 'Sans,11'\nset output 'pareto.png'\n"
     << "set datafile separator ','\nset logscale xy\nset grid\nset key outside right\n"
     << "set xlabel 'wall time [s] (mesh, model and solve, from scratch)'\n"
     << "set ylabel 'relative L2 error of u against the fine FE reference'\n"
     << "set title 'B1 plate with a hole: speed against error'\nplot ";
  for (std::size_t k = 0; k < curves.size(); ++k)
    gp << (k ? ", \\\n     " : "") << "'curve_" << k << ".csv' skip 1 using 4:6 with linespoints title '"
       << curves[k].first << "'";
  gp << "\n";
  gp.close();
  const std::string command = "cd '" + output + "' && gnuplot pareto.gp";
  if (std::system(command.c_str()) != 0)
    std::cerr << "gnuplot failed on " << output << "/pareto.gp\n";
  return 0;
}
