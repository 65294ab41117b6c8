// U1 (doc/theory.md §18.4): the exact sum over ranks has the bits of the
// rounded rational sum for every rank count and every split of the terms.
#include <pdfe/base/exact_sum.h>
#include <pdfe/base/parallel.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include "exact_sum_terms.h"

namespace
{
  const MPI_Comm world = MPI_COMM_WORLD;
}

TEST(ExactSum, OverRanksEqualsTheRoundedRationalSumForEverySplit)
{
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(world);
  const unsigned int np   = dealii::Utilities::MPI::n_mpi_processes(world);
  for (const auto &c : pdfe::test::exact_sum_cases)
    {
      const std::vector<double> terms = pdfe::test::exact_sum_terms(c);
      for (std::uint64_t split = 1; split <= 20; ++split)
        {
          // term i goes to a rank drawn from (split, i): uneven, interleaved parts
          pdfe::ExactSum part;
          for (std::size_t i = 0; i < terms.size(); ++i)
            {
              std::uint64_t state = split * 1000003 + i;
              if (pdfe::test::splitmix(state) % np == rank)
                part.add(terms[i]);
            }
          pdfe::ExactSum::all_reduce(&part, 1, world);
          EXPECT_EQ(pdfe::test::bits(part.value()), c.reference) << c.name << ", split " << split << ", rank " << rank;
        }
    }
}

TEST(ExactSum, ParallelSumOverAlignedRangesEqualsOneRank)
{
  const unsigned int        rank    = dealii::Utilities::MPI::this_mpi_process(world);
  const unsigned int        np      = dealii::Utilities::MPI::n_mpi_processes(world);
  const std::vector<double> terms   = pdfe::test::exact_sum_terms(pdfe::test::exact_sum_cases[2]);
  const auto                add_all = [&](const std::size_t first) {
    return [&terms, first](const std::size_t i, std::array<double, 1> &s) { s[0] += terms[first + i]; };
  };
  const double one_rank = pdfe::parallel::sum<1>(terms.size(), add_all(0), MPI_COMM_SELF)[0];
  // contiguous ranges cut at multiples of the reduction block, unevenly
  const std::size_t blocks = (terms.size() + pdfe::parallel::reduction_block - 1) / pdfe::parallel::reduction_block;
  const std::size_t first  = std::min(terms.size(), rank * rank * blocks / (np * np) * pdfe::parallel::reduction_block);
  const std::size_t last =
    std::min(terms.size(), (rank + 1) * (rank + 1) * blocks / (np * np) * pdfe::parallel::reduction_block);
  const double all_ranks =
    pdfe::parallel::sum<1>(rank + 1 == np ? terms.size() - first : last - first, add_all(first), world)[0];
  EXPECT_EQ(pdfe::test::bits(all_ranks), pdfe::test::bits(one_rank));
}
