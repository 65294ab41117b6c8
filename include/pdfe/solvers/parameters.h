#pragma once

#include <pdfe/scene/entries.h>

#include <string>

namespace pdfe::solvers
{
  /// How the quasi-static equilibrium is found.
  enum class Method
  {
    adr,      ///< adaptive dynamic relaxation (SPEC §5): nonlinear bonds, explicit
    implicit  ///< one linear solve of the small-displacement stiffness (SPEC §6)
  };

  /// The linear solver of the implicit method.
  enum class LinearSolver
  {
    cg_amg,  ///< conjugate gradients, smoothed-aggregation AMG (Trilinos ML)
    direct   ///< supernodal sparse Cholesky (CHOLMOD)
  };

  /// The fictitious diagonal density lambda of ADR (SPEC §5).
  enum class FictitiousDensity
  {
    gershgorin,  ///< per particle, from the Gershgorin bound of the stiffness
    paper        ///< global (19): 1/4 pi delta^2 t c0 / dx_r
  };

  /// "adr|implicit" and "cg-amg|direct", for Patterns::Selection.
  std::string
  method_names();
  std::string
  linear_solver_names();
  std::string
  name(Method method);
  std::string
  name(LinearSolver solver);

  /// The quasi-static solver (subsection "Solver").
  struct Parameters
  {
    Method            method             = Method::adr;
    double            tolerance          = 1e-6;    ///< ||F|| / ||F_ext|| (ADR), ||f - K u|| / ||f|| (CG)
    unsigned int      max_iterations     = 200000;  ///< ADR iterations
    FictitiousDensity density            = FictitiousDensity::gershgorin;
    unsigned int      progress_interval  = 2000;  ///< iterations between progress lines; 0 = none
    LinearSolver      linear_solver      = LinearSolver::cg_amg;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(scene::Entries &entries);
  };

  /// How the load is applied (SPEC §5 loading protocols).
  enum class Protocol
  {
    once,   ///< the final load at once (ADR: bonds break every iteration)
    steps,  ///< load steps: converge, break, re-equilibrate until none break, raise
    ramp    ///< ADR: the load factor grows by a fixed rate every iteration (the paper's)
  };

  /// The load protocol (subsection "Loading").
  struct Loading
  {
    Protocol     protocol        = Protocol::once;
    unsigned int steps           = 10;
    double       final_factor    = 1;
    double       ramp_rate       = 1e-4;  ///< load factor per ADR iteration
    unsigned int bonds_per_solve = 10;    ///< implicit: 0 = every bond above s0
    unsigned int max_resolves    = 10000; ///< re-equilibrations per load step

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @p method: ramp needs ADR
    void
    parse_parameters(scene::Entries &entries, Method method);
  };
} // namespace pdfe::solvers
