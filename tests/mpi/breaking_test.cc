// U7 (doc/theory.md §18.4, §18.6): the bonds above their threshold found on
// each rank's rows and gathered in rank order are the serial search's list,
// entry for entry and bit for bit, on a square lattice and a plate with a hole
// under a uniform strain, with a no-fail band and with softening bonds, and
// with every bond tied (a threshold of -infinity: every ratio is a zero); so the breaks applied to every rank's model (with or without a largest
// count, ties by entry) are the serial ones.
#include <pdfe/base/parallel.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "meshes.h"

namespace
{
  const MPI_Comm   world = MPI_COMM_WORLD;
  constexpr double E = 72e9, thickness = 0.01, strain = 1e-3;

  bool
  same(const pdfe::pd::Overstretched &a, const pdfe::pd::Overstretched &b)
  {
    return a.entry == b.entry && std::memcmp(&a.ratio, &b.ratio, sizeof(double)) == 0 &&
           std::memcmp(&a.stretch, &b.stretch, sizeof(double)) == 0;
  }

  /**
   * On @p tria at m = 3 under u = (strain x, -0.3 strain y): the serial
   * search and the ranks' gathered search with @p law; @p unbreakable
   * particles of |y| < band; @p kappa for every bond (bilinear).
   */
  void
  check(const dealii::Triangulation<2> &tria, pdfe::pd::BondLaw law, const double band, const double kappa,
        const std::string &what)
  {
    const auto                   all    = pdfe::pd::make_particles(tria, thickness);
    const double                 delta  = 3 * all.reference_spacing();
    const auto                   family = pdfe::pd::build_family(all, delta);
    const pdfe::pd::Micromodulus c("huang", E, thickness, delta);
    auto                         bonds = pdfe::pd::make_bonds(all, family, c, pdfe::pd::PartialVolume::paper);
    law.critical.assign(family.n_entries(), law.critical.empty() ? 0.6 * strain : law.critical.front());
    if (law.kind == pdfe::pd::BondLaw::Kind::bilinear)
      {
        bonds.kappa.assign(family.n_entries(), kappa);
        bonds.undamaged_stiffness = bonds.stiffness;
      }
    std::vector<std::uint8_t> unbreakable;
    if (band > 0)
      for (unsigned int i = 0; i < all.size(); ++i)
        unbreakable.push_back(std::abs(all.position[2 * i + 1]) < band);
    std::vector<double> u(2 * all.size());
    for (unsigned int i = 0; i < all.size(); ++i)
      {
        u[2 * i]     = strain * all.position[2 * i];
        u[2 * i + 1] = -0.3 * strain * all.position[2 * i + 1];
      }
    const auto serial = pdfe::pd::overstretched(all, family, bonds, u, law, unbreakable);

    // this rank's share: its rows, the bonds of its entries, its u (the ghosts' by the halo)
    const auto           ranges = pdfe::pd::Ranges::aligned(all.size(), dealii::Utilities::MPI::n_mpi_processes(world),
                                                            pdfe::parallel::reduction_block);
    const unsigned int   rank   = dealii::Utilities::MPI::this_mpi_process(world);
    const std::uint64_t  first = ranges.first[rank], last = ranges.first[rank + 1];
    const auto           local = pdfe::pd::distribute(pdfe::pd::particle_range(all, first, last), first, delta, world);
    const pdfe::pd::Halo halo(local, world);
    const std::size_t    e0 = family.offsets[first], e1 = family.offsets[last];
    ASSERT_EQ(local.family.n_entries(), e1 - e0);
    pdfe::pd::Bonds local_bonds;
    local_bonds.intact.assign(bonds.intact.begin() + e0, bonds.intact.begin() + e1);
    if (!bonds.kappa.empty())
      local_bonds.kappa.assign(bonds.kappa.begin() + e0, bonds.kappa.begin() + e1);
    std::vector<double> local_u(u.begin() + 2 * first, u.begin() + 2 * last);
    local_u.resize(2 * (local.n_owned + local.n_ghosts()), 0.);
    halo.update_ghosts(local_u, 2);
    std::vector<std::uint64_t> gid;
    for (unsigned int l = 0; l < local.particles.size(); ++l)
      gid.push_back(local.gid(l));
    const auto gathered =
      pdfe::pd::gather_in_rank_order(pdfe::pd::overstretched(local.particles, local.family, local_bonds, local_u, law,
                                                             unbreakable, pdfe::pd::Kinematics::nonlinear, gid, e0),
                                     world);

    ASSERT_EQ(gathered.size(), serial.size()) << what;
    ASSERT_GT(serial.size(), 100u) << what << ": too few candidates to test";
    std::size_t differ = 0;
    for (std::size_t k = 0; k < serial.size(); ++k)
      differ += !same(gathered[k], serial[k]);
    EXPECT_EQ(differ, 0u) << what;
    // under a threshold of -infinity every candidate is tied: the order of the search decides
    if (std::isinf(law.critical.front()))
      {
        for (const auto &o : serial)
          ASSERT_EQ(o.ratio, serial.front().ratio) << what;
      }

    // the breaks on a model from either list, with and without a largest count
    for (const std::size_t max_count : {std::size_t(0), std::size_t(37)})
      {
        auto                     b1 = bonds, b2 = bonds;
        std::vector<std::size_t> c1, c2;
        const auto               reverse = pdfe::pd::reverse_entries(family);
        const auto               r1      = pdfe::pd::break_bonds(all, family, reverse, law, serial, b1, c1, max_count);
        const auto               r2 = pdfe::pd::break_bonds(all, family, reverse, law, gathered, b2, c2, max_count);
        EXPECT_EQ(c1, c2) << what << ", at most " << max_count;
        EXPECT_EQ(r1.carrying, r2.carrying) << what;
        EXPECT_EQ(std::memcmp(&r1.energy, &r2.energy, sizeof(double)), 0) << what;
        EXPECT_EQ(b1.intact, b2.intact) << what;
        // both directions of every pair changed
        for (std::size_t k = 0; k < c1.size(); k += 2)
          EXPECT_EQ(reverse[c1[k]], c1[k + 1]);
      }
  }
} // namespace

TEST(DistributedBreaking, TheRanksFindTheSerialCandidates)
{
  dealii::Triangulation<2> square;
  dealii::GridGenerator::subdivided_hyper_rectangle(square, {48, 48}, dealii::Point<2>(-0.024, -0.024),
                                                    dealii::Point<2>(0.024, 0.024));
  dealii::Triangulation<2> plate;
  pdfe::test::plate_with_hole(plate);
  const auto brittle  = pdfe::pd::BondLaw::brittle(0.6 * strain, 1);
  auto       bilinear = brittle;
  bilinear.kind       = pdfe::pd::BondLaw::Kind::bilinear;
  check(square, brittle, 0, 0, "square lattice, brittle");
  check(square, brittle, 0.005, 0, "square lattice, a no-fail band");
  check(square, bilinear, 0, 0.45 * strain, "square lattice, bilinear");
  check(plate, brittle, 0, 0, "plate with a hole, brittle");
  check(plate, pdfe::pd::BondLaw::brittle(-std::numeric_limits<double>::infinity(), 1), 0, 0,
        "plate with a hole, every bond tied");
}
