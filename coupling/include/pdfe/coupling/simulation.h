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
