#include <pdfe/solvers/solver.h>

namespace pdfe::solvers
{
  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters, const Loading &loading)
  {
    return SolverRegistry::create(parameters.method, model, parameters, loading);
  }
} // namespace pdfe::solvers

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::solvers::QuasiStaticSolver, const pdfe::pd::Model &,
                                         const pdfe::solvers::Parameters &, const pdfe::solvers::Loading &>)
