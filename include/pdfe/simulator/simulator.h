#pragma once

#include <pdfe/coupling/field_transfer.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/io/json.h>
#include <pdfe/io/manifest.h>
#include <pdfe/io/tables.h>
#include <pdfe/pd/loaded_body.h>
#include <pdfe/pd/model.h>
#include <pdfe/postprocess/interface.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/solver.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/grid/cell_id.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <chrono>
#include <functional>
#include <iosfwd>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace pdfe::coupling
{
  class HybridSolver;
}

namespace pdfe::simulator
{
  /// How a run ended (summary.json `status`).
  enum class Status
  {
    done,              ///< exit 0
    specimen_failed,   ///< exit 0: a fracture test that ended with the specimen broken
    numerical_failure, ///< exit 1: no convergence, divergence, a singular system
    internal_error,    ///< exit 1: a bug or a failure of the machine (a full disk)
    stopped            ///< exit 3: SIGINT or SIGTERM
  };

  /**
   * The entries a restart may change (`pdfe --restart`, doc/theory.md §13):
   * where the run writes, how often it reports progress and how often it
   * saves its state, none of which the state depends on. A restart with any
   * other entry changed is refused.
   */
  inline constexpr std::array<const char *, 3> entries_a_restart_may_change = {"Output/Directory",
                                                                               "Output/Progress interval",
                                                                               "Output/Checkpoint every"};

  /**
   * Runs one scene, in the steps of run(): the mesh; the PD model on its
   * barycentres; the output folder; the FE reference; the load protocol,
   * one stage after another, each recorded by the postprocessors; the fields
   * between PD and FE. Only what the scene asks for is built. Every input
   * check happens before the first file is written, and every end of a run
   * (done, specimen failed, numerical failure, internal error, a stop
   * request in any phase, with a StopSignalGuard alive) writes the same complete set: summary.json with
   * its status, the load history so far, the fields and fields.pvd listing
   * every frame, the final damage map and parameters.prm.
   */
  class Simulator
  {
  public:
    /**
     * @param communicator the processes of the run (one, until the
     *   distributed version: see doc/theory.md §18)
     * @param log progress and results; @p err the line that says how a run that did not end well ended
     * @param restart a folder with a checkpoint.h5 to continue from (empty: start anew); the run
     *   writes into the scene's Output/Directory, this folder or a new one
     * @param stop_after stop as a stop request would after this load step of the load protocol (0: never;
     *   on a restart, a step after the checkpoint's)
     */
    Simulator(const scene::Scene &scene, MPI_Comm communicator, std::ostream &log, std::ostream &err,
              const std::string &restart = "", unsigned int stop_after = 0);
    ~Simulator();
    Simulator(const Simulator &) = delete;
    Simulator &
    operator=(const Simulator &) = delete;

    /// @return the exit status: 0 done or specimen failed, 1 numerical failure or internal error, 3 stopped.
    int
    run();

  private:
    void
    make_mesh();
    /// The checks of the scene that need the mesh (source/simulator/checks.cc); sets edge_profiles.
    void
    check_scene_on_mesh();
    /// The model and its solver, logged; @p initial_pd as for coupling::HybridSolver (a restart's PD cells).
    void
    setup_peridynamics(const std::vector<std::uint8_t> &initial_pd = {});
    /**
     * The model, the loaded body, the solver, the postprocessors and the
     * node averaging on the mesh as it is; @p model_log receives the model's
     * lines.
     */
    void
    build_model(const std::vector<std::uint8_t> &initial_pd, std::ostream &model_log);
    /**
     * The hybrid: every bond a pre-crack cut joins two PD particles (an FE
     * cell has no bonds to cut, doc/theory.md §17.6). A fixed PD region that
     * leaves a pre-crack is bad input; with Coupling/Adaptive the cells
     * around the pre-cracks start PD, and a cut bond of an FE cell is an
     * internal error.
     */
    void
    check_pre_cracks_in_pd() const;
    /// The PD solver of Solver/Method on the model (not the hybrid's); ADR shared over the ranks (doc/theory.md §18.6).
    std::unique_ptr<solvers::QuasiStaticSolver>
    make_pd_solver() const;

    // Coupling/Refinement levels (doc/theory.md §17.10)
    /// The times @p cell was refined since the mesh was built.
    unsigned int
    refinements_of(dealii::Triangulation<2>::cell_iterator cell) const;
    /// Per active cell: refined Coupling/Refinement levels times (empty without refinement).
    std::vector<std::uint8_t>
    resolved_cells() const;
    /// Refines the cells @p ids once (recorded for a restart).
    void
    refine_once(const std::vector<dealii::CellId> &ids);
    /// The cells near the pre-cracks refined, before the model: a pre-crack must cut bonds.
    void
    refine_near_pre_cracks();
    /// The hybrid's refinement() carried out, and the model and hybrid made anew on the refined mesh with the state.
    void
    remesh();
    /// A restart: the checkpoint's refinements (snapshot) replayed; its PD cells (with Adaptive) to @p pd.
    void
    replay_refinements(std::vector<std::uint8_t> &pd);
    /**
     * A restart: checkpoint.h5 of the restart folder read whole and checked
     * (its checksum, the scene entries it was made with, --stop-after) into
     * snapshot, before anything else is built. InputError on one line.
     */
    void
    read_checkpoint_file();
    /// A restart: the model, the solver and the run's records set to the snapshot read_checkpoint_file() read.
    void
    restore_checkpoint();
    /// The digest of the model's particles (positions, volumes): a changed mesh file changes it.
    std::string
    model_digest() const;
    void
    prepare_output_folder();
    void
    solve_fe_reference();
    void
    run_load_protocol();
    /// The hybrid with fracture: the FE cells at alpha s0 or more (doc/theory.md §17.8) in the state at @p factor.
    void
    track_switch_indicator(double factor);
    /// What track_switch_indicator() found, to the log and the summary.
    void
    report_switch_indicator();
    /// Coupling/Adaptive: the switches of the run, to the log and the summary.
    void
    report_switches();
    /// The largest switching indicator over the equilibrium states.
    struct SwitchIndicator
    {
      double       largest      = -1; ///< max eps_1 / s0 of an FE cell (-1: not evaluated)
      unsigned int cell         = 0;
      double       factor       = 0;  ///< the load factor of that state
      double       first_factor = -1; ///< the first state with a cell at alpha s0
      unsigned int most_cells   = 0;  ///< the most cells at alpha s0 in one state
    } switch_indicator;
    /// The elastic shortcut (doc/theory.md §12): the first stage the solver must run.
    unsigned int
    elastic_steps(const std::vector<solvers::LoadStage> &stages);
    /// One row of the load history.
    void
    record_state(double factor, unsigned int iterations, bool equilibrium);
    /// A field frame and the damage maps due at the last recorded state.
    void
    write_frame(bool last);
    /// write_frame() on the writer.
    void
    write_frame_files(bool last);
    /// Whether this rank writes the run's files and messages (rank 0 of the communicator).
    bool
    writer() const;
    /**
     * Runs @p write on the writer only; what it throws is thrown on every
     * rank (an InputError as one, anything else as a std::runtime_error with
     * its message). Collective.
     */
    void
    on_writer(const std::function<void()> &write) const;
    void
    compare_fields();
    /// Every result file, on the writer; then every rank has its status (collective).
    void
    write_results();
    void
    write_result_files();
    /// The time of each part of the run, the largest first, with its share of the wall time.
    void
    print_timing();
    void
    write_fields() const;
    void
    write_edge_profiles() const;
    void
    write_damage_map(const std::string &tag) const;
    void
    write_summary();
    /// checkpoint.h5: the state after the last completed load stage (on the writer; collective).
    void
    write_checkpoint() const;
    void
    write_checkpoint_file() const;

    const scene::Scene                         &scene;
    const MPI_Comm                              communicator;
    dealii::ConditionalOStream                  pcout; ///< progress, on rank 0
    std::ostream                               &err;
    int                                         folder_lock = -1; ///< the locked .pdfe.lock, open while the run lasts
    std::unique_ptr<io::Manifest>               manifest;         ///< what the run writes in its folder (the writer's)
    std::vector<mesh::BoundarySelector>         edge_profiles;    ///< of Output/Edge profiles, those on this mesh
    const std::string                           restart_folder;
    const unsigned int                          stop_after;
    const std::chrono::steady_clock::time_point start;
    dealii::TimerOutput                         timer;
    dealii::Triangulation<2>                    tria;
    /// the PD parameters of the model (with Coupling/Refinement levels: the horizon of the refined cells)
    pd::Parameters                           pd_parameters;
    std::set<dealii::CellId>                 initial_cells; ///< the active cells of the mesh as built
    std::vector<std::vector<dealii::CellId>> refinements;   ///< the cells refined, per refinement

    // peridynamics and its load protocol
    std::unique_ptr<pd::Model>                  model;
    std::unique_ptr<pd::LoadedBody>             body;
    std::unique_ptr<solvers::QuasiStaticSolver> solver;
    /// the solver when it is the PD/FE hybrid's (Coupling/Method = splice), else null
    const coupling::HybridSolver                        *hybrid = nullptr;
    std::vector<std::unique_ptr<postprocess::Interface>> postprocessors;
    std::vector<double>                                  displacement;
    unsigned int                                         next_stage = 0; ///< the first stage not run
    solvers::StageResult                                 totals;         ///< of every stage
    io::Table                                            history;
    std::vector<std::pair<double, std::string>>          frames;       ///< load factor, file
    std::vector<double>                                  pending_maps; ///< damage-map load factors ahead
    unsigned int                                         last_frame_step = 0;
    /// frames of the load history are written (fracture, or more than one stage)
    bool frame_series = false;
    /// the state after the last completed stage, for a checkpoint on a stop request
    struct Snapshot
    {
      std::vector<double>      displacement, load, solver_state;
      std::vector<std::size_t> broken_entries, crack_bonds;
      std::vector<double>      kappa; ///< of softening bonds (empty: brittle)
      std::size_t              broken_bonds      = 0;
      double                   dissipated_energy = 0, fracture_work = 0;
      unsigned int             n_pieces = 1, next_stage = 0, iterations = 0, linear_iterations = 0;
      unsigned int             n_particles = 0, n_entries = 0; ///< of the model it holds (0: no state taken yet)
      std::string              model;                          ///< model_digest() of that model
      std::vector<std::vector<dealii::CellId>>    refinements; ///< the cells refined, per refinement
      double                                      bond_evaluations = 0;
      io::Table                                   history;
      std::vector<std::pair<double, std::string>> frames;
      std::vector<double>                         pending_maps;
      unsigned int                                last_frame_step = 0;
      SwitchIndicator                             switch_indicator;
    };
    Snapshot snapshot;
    void
    take_snapshot();
    /// Frees the solver when the load protocol is over (not the hybrid's).
    void
    release_solver();
    /// Makes vector_averaging and scalar_averaging if they are not there.
    void
    make_node_averaging();

    // FE reference and comparison
    std::unique_ptr<fe::ElasticitySolver>    fe_solver;
    std::vector<double>                      fe_at_particles; ///< in the PD gauge
    pd::RigidMotion                          fe_rigid_motion; ///< removed from the FE field
    std::unique_ptr<coupling::NodeAveraging> vector_averaging;
    std::unique_ptr<coupling::NodeAveraging> scalar_averaging;
    dealii::Vector<double>                   pd_nodal_displacement;
    dealii::Vector<double>                   pd_nodal_damage;

    io::JsonObject summary;
    Status         status = Status::done;
    std::string    exit_reason;                 ///< one line
    std::string    phase        = "the set-up"; ///< what the run is doing, for a stop's exit_reason
    bool           folder_ready = false;        ///< the output folder exists and is ours
  };
} // namespace pdfe::simulator

PDFE_ENUM_NAMES(pdfe::simulator::Status, {pdfe::simulator::Status::done, "done"},
                {pdfe::simulator::Status::specimen_failed, "specimen_failed"},
                {pdfe::simulator::Status::numerical_failure, "numerical_failure"},
                {pdfe::simulator::Status::internal_error, "internal_error"},
                {pdfe::simulator::Status::stopped, "stopped"})
