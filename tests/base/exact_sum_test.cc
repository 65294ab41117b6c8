// ExactSum (doc/theory.md §18.2): the correctly rounded exact sum, whatever
// the order and the split of the terms.
#include <pdfe/base/exact_sum.h>
#include <pdfe/base/parallel.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "exact_sum_terms.h"

using pdfe::ExactSum;

namespace
{
  double
  exact_sum(const std::vector<double> &terms)
  {
    ExactSum s;
    for (const double x : terms)
      s.add(x);
    return s.value();
  }
} // namespace

// the references: tests/base/exact_sum_reference.py, the same terms summed as rationals
TEST(ExactSum, EqualsTheRoundedRationalSum)
{
  for (const auto &c : pdfe::test::exact_sum_cases)
    {
      const std::vector<double> terms = pdfe::test::exact_sum_terms(c);
      EXPECT_EQ(pdfe::test::bits(exact_sum(terms)), c.reference) << c.name;
    }
}

TEST(ExactSum, IsIndependentOfOrderAndSplit)
{
  std::mt19937_64 random(7);
  for (const auto &c : pdfe::test::exact_sum_cases)
    {
      std::vector<double> terms = pdfe::test::exact_sum_terms(c);
      for (int trial = 0; trial < 20; ++trial)
        {
          std::shuffle(terms.begin(), terms.end(), random);
          // a random number of sub-sums over random cuts, merged
          const std::size_t        parts = 1 + random() % 7;
          std::vector<std::size_t> cut(parts - 1);
          for (auto &k : cut)
            k = random() % (terms.size() + 1);
          cut.push_back(0);
          cut.push_back(terms.size());
          std::sort(cut.begin(), cut.end());
          ExactSum total;
          for (std::size_t p = 0; p + 1 < cut.size(); ++p)
            {
              ExactSum part;
              for (std::size_t i = cut[p]; i < cut[p + 1]; ++i)
                part.add(terms[i]);
              total.add(part);
            }
          EXPECT_EQ(pdfe::test::bits(total.value()), c.reference) << c.name << ", trial " << trial;
        }
    }
}

TEST(ExactSum, RoundsOnceToNearestEven)
{
  EXPECT_EQ(exact_sum({0x1p53, 1.}), 0x1p53);                 // tie: to even
  EXPECT_EQ(exact_sum({0x1p53, 1., 0x1p-60}), 0x1p53 + 2);    // just above the tie
  EXPECT_EQ(exact_sum({0x1p53, 3.}), 0x1p53 + 4);             // tie: to even, up
  EXPECT_EQ(exact_sum({1., 0x1p-53, 0x1p-53}), 1. + 0x1p-52); // a left fold gives 1
  EXPECT_EQ(exact_sum({1e308, 1e308, -1e308}), 1e308);        // no overflow in between
  EXPECT_EQ(exact_sum({0.1, 0.2, -0.3}), 0x1p-55);            // the doubles' exact sum (a fold: 2^-54)
  EXPECT_EQ(exact_sum({0x1p-1074, 0x1p-1074}), 0x1p-1073);    // subnormals, exactly
  EXPECT_EQ(exact_sum({0x1p-1022, -0x1p-1074}), 0x1p-1022 - 0x1p-1074);
  EXPECT_EQ(exact_sum({-2.5, 2.5}), 0.);
  EXPECT_EQ(exact_sum({}), 0.);
  EXPECT_EQ(exact_sum({std::numeric_limits<double>::max(), std::numeric_limits<double>::max()}),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact_sum({-std::numeric_limits<double>::max(), -0x1p970}), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact_sum({std::numeric_limits<double>::max(), 0x1p969}), std::numeric_limits<double>::max());
}

TEST(ExactSum, NonFiniteTerms)
{
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(exact_sum({1., nan, 2.})));
  EXPECT_TRUE(std::isnan(exact_sum({inf, -inf})));
  EXPECT_EQ(exact_sum({inf, 1., inf}), inf);
  EXPECT_EQ(exact_sum({-inf, 1e308}), -inf);
}

// parallel::sum: blocks of 256 items summed in item order, then exactly
TEST(ExactSum, ParallelSumCombinesBlockSumsExactly)
{
  const std::vector<double> terms = pdfe::test::exact_sum_terms(pdfe::test::exact_sum_cases[2]);
  ExactSum                  expected;
  for (std::size_t b = 0; b < terms.size(); b += pdfe::parallel::reduction_block)
    {
      double block = 0;
      for (std::size_t i = b; i < std::min(terms.size(), b + pdfe::parallel::reduction_block); ++i)
        block += terms[i];
      expected.add(block);
    }
  const auto total = pdfe::parallel::sum<2>(terms.size(), [&](const std::size_t i, std::array<double, 2> &s) {
    s[0] += terms[i];
    s[1] -= terms[i];
  });
  EXPECT_EQ(pdfe::test::bits(total[0]), pdfe::test::bits(expected.value()));
  EXPECT_EQ(pdfe::test::bits(total[1]), pdfe::test::bits(-expected.value()));
}
