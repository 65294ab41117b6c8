// C1, C2 at the library level (doc/theory.md §18.5): ADR on the ranks'
// shares of a model relaxes to the serial solution bit for bit, in the
// same number of iterations, clamped and under pure traction (the gauge's
// three global reductions per iteration).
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

#include <cstring>

#include "meshes.h"

namespace
{
  const MPI_Comm   world = MPI_COMM_WORLD;
  constexpr double E = 72e9, thickness = 0.01, sigma = 1e7;

  struct Relaxation
  {
    pdfe::solvers::Result result;
    std::vector<double>   u;  ///< of the owned particles (serial: all)
  };

  /// ADR on the plate with a hole: traction sigma on x = max, and on x = min (pure traction) or x = min clamped
  void
  relax(const bool clamped, Relaxation &serial, Relaxation &distributed, pdfe::pd::LocalParticles &local)
  {
    dealii::Triangulation<2> tria;
    pdfe::test::plate_with_hole(tria);
    const pdfe::pd::Particles all   = pdfe::pd::make_particles(tria, thickness);
    const double              delta = 3 * all.reference_spacing();
    const pdfe::pd::Micromodulus c("huang", E, thickness, delta);
    std::vector<pdfe::scene::TractionLoad> tractions(clamped ? 1 : 2);
    tractions[0].boundary      = pdfe::mesh::BoundarySelector::parse("x=max", "test");
    tractions[0].normal_stress = sigma;
    if (!clamped)
      {
        tractions[1].boundary      = pdfe::mesh::BoundarySelector::parse("x=min", "test");
        tractions[1].normal_stress = sigma;
      }
    const std::vector<double> body_force = pdfe::pd::traction_body_force(tria, all, tractions);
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

    const pdfe::pd::Family family = pdfe::pd::build_family(all, delta);
    pdfe::pd::Bonds        bonds  = pdfe::pd::make_bonds(all, family, c, pdfe::pd::PartialVolume::paper);
    pdfe::pd::apply_stiffness_correction("tensor", all, family, E, bonds);
    serial.u.assign(2 * all.size(), 0.);
    serial.result = pdfe::solvers::AdrSolver(all, family, bonds, parameters, c.peak())
                      .solve(body_force, {held, std::vector<double>(held.size(), 0.)}, !clamped, serial.u, nullptr);

    const auto ranges = pdfe::pd::Ranges::aligned(all.size(), dealii::Utilities::MPI::n_mpi_processes(world),
                                                  pdfe::parallel::reduction_block);
    const unsigned int  rank  = dealii::Utilities::MPI::this_mpi_process(world);
    const std::uint64_t first = ranges.first[rank], last = ranges.first[rank + 1];
    local = pdfe::pd::distribute(pdfe::pd::particle_range(all, first, last), first, delta, world);
    const pdfe::pd::Halo halo(local, world);
    pdfe::pd::Bonds      local_bonds = pdfe::pd::make_bonds(local.particles, local.family, c, pdfe::pd::PartialVolume::paper);
    pdfe::pd::apply_stiffness_correction("tensor", local.particles, local.family, E, local_bonds, &halo);
    std::vector<double>       local_force(body_force.begin() + 2 * first, body_force.begin() + 2 * last);
    std::vector<unsigned int> local_held;
    for (const unsigned int d : held)
      if (d / 2 >= first && d / 2 < last)
        local_held.push_back(d - 2 * first);
    std::vector<double> u(2 * (local.n_owned + local.n_ghosts()), 0.);
    distributed.result = pdfe::solvers::AdrSolver(local, local_bonds, parameters, c.peak(), halo)
                           .solve(local_force, {local_held, std::vector<double>(local_held.size(), 0.)}, !clamped, u,
                                  nullptr);
    distributed.u.assign(u.begin(), u.begin() + 2 * local.n_owned);
  }
} // namespace

TEST(DistributedAdr, RelaxesToTheSerialBits)
{
  for (const bool clamped : {true, false})
    {
      Relaxation                      serial, distributed;
      pdfe::pd::LocalParticles local;
      relax(clamped, serial, distributed, local);
      const std::string what = clamped ? "clamped" : "pure traction";
      EXPECT_TRUE(serial.result.converged) << what;
      EXPECT_GT(serial.result.iterations, 100u) << what;
      EXPECT_EQ(distributed.result.converged, serial.result.converged) << what;
      EXPECT_EQ(distributed.result.iterations, serial.result.iterations) << what;
      EXPECT_EQ(std::memcmp(&distributed.result.residual, &serial.result.residual, sizeof(double)), 0) << what;
      ASSERT_EQ(distributed.u.size(), 2 * local.n_owned);
      EXPECT_TRUE(pdfe::test::same_bits(distributed.u.data(), serial.u.data() + 2 * local.first_owned,
                                        distributed.u.size()))
        << what;
    }
}
