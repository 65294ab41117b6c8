#pragma once

#include <deal.II/fe/fe_values.h>

#include <memory>

namespace pdfe::fe
{
  /**
   * @p values on @p cell, the same for any number of threads. With one
   * thread, and only then, deal.II's FEValues reuses the previous cell's
   * Jacobians on a translated cell (CellSimilarity, with MappingQ(1)), which
   * changes the last bits; such a cell is computed again with a fresh
   * FEValues (doc/theory.md §15).
   */
  template <typename Cell>
  void
  reinit_afresh(std::unique_ptr<dealii::FEValues<2>> &values, const Cell &cell)
  {
    values->reinit(cell);
    if (const auto similarity = values->get_cell_similarity();
        similarity == dealii::CellSimilarity::translation || similarity == dealii::CellSimilarity::inverted_translation)
      {
        values = std::make_unique<dealii::FEValues<2>>(values->get_mapping(), values->get_fe(),
                                                       values->get_quadrature(), values->get_update_flags());
        values->reinit(cell);
      }
  }
} // namespace pdfe::fe
