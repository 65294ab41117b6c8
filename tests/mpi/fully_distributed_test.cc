// The PD subsystem on parallel::fullydistributed::Triangulation (doc/theory.md
// §18.8), on a mesh whose refined cells follow from its coarse cells by
// refinement: with the particles' partition imposed on the serial mesh
// (impose_partition), each rank's owned cells of the fully distributed mesh
// give its range of the serial particles, bitwise and with the serial gids,
// and the distributed families built from them are those built from the
// serial particles. A partition that does not follow the particle numbering
// is refused.
#include <pdfe/base/parallel.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/grid/tria_description.h>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "meshes.h"

namespace
{
  const MPI_Comm   world     = MPI_COMM_WORLD;
  constexpr double thickness = 0.01;

  /// The fully distributed copy of @p serial, partitioned by its subdomain ids.
  void
  fully_distributed(const dealii::Triangulation<2> &serial, dealii::parallel::fullydistributed::Triangulation<2> &pft)
  {
    pft.create_triangulation(
      dealii::TriangulationDescription::Utilities::create_description_from_triangulation(serial, world));
  }
} // namespace

TEST(FullyDistributedMesh, OwnedCellsGiveTheSerialParticlesAndFamilies)
{
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(world);
  for (const std::uint64_t seed : {0, 3, 11}) // 0: even ranges, else random block-aligned ones
    {
      dealii::Triangulation<2> serial;
      pdfe::test::refined_distorted_rectangle(serial);
      const pdfe::pd::Particles all    = pdfe::pd::make_particles(serial, thickness);
      const auto                ranges = seed == 0 ?
                                           pdfe::pd::Ranges::aligned(all.size(), ranks, pdfe::parallel::reduction_block) :
                                           pdfe::pd::Ranges::random(all.size(), ranks, pdfe::parallel::reduction_block, seed);
      pdfe::pd::impose_partition(serial, all, ranges);
      dealii::parallel::fullydistributed::Triangulation<2> pft(world);
      fully_distributed(serial, pft);

      const std::string   what  = "partition seed " + std::to_string(seed) + ", rank " + std::to_string(rank);
      const std::uint64_t first = ranges.first[rank], last = ranges.first[rank + 1];
      const auto          owned    = pdfe::pd::owned_particles(pft, thickness, world);
      const auto          expected = pdfe::pd::particle_range(all, first, last);
      // (no ASSERT: every rank must go on to the collective calls below)
      EXPECT_EQ(owned.particles.size(), last - first) << what;
      EXPECT_EQ(owned.first_gid, first) << what;
      const auto &p = owned.particles.size() == last - first ? owned.particles : expected;
      EXPECT_TRUE(pdfe::test::same_bits(p.position.data(), expected.position.data(), p.position.size())) << what;
      EXPECT_TRUE(pdfe::test::same_bits(p.area.data(), expected.area.data(), p.area.size())) << what;
      EXPECT_TRUE(pdfe::test::same_bits(p.volume.data(), expected.volume.data(), p.volume.size())) << what;
      EXPECT_TRUE(pdfe::test::same_bits(p.radius.data(), expected.radius.data(), p.radius.size())) << what;
      // each particle sits in the cell of the serial mesh with the same CellId
      std::vector<dealii::CellId> serial_id(serial.n_active_cells()), local_id(pft.n_active_cells());
      for (const auto &cell : serial.active_cell_iterators())
        serial_id[cell->active_cell_index()] = cell->id();
      for (const auto &cell : pft.active_cell_iterators())
        if (cell->is_locally_owned()) // (a rank without cells holds a dummy cell, which has no CellId)
          local_id[cell->active_cell_index()] = cell->id();
      unsigned int other_cell = 0;
      for (unsigned int i = 0; i < p.size(); ++i)
        other_cell += local_id[p.cell[i]] != serial_id[all.cell[first + i]];
      EXPECT_EQ(other_cell, 0u) << what;

      // the distributed rows, ghosts and ghost data from the mesh's particles
      const double delta       = 3 * all.reference_spacing();
      const auto   from_mesh   = pdfe::pd::distribute(p, owned.first_gid, delta, world);
      const auto   from_serial = pdfe::pd::distribute(expected, first, delta, world);
      EXPECT_EQ(from_mesh.ghost_gid, from_serial.ghost_gid) << what;
      EXPECT_EQ(from_mesh.family.offsets, from_serial.family.offsets) << what;
      EXPECT_EQ(from_mesh.family.neighbours, from_serial.family.neighbours) << what;
      EXPECT_TRUE(pdfe::test::same_bits(from_mesh.particles.position.data(), from_serial.particles.position.data(),
                                        from_serial.particles.position.size()))
        << what;
      EXPECT_TRUE(pdfe::test::same_bits(from_mesh.particles.volume.data(), from_serial.particles.volume.data(),
                                        from_serial.particles.volume.size()))
        << what;
    }
}

TEST(FullyDistributedMesh, APartitionAcrossTheNumberingIsRefused)
{
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  if (ranks == 1)
    GTEST_SKIP() << "one rank owns everything";
  dealii::Triangulation<2> serial;
  pdfe::test::refined_distorted_rectangle(serial);
  const pdfe::pd::Particles all = pdfe::pd::make_particles(serial, thickness);
  // particles dealt out in turns of 8: no rank's share is a range
  for (const auto &cell : serial.active_cell_iterators())
    cell->set_subdomain_id((all.particle_of_cell[cell->active_cell_index()] / 8) % ranks);
  dealii::parallel::fullydistributed::Triangulation<2> pft(world);
  fully_distributed(serial, pft);
  EXPECT_THROW(pdfe::pd::owned_particles(pft, thickness, world), std::invalid_argument);
}
