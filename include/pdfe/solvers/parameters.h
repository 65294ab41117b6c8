#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/scene/entries.h>

#include <string>

namespace pdfe::solvers
{
  /// The linear solver of the implicit method.
  enum class LinearSolver
  {
    cg_amg,   ///< conjugate gradients, smoothed-aggregation AMG (Trilinos ML)
    direct,   ///< supernodal sparse Cholesky (CHOLMOD); the hybrid's: UMFPACK
    gmres_amg ///< GMRES, AMG (Trilinos ML): the hybrid's non-symmetric matrix only
  };

  /// The fictitious diagonal density lambda of ADR (doc/theory.md §5).
  enum class FictitiousDensity
  {
    gershgorin, ///< per particle, from the Gershgorin bound of the stiffness
    paper       ///< global (19): 1/4 pi delta^2 t c0 / dx_r
  };

  /// How ADR's particles are cut into the ranks' ranges under mpirun (doc/theory.md §18.6).
  enum class Partition
  {
    even,  ///< as even as blocks of 256 particles allow
    random ///< at random multiples of 256 (a test of partition independence)
  };

  /// The quasi-static solver (subsection "Solver").
  struct Parameters
  {
    std::string       method         = "adr";  ///< a registered solver (solvers::SolverRegistry)
    double            tolerance      = 1e-6;   ///< ||F|| / ||F_ext|| (ADR), ||f - K u|| / ||f|| (CG)
    unsigned int      max_iterations = 200000; ///< ADR iterations
    FictitiousDensity density        = FictitiousDensity::gershgorin; ///< ADR's fictitious density
    LinearSolver      linear_solver  = LinearSolver::cg_amg;          ///< the implicit solver's linear solver
    Partition         partition      = Partition::even;               ///< how the particles are shared over the ranks
    unsigned int      partition_seed = 1;                             ///< the seed of Partition = random

    /// Declares the entries of the subsection Solver.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Solver.
    void
    parse_parameters(scene::Entries &entries);
  };

  /// The load protocol (subsection "Loading").
  struct Loading
  {
    std::string  protocol         = "once"; ///< a registered load protocol (solvers::LoadProtocolRegistry)
    unsigned int steps            = 10;     ///< Loading/Load steps
    double       final_factor     = 1;      ///< Loading/Final load factor
    double       ramp_rate        = 1e-4;   ///< load factor per ADR iteration
    unsigned int bonds_per_solve  = 10;     ///< implicit: 0 = every bond above s0
    unsigned int max_resolves     = 10000;  ///< re-equilibrations per load step
    bool         elastic_shortcut = false;  ///< scale one linear solve up to the first bond's s0 (doc/theory.md §12)

    /// Declares the entries of the subsection Loading.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @p method: the solver, which must support the protocol's stages
    void
    parse_parameters(scene::Entries &entries, const std::string &method);
  };
} // namespace pdfe::solvers

PDFE_ENUM_NAMES(pdfe::solvers::Partition, {pdfe::solvers::Partition::even, "even"},
                {pdfe::solvers::Partition::random, "random"})
PDFE_ENUM_NAMES(pdfe::solvers::LinearSolver, {pdfe::solvers::LinearSolver::cg_amg, "cg-amg"},
                {pdfe::solvers::LinearSolver::direct, "direct"}, {pdfe::solvers::LinearSolver::gmres_amg, "gmres-amg"})
PDFE_ENUM_NAMES(pdfe::solvers::FictitiousDensity, {pdfe::solvers::FictitiousDensity::gershgorin, "gershgorin"},
                {pdfe::solvers::FictitiousDensity::paper, "paper"})
