// Adaptive dynamic relaxation: a bar under traction against the analytic
// solution, and results independent of the number of threads.
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/pd/loading.h>
#include <pdfe/solvers/adr.h>

#include <tbb/task_arena.h>

#include <gtest/gtest.h>

#include <cstring>
#include <grids.h>
#include <iostream>

using namespace pdfe;

namespace
{
  struct Bar
  {
    static constexpr double  L = 0.1, H = 0.02, h = 2e-3, E = 1e9, t = 1e-3, sigma = 1e6;
    dealii::Triangulation<2> tria;
    pd::Particles            particles;
    pd::Family               family;
    pd::Bonds                bonds;
    std::vector<double>      body_force;
    double                   c0 = 0;

    explicit Bar(const bool corrected)
    {
      test::uniform_grid(tria, 50, 10, h);
      particles          = pd::make_particles(tria, t);
      const double delta = 3 * particles.reference_spacing();
      family             = pd::build_family(particles, delta);
      const pd::Micromodulus c("huang", E, t, delta);
      c0    = c.peak();
      bonds = pd::make_bonds(particles, family, c, pd::PartialVolume::paper);
      if (corrected)
        pd::apply_stiffness_correction("energy", particles, family, E, bonds);
      std::vector<scene::TractionLoad> tractions(2);
      tractions[0].boundary      = mesh::BoundarySelector::parse("x=max", "test");
      tractions[1].boundary      = mesh::BoundarySelector::parse("x=min", "test");
      tractions[0].normal_stress = tractions[1].normal_stress = sigma;
      body_force                                              = pd::traction_body_force(tria, particles, tractions);
    }

    solvers::Result
    solve(std::vector<double> &u, const double tolerance) const
    {
      solvers::Parameters prm;
      prm.tolerance = tolerance;
      solvers::AdrSolver adr(particles, family, bonds, prm, c0);
      u.assign(2 * particles.size(), 0.);
      return adr.solve(body_force, {}, true, u, nullptr);
    }
  };
} // namespace

TEST(Adr, BarUnderTractionMatchesAnalyticDisplacement)
{
  // uniaxial strain: u_y = 0 everywhere, u_x = 0 on the first column, traction
  // sigma on x = max. With the energy correction the interior responds with the
  // continuum modulus C11 = E / (1 - nu^2), so u_x = sigma / C11 (x - x_0).
  const Bar          bar(true);
  const auto        &p   = bar.particles;
  const double       c11 = Bar::E / (1 - 1. / 9.);
  solvers::FixedDofs fixed;
  for (unsigned int i = 0; i < p.size(); ++i)
    {
      if (p.position[2 * i] < Bar::h)
        fixed.dofs.push_back(2 * i);
      fixed.dofs.push_back(2 * i + 1);
    }
  fixed.values.assign(fixed.dofs.size(), 0.);
  std::vector<double> body_force = bar.body_force;
  for (unsigned int i = 0; i < p.size(); ++i)
    if (p.position[2 * i] < Bar::h)
      body_force[2 * i] = 0; // the fixed end carries the reaction

  solvers::Parameters prm;
  prm.tolerance = 1e-8;
  solvers::AdrSolver  adr(p, bar.family, bar.bonds, prm, bar.c0);
  std::vector<double> u(2 * p.size(), 0.);
  const auto          result = adr.solve(body_force, fixed, false, u, nullptr);
  ASSERT_TRUE(result.converged) << "residual " << result.residual;

  // the interior strain: least-squares slope of u_x over 0.02 < x < 0.08
  double num = 0, den = 0, sx = 0, su = 0, sxx = 0, sxu = 0, n = 0;
  for (unsigned int i = 0; i < p.size(); ++i)
    {
      const double x     = p.position[2 * i];
      const double exact = Bar::sigma / c11 * (x - Bar::h / 2);
      num += std::pow(u[2 * i] - exact, 2);
      den += exact * exact;
      EXPECT_EQ(u[2 * i + 1], 0.);
      if (x > 0.02 && x < 0.08)
        {
          sx += x, su += u[2 * i], sxx += x * x, sxu += x * u[2 * i], n += 1;
        }
    }
  const double error  = std::sqrt(num / den);
  const double strain = (n * sxu - sx * su) / (n * sxx - sx * sx);
  std::cout << "bar: " << result.iterations << " iterations, interior strain " << strain / (Bar::sigma / c11)
            << " x analytic, relative L2 error " << error << std::endl;
  EXPECT_NEAR(strain, Bar::sigma / c11, 0.01 * Bar::sigma / c11);
  // measured 1.5 %: the gap between the held column and its neighbours is
  // stiffer than the bulk (a PD boundary-layer effect), shifting u by ~0.7 h eps
  EXPECT_LT(error, 0.02);
}

TEST(Adr, ResultsDoNotDependOnThreadCount)
{
  const Bar           bar(false);
  std::vector<double> u1, u2;
  solvers::Result     r1, r2;
  tbb::task_arena(1).execute([&] { r1 = bar.solve(u1, 1e-5); });
  tbb::task_arena(2).execute([&] { r2 = bar.solve(u2, 1e-5); });
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(r1.residual, r2.residual);
  ASSERT_EQ(u1.size(), u2.size());
  EXPECT_EQ(std::memcmp(u1.data(), u2.data(), u1.size() * sizeof(double)), 0);
}
