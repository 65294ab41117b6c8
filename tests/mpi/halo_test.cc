// U3 (doc/theory.md §18.3): on any contiguous ranges of the serial
// numbering, every owned row is the serial row, the ghosts are exactly the
// non-owned particles the rows reference, with the serial bits, and the halo
// copies owners' values to them.
#include <pdfe/base/parallel.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <set>

#include "meshes.h"

namespace
{
  const MPI_Comm world = MPI_COMM_WORLD;

  /// Checks distribute() and the halo on @p ranges; returns the number of ghosts this rank has from rank @p from.
  unsigned int
  check(const dealii::Triangulation<2> &tria, const double m, const pdfe::pd::Ranges &ranges, const unsigned int from,
        const std::string &what)
  {
    const unsigned int        rank   = dealii::Utilities::MPI::this_mpi_process(world);
    const pdfe::pd::Particles all    = pdfe::pd::make_particles(tria, 0.01);
    const double              delta  = m * all.reference_spacing();
    const pdfe::pd::Family    serial = pdfe::pd::build_family(all, delta);
    const std::uint64_t       first = ranges.first[rank], last = ranges.first[rank + 1];

    const pdfe::pd::LocalParticles local =
      pdfe::pd::distribute(pdfe::pd::particle_range(all, first, last), first, delta, world);
    EXPECT_EQ(local.n_owned, last - first) << what;
    EXPECT_EQ(local.family.n_particles(), last - first) << what;
    std::set<std::uint64_t> referenced;
    for (std::uint64_t g = first; g < last; ++g)
      {
        const unsigned int         i = static_cast<unsigned int>(g - first);
        std::vector<std::uint64_t> row, expected;
        for (std::size_t b = local.family.offsets[i]; b < local.family.offsets[i + 1]; ++b)
          row.push_back(local.gid(local.family.neighbours[b]));
        for (std::size_t b = serial.offsets[g]; b < serial.offsets[g + 1]; ++b)
          {
            expected.push_back(serial.neighbours[b]);
            if (serial.neighbours[b] < first || serial.neighbours[b] >= last)
              referenced.insert(serial.neighbours[b]);
          }
        EXPECT_EQ(row, expected) << what << ": row of particle " << g;
      }
    EXPECT_EQ(std::vector<std::uint64_t>(referenced.begin(), referenced.end()), local.ghost_gid) << what;

    // the ghosts' geometry: the serial bits
    bool same_bits = local.particles.area.size() == local.n_owned + local.n_ghosts();
    for (unsigned int k = 0; same_bits && k < local.n_ghosts(); ++k)
      {
        const unsigned int  l = local.n_owned + k;
        const std::uint64_t g = local.ghost_gid[k];
        same_bits             = local.particles.position[2 * l] == all.position[2 * g] &&
                    local.particles.position[2 * l + 1] == all.position[2 * g + 1] &&
                    local.particles.area[l] == all.area[g] && local.particles.volume[l] == all.volume[g] &&
                    local.particles.radius[l] == all.radius[g];
      }
    EXPECT_TRUE(same_bits) << what;

    // the halo: two values per particle, functions of the gid, copied to the ghosts
    const pdfe::pd::Halo halo(local, world);
    const auto           value = [](const std::uint64_t g, const unsigned int c) { return 1.5 * g + 0.25 + c; };
    std::vector<double>  u(2 * (local.n_owned + local.n_ghosts()), -1.);
    for (unsigned int i = 0; i < local.n_owned; ++i)
      for (unsigned int c = 0; c < 2; ++c)
        u[2 * i + c] = value(local.gid(i), c);
    halo.update_ghosts(u, 2);
    unsigned int wrong = 0;
    for (unsigned int l = local.n_owned; l < local.n_owned + local.n_ghosts(); ++l)
      for (unsigned int c = 0; c < 2; ++c)
        wrong += u[2 * l + c] != value(local.gid(l), c);
    EXPECT_EQ(wrong, 0u) << what;

    unsigned int from_rank = 0;
    for (const std::uint64_t g : local.ghost_gid)
      from_rank += ranges.owner(g) == from;
    return from_rank;
  }
} // namespace

TEST(Halo, RanksAlignedToTheReductionBlockSeeTheSerialFamilies)
{
  const unsigned int np = dealii::Utilities::MPI::n_mpi_processes(world);
  for (const double m : {3., 5.})
    {
      dealii::Triangulation<2> plate, rectangle;
      pdfe::test::plate_with_hole(plate);
      pdfe::test::gmsh_rectangle(rectangle);
      for (const auto *tria : {&plate, &rectangle})
        {
          const auto ranges = pdfe::pd::Ranges::aligned(tria->n_active_cells(), np, pdfe::parallel::reduction_block);
          check(*tria, m, ranges, 0, std::to_string(tria->n_active_cells()) + " cells, m = " + std::to_string(m));
        }
    }
}

// a middle rank of 16 particles: ranks 0 and 2 are each other's neighbours across it
TEST(Halo, AThinMiddleRankLeavesTheOuterRanksNeighbours)
{
  const unsigned int np   = dealii::Utilities::MPI::n_mpi_processes(world);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(world);
  if (np != 3)
    {
      GTEST_SKIP() << "needs 3 ranks";
    }
  dealii::Triangulation<2> tria;
  pdfe::test::plate_with_hole(tria);
  const std::uint64_t n = tria.n_active_cells();
  pdfe::pd::Ranges    ranges;
  ranges.first              = {0, n / 2, n / 2 + 16, n};
  const unsigned int from_2 = check(tria, 3., ranges, 2, "middle rank of 16");
  if (rank == 0)
    {
      EXPECT_GT(from_2, 0u) << "rank 0 has no ghost of rank 2: the test does not test a halo across a rank";
    }
}
