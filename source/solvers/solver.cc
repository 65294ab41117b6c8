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

  Reaction
  pd_reaction(const pd::Model &model, const std::vector<double> &internal_force, const std::vector<double> &load,
              const std::vector<std::uint8_t> &pinned)
  {
    const auto               &c       = model.constraints;
    const auto                n_loads = static_cast<unsigned int>(c.n_loads());
    std::vector<unsigned int> load_of(load.size(), n_loads); // per degree of freedom
    for (std::size_t k = 0; k < c.dofs().size(); ++k)
      load_of[c.dofs()[k]] = c.load_of_dof()[k];
    Reaction r;
    r.supports.assign(n_loads, {{0, 0}});
    for (std::size_t d = 0; d < load.size(); ++d)
      {
        const unsigned int component = d % 2;
        const double       force     = internal_force[d] + load[d]; // on the body, with the support's
        r.add_load(component, load[d]);
        if (load_of[d] < n_loads)
          r.supports[load_of[d]][component] -= force;
        else if (!pinned.empty() && pinned[d])
          r.pins[component] -= force;
        else
          r.residual[component] += force;
      }
    return r;
  }

  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters, const Loading &loading)
  {
    return SolverRegistry::create(parameters.method, model, parameters, loading);
  }
} // namespace pdfe::solvers

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::solvers::QuasiStaticSolver, const pdfe::pd::Model &,
                                         const pdfe::solvers::Parameters &, const pdfe::solvers::Loading &>)
