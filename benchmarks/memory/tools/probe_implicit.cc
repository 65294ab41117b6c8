// The implicit solver's memory step by step (measured RSS growth and the
// transient peak of each step), on the model of benchmarks/memory/square.prm.
//   probe_implicit N M (N x N cells, horizon factor M; taskset -c 0)
#include <pdfe/base/rigid_mode_amg.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/particles.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_vector.h>

#include <malloc.h>
#include <cstdio>
#include <fstream>
#include <string>

using namespace pdfe;

static double
status_kib(const char *field)
{
  std::ifstream in("/proc/self/status");
  std::string   line;
  while (std::getline(in, line))
    if (line.rfind(std::string(field) + ":", 0) == 0)
      return std::stod(line.substr(std::string(field).size() + 1));
  return 0;
}
static double
rss()
{
  malloc_trim(0);
  return status_kib("VmRSS") * 1024;
}
static void
reset_hwm()
{
  std::ofstream("/proc/self/clear_refs") << "5";
}
static double
hwm()
{
  return status_kib("VmHWM") * 1024;
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int                       side = argc > 1 ? std::stoi(argv[1]) : 1000;
  const double                             m    = argc > 2 ? std::stod(argv[2]) : 3;
  dealii::Triangulation<2>                 tria;
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {side, side}, dealii::Point<2>(0, 0), dealii::Point<2>(1, 1),
                                                    true);
  dealii::GridTools::distort_random(0.25, tria, true, 1);
  const pd::Particles    particles = pd::make_particles(tria, 1e-3);
  const double           n         = particles.size();
  const double           delta     = m * particles.reference_spacing();
  pd::Family             family    = pd::build_family(particles, delta);
  const pd::Micromodulus c("huang", 30e9, 1e-3, delta);
  pd::Bonds              bonds = pd::make_bonds(particles, family, c, pd::PartialVolume::paper);
  double                 r     = rss();
  auto                   step  = [&](const char *what) {
    const double peak = hwm(), now = rss();
    std::printf("%-40s RSS +%8.1f MiB = %7.1f B/particle, transient peak +%7.1f B/particle above the step's start\n",
                                   what, (now - r) / 1048576, (now - r) / n, (peak - r) / n);
    r = now;
    reset_hwm();
  };
  reset_hwm();
  solvers::Parameters prm;
  prm.method = "implicit";
  solvers::ImplicitSolver solver(particles, family, bonds, prm);
  step("ImplicitSolver (its reverse entries)");
  const std::vector<double> w = solver.pair_stiffness();
  step("pair stiffness w");
  // three pinned degrees of freedom (as rigid_motion_pins), a load on every particle
  std::vector<std::uint8_t> held(2 * particles.size(), 0);
  held[0] = held[1]                    = 1;
  held[2 * (particles.size() - 1) + 1] = 1;
  std::vector<double> values(held.size(), 0.), force(held.size());
  for (std::size_t d = 0; d < force.size(); ++d)
    force[d] = particles.volume[d / 2] * (d % 2 ? 1e6 : -1e6) * (particles.position[d] - 0.5);
  step("held, values, force");
  solvers::StiffnessRows rows = solver.assemble(held, values, force);
  std::printf("matrix: %zu rows, %zu entries (%.2f per particle)\n", rows.n_rows(), rows.values.size(),
              rows.values.size() / n);
  step("StiffnessRows (assemble)");
  auto matrix = solvers::ImplicitSolver::to_epetra(rows);
  step("Epetra_CrsMatrix (to_epetra)");
  dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic              = true;
  data.smoother_sweeps       = 2;
  data.aggregation_threshold = 1e-4;
  dealii::TrilinosWrappers::PreconditionAMG amg;
  initialize_rigid_mode_amg(amg, *matrix, data, particles.position);
  step("AMG (ML, rigid modes)");
  const dealii::IndexSet                all = dealii::complete_index_set(rows.n_rows());
  dealii::TrilinosWrappers::MPI::Vector rhs(all, MPI_COMM_SELF), du(all, MPI_COMM_SELF);
  for (std::size_t d = 0; d < rows.n_rows(); ++d)
    rhs[d] = rows.rhs[d];
  dealii::SolverControl              control(2000, 0.5 * rhs.l2_norm());
  dealii::TrilinosWrappers::SolverCG cg(control);
  cg.solve(*matrix, du, rhs, amg);
  std::printf("CG: %u iterations\n", control.last_step());
  step("CG vectors and solve");
  return 0;
}
