#pragma once

#include <pdfe/coupling/field_transfer.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/io/json.h>
#include <pdfe/pd/model.h>
#include <pdfe/scene/scene.h>
#include <pdfe/solvers/solver.h>

#include <deal.II/base/timer.h>
#include <deal.II/grid/tria.h>

#include <chrono>
#include <iosfwd>
#include <memory>

namespace pdfe::coupling
{
  struct MacroscopicGauge;
  /**
   * Runs one scene: the mesh; the PD model on its barycentres, solved by
   * the quasi-static solver of the scene; the FE reference; the fields between them; outputs and summary.json.
   * Only what the scene asks for is built. Every input check happens before
   * the first file is written.
   */
  class Simulation
  {
  public:
    Simulation(const scene::Scene &scene, std::ostream &log);

    /**
     * @return 0 when done, 1 on a numerical failure (non-finite values, no
     * convergence): the summary is written in both cases.
     * Throws InputError on bad input, before anything is written.
     */
    int
    run();

  private:
    void
    make_mesh();
    void
    setup_peridynamics();
    void
    solve_fe_reference();
    void
    solve_peridynamics();
    /// A load protocol (steps, ramp, or breaking at once): see simulation_protocol.cc.
    void
    run_protocol();
    /// One row of the load history at load factor @p factor.
    void
    record_state(double factor, unsigned int iterations);
    /// A field frame and the damage maps due at the last recorded state.
    void
    write_frame(bool last);
    void
    write_protocol_outputs();
    void
    compare_fields();
    void
    output_results() const;
    void
    output_edge_profiles() const;
    void
    write_summary(bool converged);

    const scene::Scene                          &scene;
    std::ostream                                &log;
    const std::chrono::steady_clock::time_point start;
    dealii::TimerOutput                          timer;
    dealii::Triangulation<2>                     tria;

    // peridynamics
    std::unique_ptr<pd::Model> model;
    std::vector<double>        displacement;
    std::string                solver_name;  ///< Solver/Method
    solvers::Result            solve_result;

    // load protocol and fracture
    struct State
    {
      unsigned int step = 0;
      double       load_factor = 0;
      unsigned int iterations  = 0;  ///< solver iterations so far (ADR) or solves (implicit)
      std::size_t  broken_bonds = 0;  ///< broken in loading (pre-cracks not counted)
      double       dissipated_energy = 0;  ///< [J]
      double       max_damage = 0;
      double       strain = 0, stress = 0;  ///< (27)-(28)
      unsigned int pieces = 1;
      double       tip_x = 0, tip_y = 0;  ///< the damaged particle farthest from the crack origin
      double       crack_x_min = 0, crack_x_max = 0;  ///< x extent of the particles with D >= 1/2
      bool         equilibrium = true;    ///< false: the state in which the specimen failed
      double       crack_deviation = 0;   ///< (26), when the expected line is given
    };
    std::vector<State>         history;
    std::size_t                broken_bonds      = 0;
    double                     dissipated_energy = 0;  ///< at breaking [J]
    double                     fracture_work     = 0;  ///< at the critical stretch [J]
    bool                       specimen_failed   = false;  ///< broke into free, loaded pieces
    std::string                specimen_failure;          ///< how
    std::shared_ptr<const MacroscopicGauge> gauge; ///< of (27)-(28)
    unsigned int               last_frame_step = 0;
    std::string                stop_signal;               ///< the signal that stopped the run
    std::vector<std::pair<double, std::string>> frames;    ///< load factor, file
    std::vector<double>        pending_maps;              ///< damage-map load factors not reached yet

    // FE reference and comparison
    std::unique_ptr<fe::ElasticitySolver> fe_solver;
    std::vector<double>                   fe_at_particles;  ///< rigid motion of the PD gauge
    pd::RigidMotion                       fe_rigid_motion;  ///< removed from the FE field
    std::unique_ptr<NodeAveraging>        vector_averaging;
    std::unique_ptr<NodeAveraging>        scalar_averaging;
    dealii::Vector<double>                pd_nodal_displacement;
    dealii::Vector<double>                pd_nodal_damage;

    io::JsonObject summary;
    std::string    failure;
  };
} // namespace pdfe::coupling
