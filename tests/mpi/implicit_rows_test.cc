// U8 in part (doc/theory.md §18.7): the implicit stiffness handed to Epetra
// over the ranks, each rank its contiguous rows with the other ranks'
// columns renumbered after its own, is the serial matrix: the product with
// a vector is the serial product on every owned row.
#include <pdfe/solvers/implicit.h>

#include <deal.II/base/mpi.h>

#include <Epetra_Map.h>
#include <Epetra_Vector.h>
#include <gtest/gtest.h>

#include <random>

TEST(DistributedImplicitRows, EpetraRowsOfTheRanksMultiplyAsTheSerialRows)
{
  // a random symmetric pattern over 2 x 301 unknowns, sorted columns, coupling far rows
  const std::size_t                          n = 602;
  pdfe::solvers::StiffnessRows               rows;
  std::mt19937                               random(7);
  std::uniform_int_distribution<std::size_t> column(0, n - 1);
  std::uniform_real_distribution<double>     value(-1, 1);
  rows.offsets.push_back(0);
  for (std::size_t d = 0; d < n; ++d)
    {
      std::vector<unsigned int> row{static_cast<unsigned int>(d)};
      for (int k = 0; k < 6; ++k)
        row.push_back(static_cast<unsigned int>(column(random)));
      std::sort(row.begin(), row.end());
      row.erase(std::unique(row.begin(), row.end()), row.end());
      for (const auto c : row)
        {
          rows.columns.push_back(c);
          rows.values.push_back(value(random));
        }
      rows.offsets.push_back(rows.columns.size());
    }
  rows.rhs.assign(n, 0.);
  std::vector<double> x(n);
  for (auto &v : x)
    v = value(random);

  const MPI_Comm     world = MPI_COMM_WORLD;
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(world);
  const std::size_t  first = 2 * (n / 2 * rank / ranks), last = 2 * (n / 2 * (rank + 1) / ranks);
  const auto         matrix = pdfe::solvers::ImplicitSolver::to_epetra(rows, first, last, world);
  ASSERT_EQ(static_cast<std::size_t>(matrix->NumMyRows()), last - first);
  ASSERT_EQ(static_cast<std::size_t>(matrix->NumGlobalNonzeros()), rows.values.size());

  Epetra_Vector in(matrix->DomainMap()), out(matrix->RangeMap());
  for (std::size_t d = first; d < last; ++d)
    in[static_cast<int>(d - first)] = x[d];
  ASSERT_EQ(matrix->Multiply(false, in, out), 0);
  for (std::size_t d = first; d < last; ++d)
    {
      double expected = 0; // the same terms; Epetra adds them in the order of its local columns
      for (std::size_t k = rows.offsets[d]; k < rows.offsets[d + 1]; ++k)
        expected += rows.values[k] * x[rows.columns[k]];
      EXPECT_NEAR(out[static_cast<int>(d - first)], expected, 1e-14 * (1 + std::abs(expected))) << "row " << d;
    }
}
