// U2 (doc/theory.md §18.1): ranks that hold different cells number them as
// the serial make_particles does, from the cells' Hilbert keys over the
// common square and their CellIds.
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

#include "meshes.h"

namespace
{
  const MPI_Comm world = MPI_COMM_WORLD;
}

TEST(Numbering, RanksWithDifferentCellsNumberThemAsOneProcess)
{
  const unsigned int       rank = dealii::Utilities::MPI::this_mpi_process(world);
  const unsigned int       np   = dealii::Utilities::MPI::n_mpi_processes(world);
  dealii::Triangulation<2> plate, rectangle;
  pdfe::test::plate_with_hole(plate);
  pdfe::test::gmsh_rectangle(rectangle);
  for (const auto *tria : {&plate, &rectangle})
    {
      const pdfe::pd::Particles serial = pdfe::pd::make_particles(*tria, 1.);
      // this rank's cells: an interleaved, uneven share (cell c on rank (c / 7) % np)
      std::vector<double>         centroid;
      std::vector<dealii::CellId> id;
      for (const auto &cell : tria->active_cell_iterators())
        if ((cell->active_cell_index() / 7) % np == rank)
          {
            centroid.push_back(cell->barycenter()[0]);
            centroid.push_back(cell->barycenter()[1]);
            id.push_back(cell->id());
          }
      const auto keys = pdfe::pd::hilbert_keys(centroid, pdfe::pd::HilbertSquare::around(centroid, world));
      std::vector<std::pair<std::uint64_t, std::string>> mine;
      for (std::size_t k = 0; k < keys.size(); ++k)
        mine.emplace_back(keys[k], id[k].to_string());
      std::vector<std::pair<std::uint64_t, dealii::CellId>> all;
      for (const auto &part : dealii::Utilities::MPI::all_gather(world, mine))
        for (const auto &[key, text] : part)
          all.emplace_back(key, dealii::CellId(text));
      std::sort(all.begin(), all.end());
      std::vector<dealii::CellId> expected;
      for (const auto &cell : tria->active_cell_iterators())
        expected.push_back(cell->id());
      unsigned int wrong = 0;
      for (unsigned int g = 0; g < serial.size(); ++g)
        wrong += all[g].second != expected[serial.cell[g]];
      EXPECT_EQ(all.size(), serial.size());
      EXPECT_EQ(wrong, 0u) << tria->n_active_cells() << " cells";
    }
}

TEST(Numbering, RangesAreContiguousAlignedAndCoverAll)
{
  for (const std::uint64_t n : {868ull, 14032ull, 224092ull, 1000ull})
    for (const unsigned int ranks : {1u, 2u, 3u, 7u})
      {
        const auto r = pdfe::pd::Ranges::aligned(n, ranks, 256);
        ASSERT_EQ(r.first.size(), ranks + 1);
        EXPECT_EQ(r.first.front(), 0u);
        EXPECT_EQ(r.first.back(), n);
        for (unsigned int k = 0; k < ranks; ++k)
          {
            EXPECT_LE(r.first[k], r.first[k + 1]);
            if (k > 0)
              {
                EXPECT_EQ(r.first[k] % 256, 0u);
              }
            // as even as the blocks allow: within a block of n / ranks
            EXPECT_LE(std::abs(static_cast<double>(r.first[k + 1] - r.first[k]) - double(n) / ranks), 256.);
          }
        for (std::uint64_t g : {std::uint64_t(0), n / 2, n - 1})
          EXPECT_TRUE(r.first[r.owner(g)] <= g && g < r.first[r.owner(g) + 1]);
      }
}

TEST(Numbering, RandomRangesAreContiguousAlignedAndSeeded)
{
  for (const std::uint64_t n : {868ull, 14032ull, 1000ull})
    for (const unsigned int ranks : {1u, 2u, 3u, 7u})
      {
        std::set<std::vector<std::uint64_t>> seen;
        for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u})
          {
            const auto r = pdfe::pd::Ranges::random(n, ranks, 256, seed);
            ASSERT_EQ(r.first.size(), ranks + 1);
            EXPECT_EQ(r.first.front(), 0u);
            EXPECT_EQ(r.first.back(), n);
            for (unsigned int k = 0; k < ranks; ++k)
              {
                EXPECT_LE(r.first[k], r.first[k + 1]);
                EXPECT_TRUE(r.first[k] % 256 == 0 || r.first[k] == n);
              }
            EXPECT_EQ(pdfe::pd::Ranges::random(n, ranks, 256, seed).first, r.first) << "not repeatable";
            seen.insert(r.first);
          }
        // one rank has one partition; more have several among five seeds
        if (ranks == 1)
          EXPECT_EQ(seen.size(), 1u);
        else
          EXPECT_GE(seen.size(), 2u) << n << " particles, " << ranks << " ranks";
      }
}
