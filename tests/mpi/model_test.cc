// U4 and U5 (doc/theory.md §18.4): on any number of ranks, the bonds of the
// owned rows (corrected stiffnesses, damage weights) and the force
// density at a displacement are bitwise the serial ones.
#include <pdfe/base/parallel.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cstring>

#include "exact_sum_terms.h"
#include "meshes.h"

namespace
{
  const MPI_Comm   world = MPI_COMM_WORLD;
  constexpr double E = 72e9, thickness = 0.01;

  /// The serial model and this rank's share of it, with bonds corrected by @p correction.
  struct Both
  {
    pdfe::pd::Particles        all;
    pdfe::pd::Family           family;
    pdfe::pd::Bonds            bonds;
    pdfe::pd::LocalParticles   local;
    pdfe::pd::Bonds            local_bonds;
    pdfe::pd::CorrectionReport report, local_report;

    Both(const dealii::Triangulation<2> &tria, const double m, const std::string &correction,
         const pdfe::pd::PartialVolume partial_volume)
      : all(pdfe::pd::make_particles(tria, thickness))
    {
      const double delta = m * all.reference_spacing();
      family             = pdfe::pd::build_family(all, delta);
      const pdfe::pd::Micromodulus c("huang", E, thickness, delta);
      bonds  = pdfe::pd::make_bonds(all, family, c, partial_volume);
      report = pdfe::pd::apply_stiffness_correction(correction, all, family, E, bonds);

      const auto          ranges = pdfe::pd::Ranges::aligned(all.size(), dealii::Utilities::MPI::n_mpi_processes(world),
                                                             pdfe::parallel::reduction_block);
      const unsigned int  rank   = dealii::Utilities::MPI::this_mpi_process(world);
      const std::uint64_t first = ranges.first[rank], last = ranges.first[rank + 1];
      local = pdfe::pd::distribute(pdfe::pd::particle_range(all, first, last), first, delta, world);
      const pdfe::pd::Halo halo(local, world);
      local_bonds = pdfe::pd::make_bonds(local.particles, local.family, c, partial_volume);
      local_report =
        pdfe::pd::apply_stiffness_correction(correction, local.particles, local.family, E, local_bonds, &halo);
    }

    /// The serial family entry of local entry @p b of local row @p i.
    std::size_t
    serial_entry(const unsigned int i, const std::size_t b) const
    {
      return family.offsets[local.gid(i)] + (b - local.family.offsets[i]);
    }
  };
} // namespace

TEST(DistributedModel, BondsOfTheOwnedRowsAreTheSerialBits)
{
  dealii::Triangulation<2> plate;
  pdfe::test::plate_with_hole(plate);
  for (const std::string correction : {"none", "energy", "tensor"})
    for (const auto partial_volume : {pdfe::pd::PartialVolume::paper, pdfe::pd::PartialVolume::symmetric})
      for (const double m : {3., 4.})
        {
          const Both        b(plate, m, correction, partial_volume);
          const std::string what = correction +
                                   (partial_volume == pdfe::pd::PartialVolume::paper ? ", paper" : ", symmetric") +
                                   ", m = " + std::to_string(m);
          unsigned int differ = 0;
          for (unsigned int i = 0; i < b.local.n_owned; ++i)
            for (std::size_t e = b.local.family.offsets[i]; e < b.local.family.offsets[i + 1]; ++e)
              {
                const std::size_t s = b.serial_entry(i, e);
                differ += std::memcmp(&b.local_bonds.stiffness[e], &b.bonds.stiffness[s], sizeof(float)) != 0 ||
                          pdfe::pd::damage_weight(b.local.particles, b.local.family, i, e) !=
                            pdfe::pd::damage_weight(b.all, b.family, b.local.gid(i), s);
              }
          EXPECT_EQ(differ, 0u) << what;
          EXPECT_EQ(b.local_report.applied, b.report.applied) << what;
          EXPECT_EQ(b.local_report.n_limited, b.report.n_limited) << what;
          EXPECT_EQ(b.local_report.min_factor, b.report.min_factor) << what;
          EXPECT_EQ(b.local_report.max_factor, b.report.max_factor) << what;
        }
}

TEST(DistributedModel, ForceAtARandomDisplacementIsTheSerialForce)
{
  dealii::Triangulation<2> rectangle;
  pdfe::test::gmsh_rectangle(rectangle);
  const Both b(rectangle, 3., "tensor", pdfe::pd::PartialVolume::paper);
  // u of particle g: a function of g only, about 1e-3 of the spacing
  const auto u_of = [&](const std::uint64_t g, const unsigned int c) {
    std::uint64_t state = 2 * g + c;
    return 1e-3 * b.all.reference_spacing() * (static_cast<double>(pdfe::test::splitmix(state) >> 11) * 0x1p-53 - 0.5);
  };
  std::vector<double> u_all(b.all.position.size()), zero(u_all.size(), 0.), force(u_all.size());
  for (std::size_t g = 0; g < b.all.size(); ++g)
    for (unsigned int c = 0; c < 2; ++c)
      u_all[2 * g + c] = u_of(g, c);
  pdfe::pd::ForceKernel(b.all, b.family, b.bonds).compute(u_all, zero, force);

  // the owned displacements, the ghosts' through the halo
  const unsigned int  n_local = b.local.n_owned + b.local.n_ghosts();
  std::vector<double> u(2 * n_local, 0.);
  for (unsigned int i = 0; i < b.local.n_owned; ++i)
    for (unsigned int c = 0; c < 2; ++c)
      u[2 * i + c] = u_of(b.local.gid(i), c);
  pdfe::pd::Halo(b.local, world).update_ghosts(u, 2);
  std::vector<double> local_zero(2 * n_local, 0.), local_force(2 * n_local);
  pdfe::pd::ForceKernel(b.local.particles, b.local.family, b.local_bonds).compute(u, local_zero, local_force);
  EXPECT_TRUE(pdfe::test::same_bits(local_force.data(), force.data() + 2 * b.local.first_owned, 2 * b.local.n_owned));
}
