#pragma once

#include <deal.II/lac/trilinos_precondition.h>

#include <Epetra_RowMatrix.h>

#include <vector>

namespace pdfe
{
  /**
   * Smoothed-aggregation AMG (Trilinos ML) for a plane-elasticity operator
   * with the three rigid-body modes as near null space: the translations
   * (1, 0), (0, 1) and the rotation (-y, x) (doc/theory.md §6, §7). The
   * unknowns of @p matrix come in pairs, 2k the x and 2k + 1 the y component
   * at point k, which ML aggregates as 2 x 2 blocks.
   *
   * @param data the ML settings (smoother, threshold, ...); its constant_modes are not used
   * @param positions x_0, y_0, x_1, y_1, ...: point k of unknowns 2k and 2k + 1
   */
  void
  initialize_rigid_mode_amg(dealii::TrilinosWrappers::PreconditionAMG &amg, const Epetra_RowMatrix &matrix,
                            const dealii::TrilinosWrappers::PreconditionAMG::AdditionalData &data,
                            const std::vector<double>                                       &positions);
} // namespace pdfe
