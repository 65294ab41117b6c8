// C1, C2 at the library level (doc/theory.md §18.5): ADR on the ranks'
// shares of a model relaxes to the serial solution bit for bit, in the
// same number of iterations, clamped and under pure traction (the gauge's
// three global reductions per iteration). U6 (§18.4): the reductions of the
// model, the body's diameter and the fictitious density of a particle
// without bonds, are the serial ones.
#include <pdfe/base/parallel.h>
#include <pdfe/mesh/boundary.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/family.h>
#include <pdfe/pd/loading.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/loads.h>
#include <pdfe/solvers/adr.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "meshes.h"

namespace
{
  const MPI_Comm   world = MPI_COMM_WORLD;
  constexpr double E = 72e9, thickness = 0.01, sigma = 1e7;

  /**
   * U6's change of the plate's model: the bonds of particle `unbonded` carry
   * no stiffness, so that its density is the fallback, the largest over all
   * rows; those of particle `stiff` are 10 times stiffer, so that the
   * largest lies with the last rank. `unbonded` is pushed by a body force.
   */
  struct Unbonded
  {
    std::uint64_t unbonded = 0, stiff = 0;
    unsigned int  iterations = 0;

    /// Applies the change to the rows of @p family, whose local index l has the gid @p gid_of(l).
    template <typename GidOf>
    void
    apply(const pdfe::pd::Family &family, pdfe::pd::Bonds &bonds, const GidOf &gid_of) const
    {
      for (unsigned int i = 0; i < family.n_particles(); ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const std::uint64_t gi = gid_of(i), gj = gid_of(family.neighbours[b]);
            if (gi == unbonded || gj == unbonded)
              bonds.stiffness[b] = 0;
            else if (gi == stiff || gj == stiff)
              bonds.stiffness[b] *= 10;
          }
    }
  };

  struct Relaxation
  {
    pdfe::solvers::Result result;
    std::vector<double>   u; ///< of the owned particles (serial: all)
  };

  /// ADR on the plate with a hole: traction sigma on x = max, and on x = min (pure traction) or x = min clamped
  void
  relax(const bool clamped, Relaxation &serial, Relaxation &distributed, pdfe::pd::LocalParticles &local,
        const Unbonded *change = nullptr)
  {
    dealii::Triangulation<2> tria;
    pdfe::test::plate_with_hole(tria);
    const pdfe::pd::Particles              all   = pdfe::pd::make_particles(tria, thickness);
    const double                           delta = 3 * all.reference_spacing();
    const pdfe::pd::Micromodulus           c("huang", E, thickness, delta);
    std::vector<pdfe::scene::TractionLoad> tractions(clamped ? 1 : 2);
    tractions[0].boundary      = pdfe::mesh::BoundarySelector::parse("x=max", "test");
    tractions[0].normal_stress = sigma;
    if (!clamped)
      {
        tractions[1].boundary      = pdfe::mesh::BoundarySelector::parse("x=min", "test");
        tractions[1].normal_stress = sigma;
      }
    std::vector<double> body_force = pdfe::pd::traction_body_force(tria, all, tractions);
    if (change != nullptr)
      body_force[2 * change->unbonded + 1] = sigma;
    // clamped: both components of the particles left of x = -0.9
    std::vector<unsigned int> held;
    if (clamped)
      for (unsigned int i = 0; i < all.size(); ++i)
        if (all.position[2 * i] < -0.9)
          {
            held.push_back(2 * i);
            held.push_back(2 * i + 1);
          }
    pdfe::solvers::Parameters parameters;
    parameters.tolerance = 1e-8;
    if (change != nullptr)
      {
        parameters.tolerance      = 0; // a particle without bonds under a force: no equilibrium
        parameters.max_iterations = change->iterations;
      }

    const pdfe::pd::Family family = pdfe::pd::build_family(all, delta);
    pdfe::pd::Bonds        bonds  = pdfe::pd::make_bonds(all, family, c, pdfe::pd::PartialVolume::paper);
    pdfe::pd::apply_stiffness_correction("tensor", all, family, E, bonds);
    if (change != nullptr)
      change->apply(family, bonds, [](const unsigned int i) { return std::uint64_t{i}; });
    serial.u.assign(2 * all.size(), 0.);
    serial.result = pdfe::solvers::AdrSolver(all, family, bonds, parameters, c.peak())
                      .solve(body_force, {held, std::vector<double>(held.size(), 0.)}, !clamped, serial.u, nullptr);

    const auto          ranges = pdfe::pd::Ranges::aligned(all.size(), dealii::Utilities::MPI::n_mpi_processes(world),
                                                           pdfe::parallel::reduction_block);
    const unsigned int  rank   = dealii::Utilities::MPI::this_mpi_process(world);
    const std::uint64_t first = ranges.first[rank], last = ranges.first[rank + 1];
    local = pdfe::pd::distribute(pdfe::pd::particle_range(all, first, last), first, delta, world);
    const pdfe::pd::Halo halo(local, world);
    pdfe::pd::Bonds      local_bonds =
      pdfe::pd::make_bonds(local.particles, local.family, c, pdfe::pd::PartialVolume::paper);
    pdfe::pd::apply_stiffness_correction("tensor", local.particles, local.family, E, local_bonds, &halo);
    if (change != nullptr)
      change->apply(local.family, local_bonds, [&](const unsigned int l) { return local.gid(l); });
    std::vector<double>       local_force(body_force.begin() + 2 * first, body_force.begin() + 2 * last);
    std::vector<unsigned int> local_held;
    for (const unsigned int d : held)
      if (d / 2 >= first && d / 2 < last)
        local_held.push_back(d - 2 * first);
    std::vector<double> u(2 * (local.n_owned + local.n_ghosts()), 0.);
    distributed.result =
      pdfe::solvers::AdrSolver(local, local_bonds, parameters, c.peak(), halo)
        .solve(local_force, {local_held, std::vector<double>(local_held.size(), 0.)}, !clamped, u, nullptr);
    distributed.u.assign(u.begin(), u.begin() + 2 * local.n_owned);
  }
} // namespace

TEST(DistributedAdr, RelaxesToTheSerialBits)
{
  for (const bool clamped : {true, false})
    {
      Relaxation               serial, distributed;
      pdfe::pd::LocalParticles local;
      relax(clamped, serial, distributed, local);
      const std::string what = clamped ? "clamped" : "pure traction";
      EXPECT_TRUE(serial.result.converged) << what;
      EXPECT_GT(serial.result.iterations, 100u) << what;
      EXPECT_EQ(distributed.result.converged, serial.result.converged) << what;
      EXPECT_EQ(distributed.result.iterations, serial.result.iterations) << what;
      EXPECT_EQ(std::memcmp(&distributed.result.residual, &serial.result.residual, sizeof(double)), 0) << what;
      EXPECT_EQ(distributed.u.size(), 2 * local.n_owned) << what;
      if (distributed.u.size() == 2 * local.n_owned)
        {
          EXPECT_TRUE(
            pdfe::test::same_bits(distributed.u.data(), serial.u.data() + 2 * local.first_owned, distributed.u.size()))
            << what;
        }
    }
}

// U6: a particle without bonds relaxes with the largest density over all
// ranks' rows (the Gershgorin fallback), so its path, and with it the
// damping of every row, is the serial one. The particle lies with rank 0,
// the stiffest rows with the last rank.
TEST(DistributedAdr, UnbondedParticleHasTheSerialDensity)
{
  Relaxation               serial, distributed;
  pdfe::pd::LocalParticles local;
  Unbonded                 change;
  change.iterations = 300;
  {
    dealii::Triangulation<2> tria;
    pdfe::test::plate_with_hole(tria);
    const std::uint64_t n = tria.n_active_cells();
    change.unbonded       = n / 10;
    change.stiff          = n - n / 10;
  }
  relax(true, serial, distributed, local, &change);
  EXPECT_EQ(serial.result.iterations, change.iterations);
  EXPECT_EQ(distributed.result.iterations, serial.result.iterations);
  EXPECT_EQ(std::memcmp(&distributed.result.residual, &serial.result.residual, sizeof(double)), 0);
  const std::uint64_t p = change.unbonded;
  EXPECT_GT(std::abs(serial.u[2 * p + 1]), 0.) << "the unbonded particle moves";
  EXPECT_EQ(distributed.u.size(), 2 * local.n_owned);
  if (distributed.u.size() == 2 * local.n_owned)
    {
      EXPECT_TRUE(
        pdfe::test::same_bits(distributed.u.data(), serial.u.data() + 2 * local.first_owned, distributed.u.size()));
    }
}

// U6: the body's diameter from the ranks' owned particles (min and max over
// the ranks, exact) has the serial bits, for even and random ranges, some
// of them empty.
TEST(DistributedAdr, DiameterIsTheSerialBits)
{
  dealii::Triangulation<2> tria;
  pdfe::test::refined_distorted_rectangle(tria); // distorted: the extremes are single particles
  const pdfe::pd::Particles all   = pdfe::pd::make_particles(tria, thickness);
  const double              whole = all.diameter();
  const unsigned int        ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  const unsigned int        rank  = dealii::Utilities::MPI::this_mpi_process(world);
  for (const std::uint64_t seed : {0, 1, 2, 3})
    {
      const auto                ranges = seed == 0 ?
                                           pdfe::pd::Ranges::aligned(all.size(), ranks, pdfe::parallel::reduction_block) :
                                           pdfe::pd::Ranges::random(all.size(), ranks, pdfe::parallel::reduction_block, seed);
      const std::uint64_t       first = ranges.first[rank], last = ranges.first[rank + 1];
      const pdfe::pd::Particles owned = pdfe::pd::particle_range(all, first, last);
      const double              d     = owned.diameter(owned.size(), world);
      EXPECT_EQ(std::memcmp(&d, &whole, sizeof(double)), 0) << "seed " << seed << ": " << d << " against " << whole;
    }
}
