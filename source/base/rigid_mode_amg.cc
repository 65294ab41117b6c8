// ML's near null space for plane elasticity, shared by the implicit PD
// solver (doc/theory.md §6) and the FE reference (§7).
#include <pdfe/base/rigid_mode_amg.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include <memory>

namespace pdfe
{
  void
  initialize_rigid_mode_amg(dealii::TrilinosWrappers::PreconditionAMG &amg, const Epetra_RowMatrix &matrix,
                            const dealii::TrilinosWrappers::PreconditionAMG::AdditionalData &data,
                            const std::vector<double>                                       &positions)
  {
    const std::size_t n = positions.size();
    AssertDimension(n, static_cast<std::size_t>(matrix.NumMyRows()));
    // column-major, as ML reads "null space: vectors"; alive until ML has
    // built its hierarchy in initialize()
    std::vector<double> modes(3 * n, 0.);
    for (std::size_t k = 0; k < n / 2; ++k)
      {
        modes[2 * k]             = 1;
        modes[n + 2 * k + 1]     = 1;
        modes[2 * n + 2 * k]     = -positions[2 * k + 1];
        modes[2 * n + 2 * k + 1] = positions[2 * k];
      }
    Teuchos::ParameterList                                    ml;
    std::unique_ptr<Epetra_MultiVector>                       unused_modes;
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData settings = data;
    settings.constant_modes.clear();
    settings.set_parameters(ml, unused_modes, matrix);
    ml.set("PDE equations", 2);
    ml.set("null space: type", "pre-computed");
    ml.set("null space: dimension", 3);
    ml.set("null space: vectors", modes.data());
    amg.initialize(matrix, ml);
  }
} // namespace pdfe
