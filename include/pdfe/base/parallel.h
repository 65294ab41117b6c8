#pragma once

#include <pdfe/base/exact_sum.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cstddef>
#include <vector>

namespace pdfe::parallel
{
  /**
   * Calls `work(begin, end)` on disjoint ranges that cover [0, n), in parallel
   * threads (TBB, limited by dealii::MultithreadInfo). `work` must only write
   * data owned by its range.
   */
  template <typename Work>
  void
  for_each_range(const std::size_t n, const Work &work, const std::size_t grain = 512)
  {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t> &r) { work(r.begin(), r.end()); });
  }

  /// Items per block of a deterministic reduction: independent of the
  /// threads, and a divisor of the MPI ranges' alignment (doc/theory.md §18.2).
  constexpr std::size_t reduction_block = 256;

  /**
   * Deterministic sums of N quantities over i in [0, n): `add(i, sums)` adds
   * item i's terms to `sums`. Blocks of fixed size are summed in parallel,
   * item by item, then the block sums exactly (ExactSum) and rounded once,
   * over all ranks of @p communicator. The result depends only on the set of
   * block sums: bitwise the same for any number of threads, and for any
   * number of ranks whose ranges start at multiples of reduction_block.
   */
  template <std::size_t N, typename Add>
  std::array<double, N>
  sum(const std::size_t n, const Add &add, const MPI_Comm communicator = MPI_COMM_SELF)
  {
    const std::size_t                  n_blocks = (n + reduction_block - 1) / reduction_block;
    std::vector<std::array<double, N>> partial(n_blocks);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_blocks, 1), [&](const tbb::blocked_range<std::size_t> &r) {
      for (std::size_t b = r.begin(); b < r.end(); ++b)
        {
          std::array<double, N> s{};
          const std::size_t     end = std::min(n, (b + 1) * reduction_block);
          for (std::size_t i = b * reduction_block; i < end; ++i)
            add(i, s);
          partial[b] = s;
        }
    });
    std::array<ExactSum, N> exact;
    for (const auto &s : partial)
      for (std::size_t k = 0; k < N; ++k)
        exact[k].add(s[k]);
    int ranks = 1;
    MPI_Comm_size(communicator, &ranks);
    if (ranks > 1)
      ExactSum::all_reduce(exact.data(), N, communicator);
    std::array<double, N> total;
    for (std::size_t k = 0; k < N; ++k)
      total[k] = exact[k].value();
    return total;
  }
} // namespace pdfe::parallel
