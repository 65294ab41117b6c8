#include <pdfe/base/exceptions.h>
#include <pdfe/solvers/load_protocol.h>
#include <pdfe/solvers/parameters.h>
#include <pdfe/solvers/solver.h>

namespace pdfe::solvers
{
  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Solver");
    prm.declare_entry("Method", "adr", Patterns::Selection(SolverRegistry::names()),
                      "Quasi-static solver: " + SolverRegistry::descriptions() + ".");
    prm.declare_entry("Tolerance", "1e-6", Patterns::Double(),
                      "Converged when ||F||_2 <= tolerance ||F_ext||_2 (F: total force; "
                      "F_ext: the load, or the reaction under displacement control): ADR "
                      "iterates to it; the implicit solver's CG stops at the same relative "
                      "residual ||f - K u||_2 / ||f||_2.");
    prm.declare_entry("Maximum iterations", "200000", Patterns::Integer(1),
                      "ADR iterations before giving up (exit status 1).");
    prm.declare_entry("Fictitious density", "gershgorin", Patterns::Selection(enum_names<FictitiousDensity>()),
                      "ADR: gershgorin = per particle, safe on irregular meshes; paper = "
                      "the global estimate (19).");
    prm.declare_entry("Linear solver", "cg-amg", Patterns::Selection(enum_names<LinearSolver>()),
                      "Implicit: cg-amg = conjugate gradients with smoothed-aggregation "
                      "multigrid (Trilinos ML; memory ~ the matrix; for large meshes); "
                      "direct = supernodal sparse Cholesky (CHOLMOD; exact; memory grows "
                      "faster than the mesh, for small and medium meshes). The PD/FE hybrid "
                      "(Coupling/Method = splice): direct = UMFPACK, gmres-amg = GMRES with ML "
                      "(its matrix is not symmetric: cg-amg does not apply, gmres-amg is for it only).");
    prm.declare_entry("Partition", "even", Patterns::Selection(enum_names<Partition>()),
                      "Under mpirun, ADR: how the particles, in their Hilbert order, are cut into the "
                      "ranks' ranges, at multiples of 256 particles: even = as even as that allows; random = "
                      "at random multiples (seeded by Partition seed), to show that the results do not "
                      "depend on the partition. Without mpirun: no effect.");
    prm.declare_entry("Partition seed", "1", Patterns::Integer(0, 2147483647), "The seed of Partition = random.");
    prm.leave_subsection();
  }

  void
  Parameters::parse_parameters(scene::Entries &entries)
  {
    entries.enter_subsection("Solver");
    method    = entries.get("Method");
    tolerance = entries.get_double_above("Tolerance", 0);
    if (tolerance >= 1)
      entries.fail("Tolerance", "must be < 1");
    max_iterations = entries.get_integer("Maximum iterations", 1);
    density        = enum_value<FictitiousDensity>(entries.get("Fictitious density"));
    linear_solver  = enum_value<LinearSolver>(entries.get("Linear solver"));
    partition      = enum_value<Partition>(entries.get("Partition"));
    partition_seed = static_cast<unsigned int>(entries.get_integer("Partition seed", 0));
    entries.leave_subsection();
  }

  void
  Loading::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Loading");
    prm.declare_entry("Protocol", "once", Patterns::Selection(LoadProtocolRegistry::names()),
                      LoadProtocolRegistry::descriptions() + ".");
    prm.declare_entry("Load steps", "10", Patterns::Integer(1),
                      "steps: load factors k / N x Final load factor, k = 1 .. N.");
    prm.declare_entry("Final load factor", "1", Patterns::Double(),
                      "The last load factor: tractions and the t of prescribed "
                      "displacements are scaled by it [-], > 0.");
    prm.declare_entry("Ramp rate", "1e-4", Patterns::Double(), "ramp: load factor added per ADR iteration [-], > 0.");
    prm.declare_entry("Bonds per solve", "10", Patterns::Integer(0),
                      "implicit with fracture: bonds broken per re-solve, the most "
                      "over-stretched first (sequentially linear analysis); 0 = every "
                      "bond above s0 (a linear solution far past the strength then "
                      "breaks a wide band at once).");
    prm.declare_entry("Maximum re-solves", "10000", Patterns::Integer(1),
                      "Re-equilibrations after breaking, per load step, before giving up.");
    prm.declare_entry("Elastic shortcut", "false", Patterns::Bool(),
                      "Load steps with fracture: while no bond has reached s0 the small-strain "
                      "state is linear in the load, so one linear solve at load factor 1 gives "
                      "every step below the first bond's critical stretch by scaling "
                      "(doc/theory.md §12); the solver starts at the first step above it.");
    prm.leave_subsection();
  }

  void
  Loading::parse_parameters(scene::Entries &entries, const std::string &method)
  {
    entries.enter_subsection("Loading");
    protocol         = entries.get("Protocol");
    steps            = entries.get_integer("Load steps", 1);
    final_factor     = entries.get_double_above("Final load factor", 0);
    ramp_rate        = entries.get_double_above("Ramp rate", 0);
    bonds_per_solve  = entries.get_integer("Bonds per solve", 0);
    max_resolves     = entries.get_integer("Maximum re-solves", 1);
    elastic_shortcut = entries.get_bool("Elastic shortcut");
    for (const auto &stage : LoadProtocolRegistry::create(protocol, *this)->stages())
      if (stage.ramp() && method != "adr")
        entries.fail("Protocol", "a ramp raises the load every ADR iteration: it needs Solver/Method = adr");
    entries.leave_subsection();
  }
} // namespace pdfe::solvers
