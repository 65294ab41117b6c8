#include <pdfe/solvers/adr.h>
#include <pdfe/solvers/implicit.h>
#include <pdfe/solvers/solver.h>

#include <stdexcept>

namespace pdfe::solvers
{
  std::unique_ptr<QuasiStaticSolver>
  make_solver(const pd::Model &model, const Parameters &parameters)
  {
    switch (parameters.method)
      {
        case Method::adr:
          return std::make_unique<AdrSolver>(model.particles, model.family, model.bonds,
                                             parameters, model.peak_micromodulus);
        case Method::implicit:
          return std::make_unique<ImplicitSolver>(model.particles, model.family, model.bonds,
                                                  parameters);
      }
    throw std::logic_error("make_solver: unknown method");
  }
} // namespace pdfe::solvers
