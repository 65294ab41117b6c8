// The steps of a run (doc/theory.md §5.3 for the protocol, §13 for its ends).
#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/coupling/hybrid.h>
#include <pdfe/io/files.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/base/parallel.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/simulator/simulator.h>
#include <pdfe/solvers/adr.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/base/multithread_info.h>
#include <deal.II/grid/grid_tools.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

namespace pdfe::simulator
{
  namespace
  {
    double
    seconds_since(const std::chrono::steady_clock::time_point t)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    }

    /**
     * Progress inside a load stage, a line every few seconds: the step, the
     * iterations or solves and the bonds broken in it, the time so far and an
     * estimate of the time left.
     */
    class Progress : public solvers::StageObserver
    {
    public:
      Progress(dealii::ConditionalOStream &out_, const double interval_, const std::string &unit_,
               std::function<void(double, const std::vector<double> &, unsigned int)> record_)
        : out(out_)
        , interval(interval_)
        , unit(unit_)
        , record(std::move(record_))
        , run_start(std::chrono::steady_clock::now())
      {}

      void
      begin(const solvers::LoadStage &s, const unsigned int first_stage)
      {
        stage       = s;
        first       = first_stage;
        stage_start = std::chrono::steady_clock::now();
        last_line   = stage_start;
      }

      void
      progress(const unsigned int iterations, const std::size_t broken, const double factor,
               const double residual) override
      {
        if (seconds_since(last_line) < interval)
          return;
        last_line = std::chrono::steady_clock::now();
        out << "    step " << stage.index + 1 << " of " << stage.count << " (load factor " << std::setprecision(4)
            << factor << "): " << iterations << " " << unit << ", " << broken << " bonds broken in this step";
        if (residual >= 0)
          out << ", residual " << std::setprecision(3) << residual;
        out << ", " << std::setprecision(3) << seconds_since(run_start) << " s";
        const unsigned int done = stage.index - first;
        if (done > 0)
          out << ", about " << seconds_since(run_start) / done * (stage.count - stage.index) << " s left";
        out << std::setprecision(6) << std::endl;
      }

      void
      intermediate_state(const double factor, const std::vector<double> &u, const unsigned int it) override
      {
        record(factor, u, it);
      }

      void
      note(const std::string &line) override
      {
        out << "    step " << stage.index + 1 << " of " << stage.count << ": " << line << std::endl;
      }

    private:
      dealii::ConditionalOStream                                            &out;
      const double                                                           interval; ///< [s]
      const std::string                                                      unit;
      std::function<void(double, const std::vector<double> &, unsigned int)> record;
      const std::chrono::steady_clock::time_point                            run_start;
      std::chrono::steady_clock::time_point                                  stage_start, last_line;
      solvers::LoadStage                                                     stage;
      unsigned int                                                           first = 0;
    };
  } // namespace

  Simulator::Simulator(const scene::Scene &scene_, const MPI_Comm communicator_, std::ostream &log, std::ostream &err_,
                       const std::string &restart, const unsigned int stop_after_)
    : scene(scene_)
    , communicator(communicator_)
    , pcout(log, dealii::Utilities::MPI::this_mpi_process(communicator_) == 0)
    , err(err_)
    , restart_folder(restart)
    , stop_after(stop_after_)
    , start(std::chrono::steady_clock::now())
    , timer(pcout, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
  {}

  Simulator::~Simulator()
  {
    if (folder_lock >= 0)
      ::close(folder_lock);
  }

  int
  Simulator::run()
  {
    pcout << "pdfe: scene '" << scene.name << "'" << (scene.file.empty() ? " (built-in)" : " from " + scene.file)
          << (restart_folder.empty() ? "" : ", restarted from " + restart_folder) << "\n";
    // everything that can reject the input comes before the first write
    try
      {
        if (!restart_folder.empty())
          read_checkpoint_file();
        make_mesh();
        std::vector<std::uint8_t> restart_pd;
        if (!restart_folder.empty() && scene.peridynamics.enabled)
          replay_refinements(restart_pd);
        check_scene_on_mesh();
        if (scene.peridynamics.enabled)
          setup_peridynamics(restart_pd);
        if (!restart_folder.empty())
          restore_checkpoint();
      }
    catch (const StopRequested &e)
      {
        // (reading a mesh file is the one step of the set-up that a stop
        // interrupts; after the others the run writes its outputs, status stopped)
        err << "pdfe: " << e.what() << " while reading the mesh; nothing was written" << std::endl;
        return 3;
      }
    on_writer([&] { prepare_output_folder(); });
    try
      {
        throw_if_stop_requested();
        if (scene.fe_reference.enabled)
          {
            phase = "the FE reference";
            solve_fe_reference();
          }
        if (scene.peridynamics.enabled)
          run_load_protocol();
        if (hybrid != nullptr)
          {
            // the reactions, pins and load of the last state summed (doc/theory.md §9, §17.6)
            if (!history.rows.empty())
              summary.set("momentum_imbalance",
                          hybrid->reaction(*body, displacement, history.rows.back()[1]).imbalance());
            report_switch_indicator();
            report_switches();
          }
        phase = "the field transfer";
        release_solver();
        if (status == Status::done || status == Status::specimen_failed)
          compare_fields();
      }
    catch (const StopRequested &e)
      {
        status      = Status::stopped;
        exit_reason = std::string(e.what()) + " in " + phase;
      }
    catch (const NumericalFailure &e)
      {
        status      = Status::numerical_failure;
        exit_reason = one_line(e.what());
      }
    catch (const std::exception &e)
      {
        status      = Status::internal_error;
        exit_reason = one_line(e.what());
      }
    release_solver();
    write_results();
    print_timing();
    if (status == Status::numerical_failure || status == Status::internal_error)
      err << "pdfe: " << (status == Status::internal_error ? "internal error" : "numerical failure") << ": "
          << exit_reason << std::endl;
    else if (status == Status::stopped)
      err << "pdfe: " << exit_reason << "; the results so far are in " << scene.output.directory << std::endl;
    pcout << "pdfe: " << enum_name(status) << (exit_reason.empty() ? "" : ": " + exit_reason) << "\n"
          << "pdfe: results in " << scene.output.directory << "\n";
    if (scene.fracture.enabled && model)
      pcout << "pdfe: damage map " << scene.output.directory << "/damage_map_final."
            << (scene.output.plots ? "png" : "csv") << "\n";
    switch (status)
      {
        case Status::done:
        case Status::specimen_failed:
          return 0;
        case Status::stopped:
          return 3;
        default:
          return 1;
      }
  }

  void
  Simulator::print_timing()
  {
    const auto                                  seconds = timer.get_summary_data(dealii::TimerOutput::total_wall_time);
    const auto                                  calls   = timer.get_summary_data(dealii::TimerOutput::n_calls);
    const double                                total   = seconds_since(start);
    std::vector<std::pair<double, std::string>> sections;
    for (const auto &[name, t] : seconds)
      sections.emplace_back(t, name);
    std::sort(sections.rbegin(), sections.rend());
    std::ostringstream table;
    table << std::fixed << "  time: " << std::setprecision(3) << total << " s wall, of which\n";
    for (const auto &[t, name] : sections)
      table << "    " << std::left << std::setw(18) << name << std::right << std::setw(10) << std::setprecision(3) << t
            << " s " << std::setw(5) << std::setprecision(1) << (total > 0 ? 100 * t / total : 0.) << " %"
            << (calls.at(name) > 1 ? "  (" + std::to_string(static_cast<int>(calls.at(name))) + " calls)" : "") << "\n";
    pcout << table.str();
  }

  void
  Simulator::make_mesh()
  {
    dealii::TimerOutput::Scope t(timer, "mesh");
    mesh::build(scene.mesh, tria);
    double smallest = std::numeric_limits<double>::max(), largest = 0;
    for (const auto &cell : tria.active_cell_iterators())
      {
        smallest = std::min(smallest, cell->measure());
        largest  = std::max(largest, cell->measure());
      }
    const auto box = dealii::GridTools::compute_bounding_box(tria).get_boundary_points();
    pcout << "  mesh: " << tria.n_active_cells() << " cells in x = [" << box.first[0] << ", " << box.second[0]
          << "], y = [" << box.first[1] << ", " << box.second[1] << "] m, areas " << smallest << " .. " << largest
          << " m^2 (ratio 1:" << std::setprecision(3) << largest / smallest << std::setprecision(6) << ")"
          << (tria.has_hanging_nodes() ? ", hanging nodes" : "") << "\n";
    summary.set("scene", scene.name);
    summary.set("n_cells", tria.n_active_cells());
    if (scene.coupling.refinement_levels > 0)
      for (const auto &cell : tria.active_cell_iterators())
        initial_cells.insert(cell->id());
    pd_parameters = scene.peridynamics;
    if (const unsigned int levels = scene.coupling.refinement_levels; levels > 0 && pd_parameters.horizon == 0)
      {
        // the horizon of the largest cell refined Refinement levels times (doc/theory.md §17.10)
        pd_parameters.horizon        = pd_parameters.horizon_factor * std::sqrt(largest / M_PI) / std::pow(2., levels);
        pd_parameters.horizon_origin = scene.peridynamics.horizon_origin +
                                       " (with Coupling/Refinement levels = " + std::to_string(levels) +
                                       ": of the largest cell refined as often)";
      }
    refine_near_pre_cracks();
  }

  void
  Simulator::build_model(const std::vector<std::uint8_t> &initial_pd, std::ostream &model_log)
  {
    hybrid = nullptr;
    solver.reset();
    postprocessors.clear();
    body.reset();
    const auto                resolved = resolved_cells();
    std::vector<std::uint8_t> coarse; // the cells that stay FE: coarser than the PD resolution
    for (const auto r : resolved)
      coarse.push_back(!r);
    model =
      std::make_unique<pd::Model>(tria, scene.material, pd_parameters, scene.fracture, scene.loads, model_log, coarse);
    body = std::make_unique<pd::LoadedBody>(*model, scene.fracture.enabled, scene.loads.pure_traction());
    if (scene.coupling.method == coupling::Parameters::Method::splice)
      {
        auto splice = std::make_unique<coupling::HybridSolver>(tria, *model, scene.loads, scene.material, scene.solver,
                                                               scene.coupling, initial_pd, resolved);
        hybrid      = splice.get();
        solver      = std::move(splice);
        check_pre_cracks_in_pd();
      }
    else
      solver = make_pd_solver();
    postprocessors = postprocess::make_postprocessors({scene, tria, *model});
    displacement.assign(2 * model->particles.size(), 0.);
    vector_averaging.reset();
    scalar_averaging.reset();
  }

  void
  Simulator::check_pre_cracks_in_pd() const
  {
    const auto &pd        = hybrid->pd_flags();
    const auto &particles = model->particles;
    for (std::size_t k = 0; k < model->precut.size(); ++k)
      {
        // the particle of an FE cell at the first cut bond that has one, and how many such bonds
        unsigned int fe = particles.size(), n_fe = 0;
        for (const std::size_t b : model->precut[k])
          for (const unsigned int i : {model->family.owner(b), model->family.neighbours[b]})
            if (!pd[particles.cell[i]])
              {
                fe = fe == particles.size() ? i : fe;
                n_fe += model->family.owner(b) < model->family.neighbours[b];
                break;
              }
        if (n_fe == 0)
          continue;
        AssertThrow(!scene.coupling.adaptive,
                    dealii::ExcMessage("hybrid: a pre-crack cut bonds of FE cells although the adaptive hybrid "
                                       "starts the cells around it PD"));
        const auto        &crack = scene.fracture.pre_cracks[k];
        std::ostringstream message, points, region;
        for (std::size_t p = 0; p < crack.size(); ++p)
          points << (p == 0 ? "" : "; ") << scene::to_text(crack[p][0]) << ", " << scene::to_text(crack[p][1]);
        for (std::size_t p = 0; p < scene.coupling.pd_region.size(); ++p)
          region << (p == 0 ? "" : "; ") << scene.coupling.pd_region[p].text;
        message << scene.fracture.pre_cracks_origin << " = " << points.str() << ": the pre-crack leaves "
                << scene.coupling.region_origin << " = " << region.str() << ": it cuts " << n_fe
                << " bonds of FE cells (the first at the particle "
                << scene::point_text(dealii::Point<2>(particles.position[2 * fe], particles.position[2 * fe + 1]))
                << "), which have no bonds in the hybrid; make the PD region cover the pre-crack and a horizon ("
                << model->family.horizon << " m) around it, or set Coupling/Adaptive = true";
        throw InputError(message.str());
      }
  }

  std::unique_ptr<solvers::QuasiStaticSolver>
  Simulator::make_pd_solver() const
  {
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
    if (ranks > 1 && scene.solver.method == "implicit")
      {
        // doc/theory.md §18.7: CG and AMG over the ranks, the model whole on each;
        // the direct solver (CHOLMOD) is serial, the same on every rank
        pcout << "  MPI: " << ranks << " ranks, "
              << (scene.solver.linear_solver == solvers::LinearSolver::cg_amg ?
                    "the implicit CG over even shares of the particles" :
                    "the implicit direct solver serially on every rank")
              << "; every rank holds the whole model\n";
        return std::make_unique<solvers::ImplicitSolver>(*model, scene.solver, scene.loading, communicator);
      }
    if (ranks == 1 || scene.solver.method != "adr")
      return solvers::make_solver(*model, scene.solver, scene.loading);
    // doc/theory.md §18.6: the iterations on the ranks' shares, the model whole on each
    const std::uint64_t n      = model->particles.size();
    const auto          ranges = scene.solver.partition == solvers::Partition::even ?
                                   pd::Ranges::aligned(n, ranks, parallel::reduction_block) :
                                   pd::Ranges::random(n, ranks, parallel::reduction_block, scene.solver.partition_seed);
    auto                adr    = std::make_unique<solvers::AdrSolver>(*model, scene.solver, ranges, communicator);
    pcout << "  MPI: " << ranks << " ranks, ADR on their ranges of particles (the first at";
    for (unsigned int r = 0; r < ranks; ++r)
      pcout << (r == 0 ? " " : ", ") << ranges.first[r];
    pcout << "), " << adr->n_ghosts() << " ghosts in all; every rank holds the whole model\n";
    return adr;
  }

  void
  Simulator::setup_peridynamics(const std::vector<std::uint8_t> &initial_pd)
  {
    dealii::TimerOutput::Scope t(timer, "PD set-up");
    build_model(initial_pd, pcout.get_stream());
    // Coupling/Refinement levels: the PD cells near the pre-cracks refined first (doc/theory.md §17.10)
    while (hybrid != nullptr && !hybrid->refinement().empty())
      remesh();
    if (hybrid != nullptr)
      {
        const auto &system = hybrid->system();
        pcout << "  coupling: splice, " << hybrid->n_pd_cells() << " PD cells and "
              << tria.n_active_cells() - hybrid->n_pd_cells() << " FE cells (Q" << scene.coupling.fe_degree << ", "
              << system.n_fe_unknowns() << " FE unknowns), " << system.n_ghosts() << " ghost particles, "
              << system.n_layer_cells() << " layer cells\n";
        if (scene.coupling.adaptive)
          pcout << "  coupling: adaptive, alpha = " << scene.coupling.switch_strain_fraction
                << ", beta = " << scene.coupling.switch_stretch_fraction << ", dilation radius (1 + "
                << scene.coupling.switch_margin
                << ") delta = " << (1 + scene.coupling.switch_margin) * model->family.horizon << " m"
                << (scene.coupling.refinement_levels > 0 ?
                      ", switching cells refined " + std::to_string(scene.coupling.refinement_levels) + " times" :
                      std::string())
                << "\n";
        summary.set("coupling", "splice");
        summary.set("coupling_adaptive", scene.coupling.adaptive);
        summary.set("coupling_refinement_levels", scene.coupling.refinement_levels);
        summary.set("pd_cells", hybrid->n_pd_cells());
        summary.set("fe_cells", static_cast<unsigned int>(tria.n_active_cells() - hybrid->n_pd_cells()));
        summary.set("coupling_fe_degree", scene.coupling.fe_degree);
        summary.set("ghost_particles", system.n_ghosts());
        summary.set("hybrid_unknowns", system.n_unknowns());
      }
    history.columns = {"step", "load_factor", "iterations", "equilibrium"};
    for (const auto &p : postprocessors)
      for (const auto &c : p->columns())
        history.columns.push_back(c);
    if (hybrid != nullptr)
      history.columns.push_back("pd_cells");
    if (scene.coupling.adaptive)
      history.columns.push_back("particles");
    pending_maps = scene.output.damage_maps;
    std::sort(pending_maps.begin(), pending_maps.end());

    const auto &prm = scene.peridynamics;
    // with Coupling/Refinement levels the spacing of the refined cells (doc/theory.md §17.10)
    const double dx_r = scene.coupling.refinement_levels > 0 ? model->family.horizon / prm.horizon_factor :
                                                               model->particles.reference_spacing();
    summary.set("n_particles", model->particles.size());
    summary.set("n_bonds", static_cast<unsigned long>(model->family.n_entries() / 2));
    summary.set("horizon", model->family.horizon);
    summary.set("horizon_factor", model->family.horizon / dx_r);
    summary.set("reference_spacing", dx_r);
    summary.set("micromodulus", prm.micromodulus);
    summary.set("stiffness_correction", prm.correction);
    summary.set("partial_volume", enum_name(prm.partial_volume));
    summary.set("solver", solver->name());
    summary.set("load_protocol", scene.loading.protocol);
  }

  void
  Simulator::solve_fe_reference()
  {
    dealii::TimerOutput::Scope t(timer, "FE reference");
    fe_solver =
      std::make_unique<fe::ElasticitySolver>(tria, scene.fe_reference, scene.material, scene.loads, communicator);
    fe_solver->run();
    const auto &s = fe_solver->statistics();
    pcout << "  FE reference: Q" << scene.fe_reference.degree << ", " << fe_solver->triangulation().n_active_cells()
          << " cells, " << s.n_dofs << " DOFs, " << s.cg_iterations << " CG iterations ("
          << enum_name(scene.fe_reference.preconditioner) << "), "
          << s.setup_seconds + s.assemble_seconds + s.solve_seconds << " s (set-up " << s.setup_seconds
          << " s, assembly " << s.assemble_seconds << " s, solve " << s.solve_seconds << " s, of it AMG set-up "
          << s.amg_setup_seconds << " s)\n";
    summary.set("fe_reference_cells", fe_solver->triangulation().n_active_cells());
    summary.set("fe_dofs", s.n_dofs);
    summary.set("fe_reference_degree", scene.fe_reference.degree);
    summary.set("fe_preconditioner", enum_name(scene.fe_reference.preconditioner));
    summary.set("fe_iterations", s.cg_iterations);
    summary.set("fe_setup_seconds", s.setup_seconds);
    summary.set("fe_assembly_seconds", s.assemble_seconds);
    summary.set("fe_solve_seconds", s.solve_seconds);
    summary.set("fe_amg_setup_seconds", s.amg_setup_seconds);
    summary.set("fe_seconds", s.setup_seconds + s.assemble_seconds + s.solve_seconds);
    // the reactions K u - f of its supports, named as the PD ones (doc/theory.md §9)
    const auto &displacements = scene.loads.displacements;
    if (displacements.empty())
      return;
    const Reaction &reaction = fe_solver->reaction();
    pcout << "  FE reference: reactions";
    for (std::size_t k = 0; k < displacements.size(); ++k)
      {
        const auto &r = reaction.supports[k];
        summary.set("fe_reaction(" + displacements[k].description() + ")", std::vector<double>{r[0], r[1]});
        pcout << (k == 0 ? " " : ", ") << displacements[k].description() << ": (" << r[0] << ", " << r[1] << ") N";
      }
    summary.set("fe_reaction_imbalance", reaction.imbalance());
    pcout << "; with the load they sum to " << reaction.imbalance() << " of the force through the body\n";
  }

  void
  Simulator::run_load_protocol()
  {
    dealii::TimerOutput::Scope t(timer, "PD load protocol");
    const auto stages = solvers::LoadProtocolRegistry::create(scene.loading.protocol, scene.loading)->stages();
    Progress   progress(pcout, scene.output.progress_interval,
                      solver->name() == "adr" ? "ADR iterations" : "linear solves",
                        [&](const double factor, const std::vector<double> &, const unsigned int it) {
                        // a ramp's state on its way (the solver relaxes `displacement` in
                        // place), taken as quasi-static as in the paper's protocol
                        record_state(factor, totals.iterations + it, true);
                        write_frame(false);
                      });
    frame_series = scene.fracture.enabled || stages.size() > 1;
    if (scene.output.checkpoint_interval > 0)
      take_snapshot();                          // what a stop in the first stage writes
    const unsigned int first      = next_stage; // after a restart, the first stage of this run
    const auto         print_step = [&](const unsigned int k, const double factor, const std::string &how) {
      const auto &row = history.rows.back();
      pcout << "  step " << k + 1 << " of " << stages.size() << ": load factor " << std::setprecision(4) << factor
            << ", " << how;
      for (std::size_t c = 4; c < row.size(); ++c)
        if (const auto &name = history.columns[c]; name == "broken_bonds" || name == "max_damage" || name == "pieces" ||
                                                   name == "stress" || name == "pd_cells")
          pcout << ", " << name << " " << row[c];
      pcout << std::setprecision(6) << std::endl;
    };
    // after load step k, in equilibrium: its frame and checkpoint; false: the run ends here
    const auto end_of_step = [&](const unsigned int k) {
      next_stage = k + 1;
      write_frame(false);
      if (scene.output.checkpoint_interval > 0)
        {
          take_snapshot();
          if (next_stage % scene.output.checkpoint_interval == 0 || next_stage == stages.size())
            write_checkpoint();
        }
      if (next_stage == stop_after && next_stage < stages.size())
        {
          status      = Status::stopped;
          exit_reason = "stopped after step " + std::to_string(stop_after) + " of " + std::to_string(stages.size()) +
                        " (--stop-after)";
          return false;
        }
      return true;
    };
    unsigned int k = first;
    for (const unsigned int last = elastic_steps(stages); k < last; ++k)
      {
        solver->elastic_state(stages[k].factor, displacement);
        record_state(stages[k].factor, totals.iterations, true);
        print_step(k, stages[k].factor, "elastic (the linear response scaled)");
        if (!end_of_step(k))
          return;
      }
    // with the shortcut every step starts from the elastic prediction: the
    // last equilibrium scaled to the step's load (doc/theory.md §12)
    const bool predict = scene.loading.elastic_shortcut && body->proportional() &&
                         std::none_of(stages.begin(), stages.end(), [](const auto &s) { return s.ramp(); });
    for (; k < stages.size(); ++k)
      {
        if (predict && !history.rows.empty() && history.rows.back()[3] == 1 && history.rows.back()[1] > 0)
          solver->scale_state(stages[k].factor / history.rows.back()[1], displacement);
        progress.begin(stages[k], first);
        phase = "load step " + std::to_string(k + 1) + " of " + std::to_string(stages.size());
        solvers::StageResult r;
        for (;;)
          {
            r = solver->run_stage(stages[k], *body, displacement, progress);
            totals.iterations += r.iterations;
            totals.linear_iterations += r.linear_iterations;
            totals.setup_seconds += r.setup_seconds;
            totals.solve_seconds += r.solve_seconds;
            totals.bond_evaluations += r.bond_evaluations;
            if (!r.remesh)
              break;
            // Coupling/Refinement levels: the switching cells refined (until the
            // hybrid on the refined mesh asks for no more), the stage run again
            // (doc/theory.md §17.10)
            do
              remesh();
            while (!hybrid->refinement().empty());
          }
        totals.last = r.last;
        record_state(r.factor, totals.iterations, r.equilibrium);
        print_step(k, r.factor,
                   std::to_string(r.iterations) + (solver->name() == "adr" ? " ADR iterations" : " linear solves"));
        if (r.stopped)
          throw StopRequested();
        if (body->specimen_failed)
          {
            status      = Status::specimen_failed;
            exit_reason = body->specimen_failure;
            return;
          }
        if (!r.failure.empty())
          throw NumericalFailure(r.failure);
        if (!end_of_step(k))
          return;
      }
  }

  void
  Simulator::track_switch_indicator(const double factor)
  {
    // the FE cells that would carry alpha s0 as PD (doc/theory.md §17.8), over the equilibrium states
    if (hybrid == nullptr || !scene.fracture.enabled || model->critical_stretch <= 0)
      return;
    const auto   largest = hybrid->system().fe_principal_strain(hybrid->unknowns());
    const double limit   = scene.coupling.switch_strain_fraction * model->critical_stretch;
    auto        &s       = switch_indicator;
    unsigned int above   = 0;
    for (unsigned int c = 0; c < largest.size(); ++c)
      {
        above += largest[c] >= limit;
        if (largest[c] / model->critical_stretch > s.largest)
          s.largest = largest[c] / model->critical_stretch, s.cell = c, s.factor = factor;
      }
    s.most_cells = std::max(s.most_cells, above);
    if (above > 0 && s.first_factor < 0)
      s.first_factor = factor;
  }

  void
  Simulator::report_switch_indicator()
  {
    const auto &s = switch_indicator;
    if (s.largest < 0)
      return;
    summary.set("fe_switch_indicator_max", s.largest);
    summary.set("fe_cells_above_switch_strain", s.most_cells);
    if (s.most_cells == 0)
      return;
    const unsigned int i = model->particles.particle_of_cell[s.cell];
    pcout << "  coupling: from load factor " << s.first_factor << " on, up to " << s.most_cells
          << " FE cells carry a largest principal strain of at least Coupling/Switch strain fraction = "
          << scene.coupling.switch_strain_fraction << " times s0 in equilibrium; the most, " << s.largest
          << " s0, the cell at (" << model->particles.position[2 * i] << ", " << model->particles.position[2 * i + 1]
          << ") at load factor " << s.factor << ": the PD region may be too small there\n";
  }

  void
  Simulator::report_switches()
  {
    // Coupling/Adaptive (doc/theory.md §17.9)
    if (!scene.coupling.adaptive)
      return;
    const auto        &events = hybrid->switches();
    const unsigned int cells  = tria.n_active_cells();
    double             mean   = 0; // the PD fraction averaged over the recorded states
    const auto column = std::find(history.columns.begin(), history.columns.end(), "pd_cells") - history.columns.begin();
    const auto count = std::find(history.columns.begin(), history.columns.end(), "particles") - history.columns.begin();
    for (const auto &row : history.rows)
      mean += row[column] / row[count]; // one particle per cell
    if (!history.rows.empty())
      mean /= history.rows.size();
    unsigned int refined = 0, remeshes = 0;
    for (const auto &e : events)
      {
        refined += e.refined;
        remeshes += e.refined > 0;
      }
    summary.set("switch_events", static_cast<unsigned int>(events.size()));
    summary.set("refining_switches", remeshes);
    summary.set("cells_refined", refined);
    summary.set("pd_cells_final", hybrid->n_pd_cells());
    summary.set("pd_fraction_final", double(hybrid->n_pd_cells()) / cells);
    summary.set("pd_fraction_mean", mean);
    if (!events.empty())
      summary.set("first_switch_load_factor", events.front().factor);
    pcout << "  coupling: " << events.size() << " switches, " << hybrid->n_pd_cells() << " of " << cells
          << " cells PD at the end (" << std::setprecision(3) << 100. * hybrid->n_pd_cells() / cells
          << " %, averaged over the states " << 100 * mean << " %)" << std::setprecision(6);
    if (remeshes > 0)
      pcout << "; " << remeshes << " refinements of " << refined << " cells, each " << scene.coupling.refinement_levels
            << " times, " << model->particles.size() << " particles at the end";
    pcout << "\n";
  }

  unsigned int
  Simulator::refinements_of(dealii::Triangulation<2>::cell_iterator cell) const
  {
    unsigned int n = 0;
    while (initial_cells.count(cell->id()) == 0)
      {
        AssertThrow(cell->level() > 0, dealii::ExcMessage("refinements_of: a cell not from the mesh as built"));
        cell = cell->parent();
        ++n;
      }
    return n;
  }

  std::vector<std::uint8_t>
  Simulator::resolved_cells() const
  {
    std::vector<std::uint8_t> resolved;
    if (scene.coupling.refinement_levels == 0)
      return resolved;
    resolved.resize(tria.n_active_cells());
    for (const auto &cell : tria.active_cell_iterators())
      resolved[cell->active_cell_index()] = refinements_of(cell) >= scene.coupling.refinement_levels;
    return resolved;
  }

  void
  Simulator::refine_once(const std::vector<dealii::CellId> &ids)
  {
    for (const auto &id : ids)
      tria.create_cell_iterator(id)->set_refine_flag();
    // (deal.II refines neighbours as well where a face would get a second hanging node)
    tria.execute_coarsening_and_refinement();
    refinements.push_back(ids);
  }

  void
  Simulator::refine_near_pre_cracks()
  {
    // doc/theory.md §17.10: the cells within (3 + margin) delta + h of a
    // pre-crack, which the cut bonds make PD (a cut bond's cells, dilated),
    // with their ghosts; a pre-crack must cut bonds of the refined cells
    const unsigned int levels = scene.coupling.refinement_levels;
    if (levels == 0 || scene.fracture.pre_cracks.empty())
      return;
    const double reach              = (3 + scene.coupling.switch_margin) * pd_parameters.horizon;
    const auto   distance_to_cracks = [&](const dealii::Point<2> &x) {
      double d = std::numeric_limits<double>::max();
      for (const auto &crack : scene.fracture.pre_cracks)
        for (std::size_t k = 0; k + 1 < crack.size(); ++k)
          {
            const dealii::Tensor<1, 2> a = crack[k + 1] - crack[k];
            const double               t = std::clamp((x - crack[k]) * a / std::max(a.norm_square(), 1e-300), 0., 1.);
            d                            = std::min(d, (x - (crack[k] + t * a)).norm());
          }
      return d;
    };
    const unsigned int before = tria.n_active_cells();
    for (unsigned int round = 0; round < levels; ++round)
      {
        std::vector<dealii::CellId> ids;
        for (const auto &cell : tria.active_cell_iterators())
          if (refinements_of(cell) < levels && distance_to_cracks(cell->barycenter()) <= reach + cell->diameter())
            ids.push_back(cell->id());
        if (ids.empty())
          break;
        refine_once(ids);
      }
    pcout << "  coupling: the cells within " << reach << " m of the pre-cracks refined " << levels
          << " times: " << before << " -> " << tria.n_active_cells() << " cells\n";
  }

  void
  Simulator::remesh()
  {
    dealii::TimerOutput::Scope t(timer, "remesh");
    const auto                 start = std::chrono::steady_clock::now();
    // what the run holds, by cell: the PD flags and switch factors, the load
    // and displacement of each particle, the broken bonds and the crack's as
    // pairs of cells
    const unsigned int          n_old = tria.n_active_cells();
    std::vector<dealii::CellId> old_id(n_old);
    for (const auto &cell : tria.active_cell_iterators())
      old_id[cell->active_cell_index()] = cell->id();
    std::map<dealii::CellId, unsigned int> old_cell;
    for (unsigned int c = 0; c < n_old; ++c)
      old_cell.emplace(old_id[c], c);
    const auto request   = hybrid->refinement();
    const auto old_pd    = hybrid->pd_flags();
    const auto old_since = hybrid->switch_factors();
    const auto events    = hybrid->switches();
    const auto old_load  = body->load;
    // (the hybrid's own, with the rigid motion that displacement has not for a free body)
    const auto  old_u     = hybrid->system().particle_displacement(hybrid->unknowns());
    const auto &particles = model->particles;
    const auto &family    = model->family;
    using Pair            = std::pair<dealii::CellId, dealii::CellId>;
    const auto pair_of    = [&](const std::size_t b) {
      return Pair(old_id[particles.cell[family.owner(b)]], old_id[particles.cell[family.neighbours[b]]]);
    };
    std::vector<Pair> broken, crack;
    for (std::size_t b = 0; b < model->bonds.intact.size(); ++b)
      if (!model->bonds.intact[b])
        broken.push_back(pair_of(b));
    for (const std::size_t b : body->crack_bonds)
      crack.push_back(pair_of(b));
    const auto               broken_bonds      = body->broken_bonds;
    const auto               dissipated_energy = body->dissipated_energy;
    const auto               fracture_work     = body->fracture_work;
    const auto               n_pieces          = body->n_pieces;
    std::vector<std::size_t> old_particle(n_old);
    for (unsigned int c = 0; c < n_old; ++c)
      old_particle[c] = particles.particle_of_cell[c];
    // the FE field at the vertices (the Q1 values of the FE unknowns there), to interpolate on the refined cells
    const bool breaking    = hybrid->interrupted_while_breaking();
    using Key              = std::pair<double, double>;
    const auto vertex_keys = [&]() {
      std::map<Key, unsigned int> at;
      const auto                 &vertices = tria.get_vertices();
      for (unsigned int v = 0; v < vertices.size(); ++v)
        if (tria.get_used_vertices()[v])
          at.emplace(Key(vertices[v][0], vertices[v][1]), v);
      return at;
    };
    constexpr double    unknown = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> at_vertex(2 * tria.n_vertices(), unknown);
    {
      const auto  at     = vertex_keys();
      const auto &system = hybrid->system();
      for (unsigned int r = 0; r < system.n_fe_unknowns(); ++r)
        if (const auto v = at.find(Key(system.unknown_point(r)[0], system.unknown_point(r)[1])); v != at.end())
          at_vertex[2 * v->second + system.unknown_component(r)] = hybrid->unknowns()[r];
    }

    // the requested cells refined until each has the PD resolution
    // the cell of the old mesh that @p cell is or lies in
    const auto old_ancestor = [&](dealii::Triangulation<2>::cell_iterator cell) {
      while (old_cell.count(cell->id()) == 0 && cell->level() > 0)
        cell = cell->parent();
      const auto found = old_cell.find(cell->id());
      return found == old_cell.end() ? n_old : found->second;
    };
    for (unsigned int round = 0; round < scene.coupling.refinement_levels; ++round)
      {
        std::vector<dealii::CellId> ids;
        for (const auto &cell : tria.active_cell_iterators())
          if (const unsigned int c = old_ancestor(cell);
              c < n_old && request[c] && refinements_of(cell) < scene.coupling.refinement_levels)
            ids.push_back(cell->id());
        if (ids.empty())
          break;
        refine_once(ids);
      }

    // the new vertices: a line's midpoint takes the mean of its ends, a
    // cell's centre that of its four vertices (Q1; the cells level by level)
    at_vertex.resize(2 * tria.n_vertices(), unknown);
    const auto mean_of = [&](const unsigned int v, const std::vector<unsigned int> &from_vertices) {
      for (unsigned int k = 0; k < 2; ++k)
        if (std::isnan(at_vertex[2 * v + k]))
          {
            double sum = 0;
            for (const unsigned int w : from_vertices)
              sum += at_vertex[2 * w + k];
            at_vertex[2 * v + k] = sum / from_vertices.size();
          }
    };
    for (const auto &cell : tria.cell_iterators())
      if (cell->has_children())
        {
          for (const unsigned int f : cell->face_indices())
            if (const auto face = cell->face(f); face->has_children())
              mean_of(face->child(0)->vertex_index(1), {face->vertex_index(0), face->vertex_index(1)});
          mean_of(cell->child(0)->vertex_index(3),
                  {cell->vertex_index(0), cell->vertex_index(1), cell->vertex_index(2), cell->vertex_index(3)});
        }

    // the model and hybrid anew, the cells' state carried over: a cell of the
    // old mesh keeps its particle's values, a refined one takes the FE field
    // at its centre (else its parent's particle's)
    std::vector<std::uint8_t>              pd(tria.n_active_cells());
    std::vector<double>                    since(tria.n_active_cells());
    std::vector<unsigned int>              from(tria.n_active_cells());
    std::map<dealii::CellId, unsigned int> new_cell;
    std::vector<dealii::CellId>            new_id(tria.n_active_cells());
    for (const auto &cell : tria.active_cell_iterators())
      {
        const unsigned int c = cell->active_cell_index();
        new_id[c]            = cell->id();
        from[c]              = old_ancestor(cell);
        AssertThrow(from[c] < n_old, dealii::ExcMessage("remesh: a cell outside the old mesh"));
        pd[c]    = old_pd[from[c]];
        since[c] = old_since[from[c]];
        new_cell.emplace(cell->id(), c);
      }
    std::ostringstream model_log;
    build_model(pd, model_log);
    auto &hybrid_solver = dynamic_cast<coupling::HybridSolver &>(*solver);
    hybrid_solver.continue_from(since, events);
    const auto &m = *model;
    for (unsigned int i = 0; i < m.particles.size(); ++i)
      {
        const unsigned int c = m.particles.cell[i];
        const std::size_t  j = old_particle[from[c]];
        for (unsigned int k = 0; k < 2; ++k)
          displacement[2 * i + k] = old_u[2 * j + k];
        if (old_id[from[c]] != new_id[c])
          {
            const auto cell = tria.create_cell_iterator(new_id[c]);
            for (unsigned int k = 0; k < 2; ++k)
              {
                double sum = 0;
                for (const unsigned int v : cell->vertex_indices())
                  sum += at_vertex[2 * cell->vertex_index(v) + k];
                if (!std::isnan(sum))
                  displacement[2 * i + k] = sum / 4;
              }
          }
        // (debris lost its load; a refined cell takes the load of the new mesh)
        if (old_id[from[c]] == new_id[c])
          for (unsigned int k = 0; k < 2; ++k)
            body->load[2 * i + k] = old_load[2 * j + k];
      }
    // the entry (i, j) of a pair of cells (none: a refined cell's, which was FE and never broke)
    const auto entry_of = [&](const Pair &p) {
      const auto a = new_cell.find(p.first), b = new_cell.find(p.second);
      if (a == new_cell.end() || b == new_cell.end())
        return std::numeric_limits<std::size_t>::max();
      const unsigned int i = m.particles.particle_of_cell[a->second], j = m.particles.particle_of_cell[b->second];
      const auto         first = m.family.neighbours.begin() + static_cast<std::ptrdiff_t>(m.family.offsets[i]);
      const auto         last  = m.family.neighbours.begin() + static_cast<std::ptrdiff_t>(m.family.offsets[i + 1]);
      const auto         found = std::find(first, last, j);
      AssertThrow(found != last, dealii::ExcMessage("remesh: a bond of the old model is not in the new one"));
      return static_cast<std::size_t>(found - m.family.neighbours.begin());
    };
    std::vector<std::size_t> entries;
    for (const auto &p : broken)
      if (const std::size_t b = entry_of(p); b != std::numeric_limits<std::size_t>::max())
        {
          pd::break_bond(model->bonds, b);
          entries.push_back(b);
        }
    for (const auto &p : crack)
      {
        const std::size_t b = entry_of(p);
        AssertThrow(b != std::numeric_limits<std::size_t>::max(), dealii::ExcMessage("remesh: a crack bond was lost"));
        // as the entry (i, j) with i < j
        body->crack_bonds.push_back(m.family.owner(b) < m.family.neighbours[b] ? b : m.reverse[b]);
      }
    body->broken_bonds      = broken_bonds;
    body->dissipated_energy = dissipated_energy;
    body->fracture_work     = fracture_work;
    body->n_pieces          = n_pieces;
    solver->bonds_broken(entries);
    const auto at = vertex_keys();
    hybrid_solver.start_from(
      displacement,
      [&](const dealii::Point<2> &x, const unsigned int k, double &value) {
        const auto v = at.find(Key(x[0], x[1]));
        if (v == at.end() || std::isnan(at_vertex[2 * v->second + k]))
          return false;
        value = at_vertex[2 * v->second + k];
        return true;
      },
      breaking);
    pcout << "    refined: " << n_old << " -> " << tria.n_active_cells() << " cells (" << m.particles.size()
          << " particles, " << m.family.n_entries() / 2 << " bonds), " << hybrid->n_pd_cells() << " PD cells, "
          << hybrid->system().n_unknowns() << " hybrid unknowns, in " << std::setprecision(3) << seconds_since(start)
          << " s" << std::setprecision(6) << std::endl;
  }

  unsigned int
  Simulator::elastic_steps(const std::vector<solvers::LoadStage> &stages)
  {
    // the elastic shortcut (doc/theory.md §12): while no bond has reached s0
    // the small-strain state is linear in the load factor
    const unsigned int first = next_stage;
    if (!scene.loading.elastic_shortcut || !body->breaking || body->broken_bonds > 0 || first >= stages.size())
      return first;
    if (std::any_of(stages.begin(), stages.end(), [](const auto &s) { return s.ramp(); }) || !body->proportional())
      {
        pcout << "  elastic shortcut: not used ("
              << (body->proportional() ? "a ramp raises the load every iteration" :
                                         "the prescribed displacements are not proportional to the load factor")
              << ")\n";
        return first;
      }
    dealii::TimerOutput::Scope t(timer, "elastic shortcut");
    solvers::Parameters        linear = scene.solver;
    linear.method                     = "implicit";
    linear.tolerance                  = 1e-10;
    if (linear.linear_solver == solvers::LinearSolver::gmres_amg)
      linear.linear_solver = solvers::LinearSolver::cg_amg;
    const auto result = solver->linear_response(*body, linear);
    totals.linear_iterations += result.linear_iterations;
    const bool adr = solver->name() == "adr";
    if (adr)
      totals.iterations += result.iterations;
    if (!result.converged)
      {
        pcout << "  elastic shortcut: not used (the response at load factor 1 did not converge, residual "
              << result.residual << ")\n";
        return first;
      }
    std::vector<double> unit;
    solver->elastic_state(1, unit);
    const auto  &m = *model;
    const double ratio =
      pd::largest_stretch_ratio(m.particles, m.family, m.bonds, unit, m.law, m.unbreakable, pd::Kinematics::linearized)
        .first;
    // the steps below the first bond's s0 by a margin, for what the
    // linearisation leaves out (about 1e-3 of the stretch here); with
    // Coupling/Adaptive also below the first switch
    constexpr double margin   = 0.01;
    const double     onset    = ratio > 0 ? 1 / ratio : std::numeric_limits<double>::infinity();
    const double switch_onset = hybrid != nullptr ? hybrid->switch_onset() : std::numeric_limits<double>::infinity();
    unsigned int last         = first;
    while (last < stages.size() && stages[last].factor <= (1 - margin) * std::min(onset, switch_onset))
      ++last;
    pcout << "  elastic shortcut: the response at load factor 1 in " << result.seconds << " s ("
          << result.linear_iterations << " linear iterations"
          << (adr ? ", then " + std::to_string(result.iterations) + " ADR iterations" : std::string()) << ")"
          << "; the first bond reaches s0 at load factor " << onset << "; ";
    if (std::isfinite(switch_onset))
      {
        pcout << "the first cell switches to PD at load factor " << switch_onset << "; ";
        summary.set("elastic_switch_load_factor", switch_onset);
      }
    if (last > first)
      pcout << "steps " << first + 1 << "-" << last << " are its scaled states\n";
    else
      pcout << "no step lies below it\n";
    summary.set("elastic_onset_load_factor", onset);
    summary.set("elastic_shortcut_steps", last - first);
    return last;
  }

  void
  Simulator::record_state(const double factor, const unsigned int iterations, const bool equilibrium)
  {
    if (equilibrium)
      track_switch_indicator(factor);
    std::vector<double>      row{double(history.rows.size() + 1), factor, double(iterations), double(equilibrium)};
    const postprocess::State state{*body, displacement, factor, solver.get()};
    for (const auto &p : postprocessors)
      for (const double v : p->execute(state))
        row.push_back(v);
    if (hybrid != nullptr)
      row.push_back(hybrid->n_pd_cells());
    if (scene.coupling.adaptive)
      row.push_back(model->particles.size());
    history.rows.push_back(row);
  }

  void
  Simulator::release_solver()
  {
    // the field transfer and the outputs read the model and the snapshot,
    // not the solver: its copy of the bonds goes before their buffers come
    // (benchmarks/memory); the hybrid's solver holds the FE side they show
    if (hybrid == nullptr)
      solver.reset();
  }

  void
  Simulator::make_node_averaging()
  {
    // PD fields to the vertices (doc/theory.md §8), built when first needed:
    // by the field transfer or a frame (benchmarks/memory)
    if (vector_averaging == nullptr)
      {
        vector_averaging = std::make_unique<coupling::NodeAveraging>(tria, 2);
        scalar_averaging = std::make_unique<coupling::NodeAveraging>(tria, 1);
      }
  }

  void
  Simulator::take_snapshot()
  {
    auto &s             = snapshot;
    s.displacement      = displacement;
    s.load              = body->load;
    s.solver_state      = solver->saved_state();
    s.crack_bonds       = body->crack_bonds;
    s.broken_bonds      = body->broken_bonds;
    s.dissipated_energy = body->dissipated_energy;
    s.fracture_work     = body->fracture_work;
    s.n_pieces          = body->n_pieces;
    s.next_stage        = next_stage;
    s.iterations        = totals.iterations;
    s.linear_iterations = totals.linear_iterations;
    s.bond_evaluations  = totals.bond_evaluations;
    s.history           = history;
    s.frames            = frames;
    s.pending_maps      = pending_maps;
    s.last_frame_step   = last_frame_step;
    s.switch_indicator  = switch_indicator;
    s.n_particles       = model->particles.size();
    s.n_entries         = static_cast<unsigned int>(model->family.n_entries());
    s.model             = model_digest();
    s.refinements       = refinements;
    s.kappa             = model->bonds.kappa;
    s.broken_entries.clear();
    const auto &intact = model->bonds.intact;
    for (std::size_t b = 0; b < intact.size(); ++b)
      if (!intact[b])
        s.broken_entries.push_back(b);
  }

  void
  Simulator::compare_fields()
  {
    dealii::TimerOutput::Scope t(timer, "field transfer");
    if (scene.peridynamics.enabled)
      {
        make_node_averaging();
        pd_nodal_displacement = vector_averaging->average(displacement, model->particles);
        pd_nodal_damage =
          scalar_averaging->average(pd::damage(model->particles, model->family, model->bonds), model->particles);
      }
    if (scene.peridynamics.enabled && scene.fe_reference.enabled)
      {
        fe_at_particles = coupling::fe_to_particles(fe_solver->mapping(), fe_solver->dof_handler(),
                                                    fe_solver->solution(), model->particles);
        // the PD solution of a pure-traction problem has no rigid motion;
        // give the FE field the same gauge
        if (scene.loads.pure_traction())
          {
            fe_rigid_motion = pd::rigid_motion(model->particles, fe_at_particles);
            pd::remove_rigid_motion(model->particles, fe_at_particles);
          }
        const double error = coupling::relative_l2_difference(model->particles, displacement, fe_at_particles);
        pcout << "  PD vs FE: relative L2 error of u (rigid motion removed) " << error << "\n";
        summary.set("error_u_rel_l2", error);
      }

    const auto &post = scene.postprocessing;
    if (post.stress_points.empty())
      return;
    std::vector<double> fe_ratio, pd_ratio;
    for (const auto &p : post.stress_points)
      {
        if (scene.fe_reference.enabled)
          fe_ratio.push_back(fe::stress_at_point(fe_solver->mapping(), fe_solver->dof_handler(), fe_solver->solution(),
                                                 scene.material, p)[1][1] /
                             post.nominal_stress);
        if (scene.peridynamics.enabled)
          pd_ratio.push_back(fe::stress_at_point(vector_averaging->mapping(), vector_averaging->dof_handler(),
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
      }
    if (!pd_ratio.empty())
      {
        summary.set("stress_concentration_pd", mean(pd_ratio));
        summary.set("stress_concentration_pd_points", pd_ratio);
      }
    // each point on its own line: the mean of two points on either side of a hole hides an asymmetry
    for (std::size_t k = 0; k < post.stress_points.size(); ++k)
      pcout << "  stress concentration sigma_yy/sigma at " << scene::point_text(post.stress_points[k]) << ":"
            << (fe_ratio.empty() ? "" : " FE " + scene::to_text(fe_ratio[k]))
            << (pd_ratio.empty() ? "" : std::string(fe_ratio.empty() ? "" : ",") + " PD " + scene::to_text(pd_ratio[k]))
            << "\n";
    if (post.stress_points.size() > 1)
      pcout << "  stress concentration sigma_yy/sigma, mean of the points:"
            << (fe_ratio.empty() ? "" : " FE " + scene::to_text(mean(fe_ratio)))
            << (pd_ratio.empty() ? "" :
                                   std::string(fe_ratio.empty() ? "" : ",") + " PD " + scene::to_text(mean(pd_ratio)))
            << "\n";
  }

  void
  Simulator::write_summary()
  {
    summary.set("status", enum_name(status));
    summary.set("exit_reason", exit_reason);
    // the mesh, the model and the hybrid as they are at the end, however the
    // run ended: switches and Coupling/Refinement levels change them after the set-up
    summary.set("n_cells", tria.n_active_cells());
    if (hybrid != nullptr)
      {
        summary.set("pd_cells", hybrid->n_pd_cells());
        summary.set("fe_cells", static_cast<unsigned int>(tria.n_active_cells() - hybrid->n_pd_cells()));
        summary.set("ghost_particles", hybrid->system().n_ghosts());
        summary.set("hybrid_unknowns", hybrid->system().n_unknowns());
      }
    if (model)
      {
        summary.set("n_particles", model->particles.size());
        summary.set("n_bonds", static_cast<unsigned long>(model->family.n_entries() / 2));
        const auto &r = totals;
        summary.set("iterations", r.iterations);
        summary.set("linear_iterations", r.linear_iterations);
        summary.set("residual", r.last.residual);
        summary.set("solver_setup_seconds", r.setup_seconds);
        summary.set("solver_solve_seconds", r.solve_seconds);
        // a rate of the force kernel: only a solver that evaluates it (ADR) has one
        if (r.bond_evaluations > 0 && r.solve_seconds > 0)
          summary.set("bond_evaluations_per_second", r.bond_evaluations / r.solve_seconds);
        summary.set("load_steps", static_cast<unsigned int>(history.rows.size()));
        double carried = 0, last_factor = 0; // the largest load factor in equilibrium
        for (const auto &row : history.rows)
          {
            if (row[3] > 0)
              carried = std::max(carried, row[1]);
            last_factor = row[1];
          }
        summary.set("final_load_factor", last_factor);
        summary.set("largest_equilibrium_load_factor", carried);
        summary.set("specimen_failed", status == Status::specimen_failed);
        if (status == Status::specimen_failed)
          summary.set("specimen_failure", exit_reason);
        if (!history.rows.empty())
          {
            const postprocess::State last{*body, displacement, last_factor};
            for (const auto &p : postprocessors)
              p->summarize(history, last, summary);
          }
      }
    // converged: the run reached what it was asked for (a failed specimen is a result)
    summary.set("converged", status == Status::done || status == Status::specimen_failed);
    if (status == Status::stopped)
      summary.set("stopped_by", stop_signal_name().empty() ? std::string("--stop-after") : stop_signal_name());
    if (status == Status::numerical_failure || status == Status::internal_error)
      summary.set("failure", exit_reason);
    summary.set("threads", dealii::MultithreadInfo::n_threads());
    summary.set("ranks", dealii::Utilities::MPI::n_mpi_processes(communicator));
    summary.set("wall_seconds", seconds_since(start));
    io::write_atomically(scene.output.directory + "/summary.json", [&](std::ostream &out) { out << summary.str(); });
  }
} // namespace pdfe::simulator
