#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/simulation.h>
#include <pdfe/io/files.h>
#include <pdfe/io/tables.h>
#include <pdfe/mesh/mesh.h>

#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace pdfe::coupling
{
  namespace
  {
  } // namespace

  Simulation::Simulation(const scene::Scene &scene_, std::ostream &log_)
    : scene(scene_)
    , log(log_)
    , start(std::chrono::steady_clock::now())
    , timer(log_, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
  {}

  int
  Simulation::run()
  {
    log << "pdfe: scene '" << scene.name << "'"
        << (scene.file.empty() ? " (built-in)" : " from " + scene.file) << "\n";
    // everything that can reject the input comes before the first write
    make_mesh();
    if (scene.peridynamics.enabled)
      setup_peridynamics();
    if (scene.fe_reference.enabled)
      solve_fe_reference();

    bool converged = true;
    if (scene.peridynamics.enabled)
      {
        try
          {
            solve_peridynamics();
            converged = solve_result.converged;
            if (!converged && failure.empty() && stop_signal.empty())
              failure = solver_name + " did not converge within " +
                        std::to_string(solve_result.iterations) + " iterations";
          }
        catch (const NumericalFailure &e)
          {
            converged = false;
            failure   = e.what();
          }
      }
    io::create_directory(scene.output.directory);
    if (failure.empty() || solve_result.iterations > 0)
      {
        if (converged)
          compare_fields();
        output_results();
        if (!history.empty())
          write_protocol_outputs();
      }
    write_summary(converged);
    timer.print_summary();
    if (!failure.empty())
      log << "pdfe: numerical failure: " << failure << "\n";
    log << "pdfe: results in " << scene.output.directory << "\n";
    const std::string damage_map = scene.output.directory + "/damage_map_final.png";
    if (scene.fracture.enabled && std::filesystem::exists(damage_map))
      log << "pdfe: damage map " << damage_map << "\n";
    if (!stop_signal.empty())
      return 3;
    return converged ? 0 : 1;
  }

  void
  Simulation::make_mesh()
  {
    dealii::TimerOutput::Scope t(timer, "mesh");
    mesh::build(scene.mesh, tria);
    double smallest = std::numeric_limits<double>::max(), largest = 0;
    for (const auto &cell : tria.active_cell_iterators())
      {
        smallest = std::min(smallest, cell->measure());
        largest  = std::max(largest, cell->measure());
      }
    log << "  mesh: " << tria.n_active_cells() << " cells, areas " << smallest << " .. "
        << largest << " m^2 (ratio 1:" << std::setprecision(3) << largest / smallest
        << std::setprecision(6) << ")" << (tria.has_hanging_nodes() ? ", hanging nodes" : "")
        << "\n";
    summary.set("scene", scene.name);
    summary.set("n_cells", tria.n_active_cells());
  }

  void
  Simulation::setup_peridynamics()
  {
    dealii::TimerOutput::Scope t(timer, "PD set-up");
    model = std::make_unique<pd::Model>(tria, scene.material, scene.peridynamics, scene.fracture,
                                        scene.loads, log);
    const auto  &prm  = scene.peridynamics;
    const double dx_r = model->particles.reference_spacing();
    summary.set("n_particles", model->particles.size());
    summary.set("n_bonds", static_cast<unsigned long>(model->family.n_entries() / 2));
    summary.set("horizon", model->family.horizon);
    summary.set("horizon_factor", model->family.horizon / dx_r);
    summary.set("reference_spacing", dx_r);
    summary.set("micromodulus", prm.micromodulus);
    summary.set("stiffness_correction", prm.correction);
    summary.set("partial_volume", enum_name(prm.partial_volume));
  }

  void
  Simulation::solve_fe_reference()
  {
    dealii::TimerOutput::Scope t(timer, "FE reference");
    fe_solver = std::make_unique<fe::ElasticitySolver>(tria, scene.fe_reference,
                                                       scene.material, scene.loads);
    fe_solver->run();
    const auto &s = fe_solver->statistics();
    log << "  FE reference: Q" << scene.fe_reference.degree << ", "
        << fe_solver->triangulation().n_active_cells() << " cells, " << s.n_dofs << " DOFs, "
        << s.cg_iterations << " CG iterations, " << s.setup_seconds + s.assemble_seconds + s.solve_seconds
        << " s\n";
    summary.set("fe_dofs", s.n_dofs);
    summary.set("fe_degree", scene.fe_reference.degree);
    summary.set("fe_cg_iterations", s.cg_iterations);
    summary.set("fe_seconds", s.setup_seconds + s.assemble_seconds + s.solve_seconds);
  }

  void
  Simulation::solve_peridynamics()
  {
    if (scene.fracture.enabled || scene.loading.protocol != solvers::Protocol::once)
      {
        run_protocol();
        return;
      }
    dealii::TimerOutput::Scope t(timer, "PD solve");
    const solvers::FixedDofs   fixed{model->constraints.dofs(), model->constraints.values(1.)};
    displacement.assign(2 * model->particles.size(), 0.);
    const auto solver = solvers::make_solver(*model, scene.solver);
    solver_name       = solver->name();
    solve_result =
      solver->solve(model->body_force, fixed, scene.loads.pure_traction(), displacement, &log);
    const auto &r = solve_result;
    log << "  " << solver_name << ": " << (r.converged ? "converged" : "NOT converged") << " after "
        << r.iterations << " iterations, residual " << r.residual << ", " << r.seconds << " s (set-up "
        << r.setup_seconds << " s, solve " << r.solve_seconds << " s)";
    if (r.bond_evaluations > 0 && r.solve_seconds > 0)
      log << ", " << r.bond_evaluations / r.solve_seconds / 1e6 << " million bond evaluations/s";
    log << "\n";
  }

  void
  Simulation::compare_fields()
  {
    dealii::TimerOutput::Scope t(timer, "field transfer");
    if (scene.peridynamics.enabled)
      {
        vector_averaging      = std::make_unique<NodeAveraging>(tria, 2);
        scalar_averaging      = std::make_unique<NodeAveraging>(tria, 1);
        pd_nodal_displacement = vector_averaging->average(displacement, model->particles);
        pd_nodal_damage       = scalar_averaging->average(pd::damage(model->family, model->bonds), model->particles);
      }
    if (scene.peridynamics.enabled && scene.fe_reference.enabled)
      {
        fe_at_particles = fe_to_particles(fe_solver->mapping(), fe_solver->dof_handler(),
                                          fe_solver->solution(), model->particles);
        // the PD solution of a pure-traction problem has no rigid motion;
        // give the FE field the same gauge
        if (scene.loads.pure_traction())
          {
            fe_rigid_motion = pd::rigid_motion(model->particles, fe_at_particles);
            pd::remove_rigid_motion(model->particles, fe_at_particles);
          }
        const double error = relative_l2_difference(model->particles, displacement, fe_at_particles);
        log << "  PD vs FE: relative L2 error of u (rigid motion removed) " << error << "\n";
        summary.set("error_u_rel_l2", error);
      }

    const auto &post = scene.postprocessing;
    if (post.stress_points.empty())
      return;
    std::vector<double> fe_ratio, pd_ratio;
    for (const auto &p : post.stress_points)
      {
        if (scene.fe_reference.enabled)
          fe_ratio.push_back(fe::stress_at_point(fe_solver->mapping(), fe_solver->dof_handler(),
                                                 fe_solver->solution(), scene.material, p)[1][1] /
                             post.nominal_stress);
        if (scene.peridynamics.enabled)
          pd_ratio.push_back(fe::stress_at_point(vector_averaging->mapping(),
                                                 vector_averaging->dof_handler(),
                                                 pd_nodal_displacement, scene.material, p)[1][1] /
                             post.nominal_stress);
      }
    const auto mean = [](const std::vector<double> &v) {
      double s = 0;
      for (const double x : v)
        s += x;
      return s / v.size();
    };
    if (!fe_ratio.empty())
      {
        summary.set("stress_concentration_fe", mean(fe_ratio));
        summary.set("stress_concentration_fe_points", fe_ratio);
        log << "  stress concentration sigma_yy/sigma: FE " << mean(fe_ratio);
      }
    if (!pd_ratio.empty())
      {
        summary.set("stress_concentration_pd", mean(pd_ratio));
        summary.set("stress_concentration_pd_points", pd_ratio);
        log << (fe_ratio.empty() ? "  stress concentration sigma_yy/sigma:" : ",") << " PD "
            << mean(pd_ratio);
      }
    log << "\n";
  }

  void
  Simulation::write_summary(const bool converged)
  {
    if (scene.peridynamics.enabled)
      {
        const auto &r = solve_result;
        summary.set("solver", solver_name.empty() ? solvers::name(scene.solver.method) : solver_name);
        summary.set("iterations", r.iterations);
        summary.set("linear_iterations", r.linear_iterations);
        summary.set("residual", r.residual);
        summary.set("solver_setup_seconds", r.setup_seconds);
        summary.set("solver_solve_seconds", r.solve_seconds);
        // a rate of the force kernel: only a solver that evaluates it (ADR) has one
        if (r.bond_evaluations > 0 && r.solve_seconds > 0)
          summary.set("bond_evaluations_per_second", r.bond_evaluations / r.solve_seconds);
      }
    if (!history.empty())
      {
        const State &last = history.back();
        double       peak = 0;
        for (const auto &h : history)
          if (h.equilibrium)
            peak = std::max(peak, h.stress);
        summary.set("load_protocol", scene.loading.protocol == solvers::Protocol::steps ? "steps" :
                                     scene.loading.protocol == solvers::Protocol::ramp  ? "ramp" :
                                                                                          "once");
        summary.set("load_steps", static_cast<unsigned int>(history.size()));
        summary.set("final_load_factor", last.load_factor);
        double carried = 0;  // the largest load factor in equilibrium
        for (const auto &h : history)
          if (h.equilibrium)
            carried = std::max(carried, h.load_factor);
        summary.set("largest_equilibrium_load_factor", carried);
        summary.set("broken_bonds", static_cast<unsigned long>(broken_bonds));
        summary.set("precut_bonds", static_cast<unsigned long>(model->n_precut));
        summary.set("max_damage", last.max_damage);
        summary.set("dissipated_energy", dissipated_energy);
        summary.set("fracture_work", fracture_work);
        summary.set("peak_stress", peak);
        summary.set("critical_stretch", model->critical_stretch);
        summary.set("pieces", last.pieces);
        summary.set("crack_tip_x", last.tip_x);
        summary.set("crack_tip_y", last.tip_y);
        summary.set("crack_x_min", last.crack_x_min);
        summary.set("crack_x_max", last.crack_x_max);
        if (scene.postprocessing.has_expected_crack_line)
          summary.set("crack_deviation", last.crack_deviation);
        summary.set("stress_strain_csv", "load_steps.csv");
        summary.set("specimen_failed", specimen_failed);
        if (specimen_failed)
          summary.set("specimen_failure", specimen_failure);
      }
    if (!stop_signal.empty())
      summary.set("stopped_by", stop_signal);
    summary.set("converged", converged);
    if (!failure.empty())
      summary.set("failure", failure);
    summary.set("threads", dealii::MultithreadInfo::n_threads());
    summary.set("wall_seconds",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    io::write_atomically(scene.output.directory + "/summary.json",
                         [&](std::ostream &out) { out << summary.str(); });
  }
} // namespace pdfe::coupling
