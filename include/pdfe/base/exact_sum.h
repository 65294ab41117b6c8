#pragma once

#include <mpi.h>

#include <array>
#include <cstdint>

namespace pdfe
{
  /**
   * The exact sum of doubles, rounded once (doc/theory.md §18.2): a
   * fixed-point superaccumulator of 67 signed 32-bit digits in int64 that
   * covers every finite double from the smallest subnormal 2^-1074 to the
   * largest, plus counts of NaN, +inf and -inf. The result is a function of
   * the set of terms only, not of their order nor of how they were split
   * among threads or MPI ranks, and it is the correctly rounded (to nearest,
   * ties to even) value of the exact sum.
   */
  class ExactSum
  {
  public:
    /// Digits of 32 bits; digit k weighs 2^(32 k - 1088).
    static constexpr int n_digits = 67;
    /// The int64 words that travel in an MPI reduction: digits, then NaN, +inf, -inf counts.
    static constexpr int n_words = n_digits + 3;

    /// Adds @p x exactly.
    void
    add(double x);

    /// Adds every term of @p other.
    void
    add(const ExactSum &other);

    /// The exact sum, rounded to nearest (ties to even); NaN if a term was
    /// NaN or both infinities occurred, +-inf if one did or the sum overflows.
    double
    value() const;

    /// Replaces this sum by the sum over all ranks of @p communicator
    /// (one MPI_Allreduce of n_words int64 per quantity for @p n quantities).
    static void
    all_reduce(ExactSum *sums, unsigned int n, MPI_Comm communicator);

  private:
    /// Carries so that digits 0..65 lie in [0, 2^32); the top digit keeps the sign.
    void
    normalise();

    std::array<std::int64_t, n_words> word{};
    /// Terms added since the last normalise(): each adds < 2^32 to a digit,
    /// so 2^30 of them cannot overflow an int64.
    std::uint32_t pending = 0;
  };
} // namespace pdfe
