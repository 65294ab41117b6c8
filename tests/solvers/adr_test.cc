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

TEST(Adr, IterationsDoNotDependOnTheLoadScale)
{
  // The problem is linear at small strain, and ADR's damping and test are
  // relative: a load k times larger gives k u in the same iterations. That
  // needs the force to keep its relative precision at small strain
  // (doc/theory.md §2, "Small strains"). Before, the force was formed from
  // x + u, whose round-off is 1e-16 of the coordinates: the bar at 1 Pa
  // (strain 1e-9) stopped at the 5,000 iterations below with a residual of
  // 4.5e-5, at 1e-6 Pa with 59 (u lay below the rounding of x), held at
  // 1e-12 m with 5.2e-3, against 260 iterations at 1 MPa and 285 at 1e-6 m.
  const Bar   bar(false);
  const auto &p     = bar.particles;
  const auto  solve = [&](const std::vector<double> &body_force, const solvers::FixedDofs &fixed,
                         std::vector<double> &u) {
    solvers::Parameters prm;
    prm.tolerance      = 1e-6;
    prm.max_iterations = 5000;
    solvers::AdrSolver adr(p, bar.family, bar.bonds, prm, bar.c0);
    u.assign(2 * p.size(), 0.);
    return adr.solve(body_force, fixed, fixed.dofs.empty(), u, nullptr);
  };
  // the relative L2 difference of u / scale from reference / reference_scale
  const auto difference = [](const std::vector<double> &u, const double scale, const std::vector<double> &reference,
                             const double reference_scale) {
    double num = 0, den = 0;
    for (std::size_t d = 0; d < u.size(); ++d)
      {
        num += std::pow(u[d] / scale - reference[d] / reference_scale, 2);
        den += std::pow(reference[d] / reference_scale, 2);
      }
    return std::sqrt(num / den);
  };

  // pure traction: 1 MPa (strain 1e-3), 1 Pa and 1e-6 Pa
  const auto traction = [&](const double scale, std::vector<double> &u) {
    std::vector<double> body_force = bar.body_force;
    for (double &b : body_force)
      b *= scale;
    const solvers::Result r = solve(body_force, {}, u);
    std::cout << "traction " << Bar::sigma * scale << " Pa: " << r.iterations << " iterations, residual " << r.residual
              << std::endl;
    return r;
  };
  std::vector<double>   u_mpa, u_pa, u_upa;
  const solvers::Result mpa = traction(1, u_mpa), pa = traction(1e-6, u_pa), upa = traction(1e-12, u_upa);
  ASSERT_TRUE(mpa.converged);
  EXPECT_TRUE(pa.converged) << "residual " << pa.residual;
  EXPECT_TRUE(upa.converged) << "residual " << upa.residual;
  // the geometric nonlinearity of the 1 MPa state (measured: 263 against 267
  // iterations, u / sigma 6.4e-5 apart); between 1 Pa and 1e-6 Pa only that
  // of strain 1e-9 (measured 1.6e-9)
  EXPECT_NEAR(pa.iterations, mpa.iterations, 0.1 * mpa.iterations);
  EXPECT_LT(difference(u_pa, 1e-6, u_mpa, 1), 1e-3);
  EXPECT_EQ(upa.iterations, pa.iterations);
  EXPECT_LT(difference(u_upa, 1e-12, u_pa, 1e-6), 1e-8);

  // held displacements: u_x = 0 at x = 0 and d at x = L, u_y = 0: 1e-6 m and 1e-12 m
  const auto held = [&](const double d) {
    solvers::FixedDofs fixed;
    for (unsigned int i = 0; i < p.size(); ++i)
      {
        const double x = p.position[2 * i];
        if (x < Bar::h || x > Bar::L - Bar::h)
          {
            fixed.dofs.push_back(2 * i);
            fixed.values.push_back(x < Bar::h ? 0. : d);
          }
        fixed.dofs.push_back(2 * i + 1);
        fixed.values.push_back(0.);
      }
    return fixed;
  };
  const std::vector<double> no_load(2 * p.size(), 0.);
  const solvers::Result     large = solve(no_load, held(1e-6), u_mpa);
  const solvers::Result     small = solve(no_load, held(1e-12), u_pa);
  std::cout << "held 1e-12 m: " << small.iterations << " iterations (1e-6 m: " << large.iterations << "), residual "
            << small.residual << ", u / d differs by " << difference(u_pa, 1e-12, u_mpa, 1e-6) << std::endl;
  ASSERT_TRUE(large.converged);
  EXPECT_TRUE(small.converged) << "residual " << small.residual;
  EXPECT_NEAR(small.iterations, large.iterations, 0.02 * large.iterations);
  EXPECT_LT(difference(u_pa, 1e-12, u_mpa, 1e-6), 1e-7); // measured 2.6e-9
}
