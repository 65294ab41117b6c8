#include <pdfe/solvers/implicit.h>
#include <pdfe/solvers/solver.h>

namespace pdfe::solvers
{
  Result
  QuasiStaticSolver::linear_response(const pd::LoadedBody &body, const Parameters &linear)
  {
    const auto &m = body.model;
    unit_response.assign(2 * m.particles.size(), 0.);
    return ImplicitSolver(m.particles, m.family, m.bonds, linear)
      .solve(body.load, {m.constraints.dofs(), body.held_values(1)}, body.free_body, unit_response, nullptr);
  }

  void
  QuasiStaticSolver::elastic_state(const double factor, std::vector<double> &u)
  {
    u.resize(unit_response.size());
    for (std::size_t k = 0; k < u.size(); ++k)
      u[k] = factor * unit_response[k];
  }

  void
  QuasiStaticSolver::scale_state(const double ratio, std::vector<double> &u)
  {
    for (double &v : u)
      v *= ratio;
  }

  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters, const Loading &loading)
  {
    return SolverRegistry::create(parameters.method, model, parameters, loading);
  }
} // namespace pdfe::solvers

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::solvers::QuasiStaticSolver, const pdfe::pd::Model &,
                                         const pdfe::solvers::Parameters &, const pdfe::solvers::Loading &>)
