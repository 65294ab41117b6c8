#pragma once
// The terms of the exact-sum tests (tests/base, tests/mpi) and their
// references from tests/base/exact_sum_reference.py (same generator, sums as
// rationals, rounded once).
#include <cstdint>
#include <cstring>
#include <vector>

namespace pdfe::test
{
  struct ExactSumCase
  {
    const char   *name;
    std::uint64_t seed;
    std::size_t   n;
    int           low, high; ///< biased exponents
    bool          mirrored;  ///< each term followed by -x (1 + 2^-52)
    std::uint64_t reference; ///< bits of the rounded exact sum
  };

  inline const ExactSumCase exact_sum_cases[] = {
    {"full_range", 1, 20000, 1, 2000, false, 0x7d066f023b36d3bcull},
    {"moderate", 2, 20000, 1023 - 40, 1023 + 40, false, 0xc2af3438b9bad052ull},
    {"cancellation", 3, 10000, 1023 - 60, 1023 + 60, true, 0x40901692d3f73b77ull},
    {"subnormal", 4, 20000, 0, 3, false, 0x80a6bf3f276a3a88ull},
  };

  inline std::uint64_t
  bits(const double x)
  {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  }

  inline std::uint64_t
  splitmix(std::uint64_t &state)
  {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z               = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  inline std::vector<double>
  exact_sum_terms(const ExactSumCase &c)
  {
    std::uint64_t       state = c.seed;
    std::vector<double> terms;
    while (terms.size() < c.n)
      {
        const std::uint64_t r = splitmix(state), e = splitmix(state);
        const std::uint64_t b = (r & (1ull << 63)) |
                                (static_cast<std::uint64_t>(c.low + e % (c.high - c.low + 1)) << 52) |
                                (r & ((1ull << 52) - 1));
        double x;
        std::memcpy(&x, &b, sizeof x);
        terms.push_back(x);
        if (c.mirrored)
          terms.push_back(-x * (1 + 0x1p-52));
      }
    return terms;
  }
} // namespace pdfe::test
