#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/simulation.h>
#include <pdfe/io/files.h>
#include <pdfe/io/tables.h>
#include <pdfe/mesh/mesh.h>

#include <deal.II/grid/grid_tools.h>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace pdfe::coupling
{
  namespace
  {
    /// The smallest horizon factor m at which every particle has a neighbour
    /// inside its horizon (nearest particle among the cells sharing a vertex).
    double
    horizon_factor_for_bonds(const dealii::Triangulation<2> &tria, const pd::Particles &particles)
    {
      const auto vertex_cells = dealii::GridTools::vertex_to_cell_map(tria);
      double     largest_gap  = 0;
      for (const auto &cell : tria.active_cell_iterators())
        {
          const unsigned int i       = particles.particle_of_cell[cell->active_cell_index()];
          double             nearest = std::numeric_limits<double>::max();
          for (const auto v : cell->vertex_indices())
            for (const auto &other : vertex_cells[cell->vertex_index(v)])
              if (other != cell)
                {
                  const unsigned int j = particles.particle_of_cell[other->active_cell_index()];
                  nearest = std::min(nearest, std::hypot(particles.position[2 * j] - particles.position[2 * i],
                                                         particles.position[2 * j + 1] - particles.position[2 * i + 1]));
                }
          largest_gap = std::max(largest_gap, nearest);
        }
      return largest_gap / particles.reference_spacing();
    }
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
            converged = adr.converged;
            if (!converged)
              failure = "ADR did not converge within " +
                        std::to_string(scene.solver.max_iterations) + " iterations";
          }
        catch (const NumericalFailure &e)
          {
            converged = false;
            failure   = e.what();
          }
      }
    io::create_directory(scene.output.directory);
    if (failure.empty() || adr.iterations > 0)
      {
        if (converged)
          compare_fields();
        output_results();
      }
    write_summary(converged);
    timer.print_summary();
    if (!failure.empty())
      log << "pdfe: numerical failure: " << failure << "\n";
    log << "pdfe: results in " << scene.output.directory << "\n";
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
    const auto                &prm = scene.peridynamics;
    particles                      = pd::make_particles(tria, scene.material.thickness);
    const double dx_r              = particles.reference_spacing();
    const double delta             = prm.horizon_for(dx_r);
    family                         = pd::build_family(particles, delta);
    const pd::Micromodulus micromodulus(prm.micromodulus, scene.material.youngs_modulus,
                                        scene.material.thickness, delta);
    peak_micromodulus = micromodulus.peak();
    bonds             = pd::make_bonds(particles, family, micromodulus, prm.partial_volume);

    const auto lonely = pd::particles_without_bonds(family, bonds);
    if (!lonely.empty())
      {
        std::ostringstream message;
        const unsigned int i = lonely.front();
        message << prm.horizon_origin << ": the horizon " << delta << " m (m = " << delta / dx_r
                << ") leaves " << lonely.size() << " of " << particles.size()
                << " particles without a bond (the first: particle " << i << " at ("
                << particles.position[2 * i] << ", " << particles.position[2 * i + 1]
                << ")); m >= " << (std::floor(horizon_factor_for_bonds(tria, particles) * 100) + 1) / 100
                << " would do";
        throw InputError(message.str());
      }
    // a region of particles without shear stiffness is a mechanism (a square
    // lattice at m < 2.51 with the Huang kernel): no solver can relax it
    const auto soft = pd::particles_without_shear_stiffness(particles, family, bonds);
    if (soft.size() > particles.size() / 100)
      {
        std::ostringstream message;
        const unsigned int i = soft.front();
        message << prm.horizon_origin << ": with the horizon " << delta << " m (m = " << delta / dx_r
                << ") the bonds of " << soft.size() << " of " << particles.size()
                << " particles lie along two directions only (the first: particle " << i << " at ("
                << particles.position[2 * i] << ", " << particles.position[2 * i + 1]
                << ")), so they have no shear stiffness and the model is a mechanism; use a "
                   "larger horizon factor (the paper's default is 3) or the constant micromodulus";
        throw InputError(message.str());
      }
    else if (!soft.empty())
      log << "  note: " << soft.size() << " particles have no shear stiffness of their own\n";

    const auto correction = pd::apply_stiffness_correction(prm.correction, particles, family,
                                                           scene.material.youngs_modulus, bonds);
    if (prm.correction != pd::StiffnessCorrection::none)
      log << "  stiffness correction '" << pd::name(prm.correction) << "': bond factors "
          << correction.min_factor << " .. " << correction.max_factor
          << (correction.n_limited > 0 ? ", limited at " + std::to_string(correction.n_limited) + " particles" : "")
          << "\n";

    body_force  = pd::traction_body_force(tria, particles, scene.loads.tractions);
    constraints = std::make_unique<pd::DisplacementConstraints>(tria, particles,
                                                                scene.loads.displacements,
                                                                scene.loads.layer_depth);
    std::size_t force_bonds = 0;
    for (const double k : bonds.stiffness)
      force_bonds += k > 0;
    log << "  peridynamics: " << particles.size() << " particles, dx_r = " << dx_r
        << " m, horizon = " << delta << " m (m = " << delta / dx_r << "), "
        << family.n_entries() / 2 << " bonds, " << std::setprecision(3)
        << static_cast<double>(force_bonds) / particles.size() << std::setprecision(6)
        << " force-carrying family members per particle, " << constraints->dofs().size()
        << " prescribed DOFs\n";
    summary.set("n_particles", particles.size());
    summary.set("n_bonds", static_cast<unsigned long>(family.n_entries() / 2));
    summary.set("horizon", delta);
    summary.set("horizon_factor", delta / dx_r);
    summary.set("reference_spacing", dx_r);
    summary.set("micromodulus", pd::name(prm.micromodulus));
    summary.set("stiffness_correction", pd::name(prm.correction));
    summary.set("partial_volume", pd::name(prm.partial_volume));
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
    dealii::TimerOutput::Scope t(timer, "PD solve (ADR)");
    const solvers::FixedDofs   fixed{constraints->dofs(), constraints->values(1.)};
    displacement.assign(2 * particles.size(), 0.);
    const solvers::AdrSolver solver(particles, family, bonds, scene.solver, peak_micromodulus);
    log << "  ADR: tolerance " << scene.solver.tolerance << ", at most "
        << scene.solver.max_iterations << " iterations\n";
    adr = solver.solve(body_force, fixed, scene.loads.pure_traction(), displacement, &log);
    log << "  ADR: " << (adr.converged ? "converged" : "NOT converged") << " after "
        << adr.iterations << " iterations, residual " << adr.residual << ", " << adr.seconds
        << " s, " << adr.bond_evaluations / adr.seconds / 1e6 << " million bond evaluations/s\n";
  }

  void
  Simulation::compare_fields()
  {
    dealii::TimerOutput::Scope t(timer, "field transfer");
    if (scene.peridynamics.enabled)
      {
        vector_averaging      = std::make_unique<NodeAveraging>(tria, 2);
        scalar_averaging      = std::make_unique<NodeAveraging>(tria, 1);
        pd_nodal_displacement = vector_averaging->average(displacement, particles);
        pd_nodal_damage       = scalar_averaging->average(pd::damage(family, bonds), particles);
      }
    if (scene.peridynamics.enabled && scene.fe_reference.enabled)
      {
        fe_at_particles = fe_to_particles(fe_solver->mapping(), fe_solver->dof_handler(),
                                          fe_solver->solution(), particles);
        // the PD solution of a pure-traction problem has no rigid motion;
        // give the FE field the same gauge
        if (scene.loads.pure_traction())
          {
            fe_rigid_motion = pd::rigid_motion(particles, fe_at_particles);
            pd::remove_rigid_motion(particles, fe_at_particles);
          }
        const double error = relative_l2_difference(particles, displacement, fe_at_particles);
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
        summary.set("solver", "adr");
        summary.set("iterations", adr.iterations);
        summary.set("residual", adr.residual);
        summary.set("adr_seconds", adr.seconds);
        summary.set("bond_evaluations_per_second",
                    adr.seconds > 0 ? adr.bond_evaluations / adr.seconds : 0.);
      }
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
