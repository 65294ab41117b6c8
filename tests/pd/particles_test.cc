// U6 (doc/theory.md §18.4): the particle that moved farthest, which the
// implicit solver's rigid-motion check reports, goes on ties to the lowest
// id. Under mpirun every rank evaluates it on the same whole displacement
// (§18.7), so this rule is what makes it independent of the ranks.
#include <pdfe/pd/particles.h>

#include <gtest/gtest.h>

#include <vector>

TEST(Particles, FarthestMovedTiesGoToTheLowestId)
{
  pdfe::pd::Particles particles;
  particles.position.assign(2 * 1000, 0.);
  particles.area.assign(1000, 1.);
  std::vector<double> u(2 * 1000);
  for (unsigned int i = 0; i < 1000; ++i)
    {
      u[2 * i]     = 1e-3 * (i % 7);
      u[2 * i + 1] = -1e-3 * (i % 5);
    }
  // |u| = 5 exactly at four particles, by (3, 4) in either order and sign and (0, 5)
  const std::vector<std::pair<unsigned int, std::pair<double, double>>> tied = {{913, {0., 5.}},
                                                                                {40, {-4., 3.}},
                                                                                {700, {3., 4.}},
                                                                                {41, {4., -3.}}};
  for (const auto &[i, v] : tied)
    {
      u[2 * i]     = v.first;
      u[2 * i + 1] = v.second;
    }
  EXPECT_EQ(pdfe::pd::farthest_moved(particles, u), 40u);
  // the lowest of them moves a little more: it still wins, the others are passed over
  u[2 * 40] = -4. * (1 + 1e-12);
  EXPECT_EQ(pdfe::pd::farthest_moved(particles, u), 40u);
  // a little less: the next lowest wins
  u[2 * 40] = -4. * (1 - 1e-12);
  EXPECT_EQ(pdfe::pd::farthest_moved(particles, u), 41u);
}
