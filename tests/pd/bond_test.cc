// Bond-level physics: force of one bond, partial volumes, critical stretch,
// and the discrete bulk stiffness of doc/theory.md §9.
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/pd/force.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/base/quadrature_lib.h>

#include <gtest/gtest.h>

#include <grids.h>

using namespace pdfe;

TEST(Bond, TwoParticleForceMatchesHandFormula)
{
  // two unit-thickness cells side by side; horizon covers the pair
  pd::Particles p;
  p.thickness = 0.01;
  p.position  = {0, 0, 0.003, 0.004}; // |xi| = 5 mm
  p.area      = {1e-5, 2e-5};
  for (const double s : p.area)
    {
      p.volume.push_back(s * p.thickness);
      p.radius.push_back(std::sqrt(s / M_PI));
    }
  const double     delta = 0.008, E = 70e9;
  const pd::Family family = pd::build_family(p, delta);
  ASSERT_EQ(family.n_entries(), 2u);
  const pd::Micromodulus c("huang", E, p.thickness, delta);
  const pd::Bonds        bonds = pd::make_bonds(p, family, c, pd::PartialVolume::paper);

  const double u[4] = {1e-6, -2e-6, 4e-6, 3e-6};
  double       y[2] = {0.003 + u[2] - u[0], 0.004 + u[3] - u[1]};
  const double xi = 0.005, l = std::hypot(y[0], y[1]);
  const double s = (l - xi) / xi;
  // (8) and (14): |xi| <= delta - R_j, so beta = 1
  const double c_xi =
    315 * E / (8 * M_PI * p.thickness * std::pow(delta, 3)) * std::pow(1 - std::pow(xi / delta, 2), 2);
  // the stored stiffness c V_j / |xi| is kept in single precision
  EXPECT_NEAR(bonds.stiffness[0], c_xi * p.volume[1] / xi, 1e-7 * c_xi * p.volume[1] / xi);
  EXPECT_NEAR(bonds.stiffness[1], c_xi * p.volume[0] / xi, 1e-7 * c_xi * p.volume[0] / xi);
  // (7): f = c s V_j along y / |y|, with the stored stiffness; the kernel
  // keeps xi in single precision (a relative change of the bond's direction
  // and length below 6e-8, so of this force below 2e-7)
  const double        expected_on_0 = bonds.stiffness[0] * xi * s;
  std::vector<double> f(4);
  pd::ForceKernel(p, family, bonds).compute({u[0], u[1], u[2], u[3]}, std::vector<double>(4, 0.), f);
  EXPECT_NEAR(f[0], expected_on_0 * y[0] / l, 2e-7 * std::abs(expected_on_0));
  EXPECT_NEAR(f[1], expected_on_0 * y[1] / l, 2e-7 * std::abs(expected_on_0));
  // the reaction on particle 1 carries V_0 instead of V_1
  const double expected_on_1 = -bonds.stiffness[1] * xi * s;
  EXPECT_NEAR(f[2], expected_on_1 * y[0] / l, 2e-7 * std::abs(expected_on_1));
  EXPECT_NEAR(f[3], expected_on_1 * y[1] / l, 2e-7 * std::abs(expected_on_1));
}

TEST(Bond, ReferenceStateIsForceFree)
{
  dealii::Triangulation<2> tria;
  test::uniform_grid(tria, 20, 20, 1e-3);
  dealii::GridTools::distort_random(0.3, tria, true, 3);
  const pd::Particles    p      = pd::make_particles(tria, 1e-3);
  const double           delta  = 4 * p.reference_spacing();
  const pd::Family       family = pd::build_family(p, delta);
  const pd::Micromodulus c("huang", 30e9, 1e-3, delta);
  const pd::Bonds        bonds = pd::make_bonds(p, family, c, pd::PartialVolume::paper);
  std::vector<double>    f(2 * p.size()), zero(2 * p.size(), 0.);
  // the stretch comes from u_j - u_i, not from x + u: at rest it is exactly 0
  pd::ForceKernel(p, family, bonds).compute(zero, zero, f);
  for (const double fi : f)
    EXPECT_EQ(fi, 0.);
}

TEST(Bond, KernelIsThePostprocessingForceAtAnyStrain)
{
  // the force kernel and internal_force_density (reactions, stresses) are one
  // formula on the single-precision xi (doc/theory.md §2, §15), at a strain of
  // 1e-3 as at 1e-12; before the xi went through memory, GCC 12's -O3 kept
  // the double xi in one of them (1e-10 apart)
  dealii::Triangulation<2> tria;
  test::uniform_grid(tria, 12, 10, 1e-3);
  dealii::GridTools::distort_random(0.3, tria, true, 5);
  const pd::Particles    p      = pd::make_particles(tria, 1e-3);
  const pd::Family       family = pd::build_family(p, 3 * p.reference_spacing());
  const pd::Micromodulus c("huang", 30e9, 1e-3, family.horizon);
  const pd::Bonds        bonds = pd::make_bonds(p, family, c, pd::PartialVolume::paper);
  const pd::ForceKernel  kernel(p, family, bonds);
  for (const double strain : {1e-3, 1e-12})
    {
      std::vector<double> u(2 * p.size()), zero(2 * p.size(), 0.), f(2 * p.size());
      for (std::size_t d = 0; d < u.size(); ++d)
        u[d] = strain * 1e-3 * std::sin(1.7 * d);
      kernel.compute(u, zero, f);
      double largest = 0;
      for (const double v : f)
        largest = std::max(largest, std::abs(v));
      ASSERT_GT(largest, 0.);
      for (unsigned int i = 0; i < p.size(); ++i)
        {
          const auto expected = pd::internal_force_density(p.position, family, bonds, u, i);
          // bitwise in the plain loop; the AVX-512 kernel's square root differs in the last bits
          EXPECT_NEAR(f[2 * i], expected[0], 1e-14 * largest) << "particle " << i << " at strain " << strain;
          EXPECT_NEAR(f[2 * i + 1], expected[1], 1e-14 * largest) << "particle " << i << " at strain " << strain;
        }
    }
}

TEST(Bond, PartialVolumeLimits)
{
  const double delta = 3, r = 0.5;
  EXPECT_EQ(pd::partial_volume_factor(1.0, delta, r), 1.0);
  EXPECT_EQ(pd::partial_volume_factor(delta - r, delta, r), 1.0);
  EXPECT_DOUBLE_EQ(pd::partial_volume_factor(delta, delta, r), 0.5);
  EXPECT_NEAR(pd::partial_volume_factor(delta + r, delta, r), 0.0, 1e-15);
  EXPECT_EQ(pd::partial_volume_factor(delta + r + 1e-9, delta, r), 0.0);
  // linear in between, continuous at both ends
  EXPECT_NEAR(pd::partial_volume_factor(delta - r + 1e-12, delta, r), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(pd::partial_volume_factor(delta + 0.25, delta, r), 0.25);
}

namespace
{
  /// G0 by Gauss quadrature of (10): 2 t int_0^d int_z^d int_0^acos(z/xi) c s0^2 xi/2 xi dtheta dxi dz,
  /// with xi = z + (d - z) w^2 to absorb the square-root behaviour of acos(z/xi) at xi = z.
  double
  integrated_fracture_energy(const pd::Micromodulus &c, double delta, double s0, double t)
  {
    const dealii::QGauss<1> q(40);
    double                  g = 0;
    for (unsigned int a = 0; a < q.size(); ++a)
      {
        const double z = delta * q.point(a)[0];
        for (unsigned int b = 0; b < q.size(); ++b)
          {
            const double w  = q.point(b)[0];
            const double xi = z + (delta - z) * w * w;
            g += q.weight(a) * delta * q.weight(b) * 2 * (delta - z) * w * c(xi) * s0 * s0 * xi / 2 * xi *
                 std::acos(z / xi);
          }
      }
    return 2 * t * g;
  }
} // namespace

TEST(Bond, CriticalStretchClosedFormsMatchIntegral)
{
  const double E = 30e9, t = 2e-3, delta = 1.5e-3, G0 = 110;
  for (const auto &kernel : pd::MicromodulusRegistry::entries())
    {
      const pd::Micromodulus c(kernel.name, E, t, delta);
      const double           s0 = c.critical_stretch(G0);
      EXPECT_NEAR(integrated_fracture_energy(c, delta, s0, t), G0, 1e-6 * G0) << kernel.name;
    }
  // the paper's rounded constant gives a 1.3 % larger s0 for the Huang kernel
  const pd::Micromodulus huang("huang", E, t, delta);
  EXPECT_NEAR(huang.critical_stretch(G0, true) / huang.critical_stretch(G0), std::sqrt((105. / 64) / (8. / 5)), 1e-12);
  EXPECT_NEAR(huang.critical_stretch(G0, true) / huang.critical_stretch(G0), 1.0127, 1e-4);
}

namespace
{
  /// W_PD / W_continuum of the centre particle of a uniform grid under the
  /// uniform strain (exx, eyy, exy).
  double
  energy_ratio(const double m, const std::string &correction, const double exx, const double eyy, const double exy = 0)
  {
    const double             h = 1e-3, E = 30e9, t = 1e-3, nu = 1. / 3.;
    dealii::Triangulation<2> tria;
    test::uniform_grid(tria, 31, 31, h);
    const pd::Particles    p      = pd::make_particles(tria, t);
    const double           delta  = m * p.reference_spacing();
    const pd::Family       family = pd::build_family(p, delta);
    const pd::Micromodulus c("huang", E, t, delta);
    pd::Bonds              bonds = pd::make_bonds(p, family, c, pd::PartialVolume::paper);
    pd::apply_stiffness_correction(correction, p, family, E, bonds);
    std::vector<double> u(2 * p.size());
    for (unsigned int i = 0; i < p.size(); ++i)
      {
        u[2 * i]     = exx * p.position[2 * i] + exy * p.position[2 * i + 1];
        u[2 * i + 1] = eyy * p.position[2 * i + 1] + exy * p.position[2 * i];
      }
    const unsigned int centre = test::closest_particle(p, dealii::Point<2>(15.5 * h, 15.5 * h));
    const double       w      = pd::energy_density(p, family, bonds, u)[centre];
    const double       w_cont =
      E / (2 * (1 - nu * nu)) * (exx * exx + eyy * eyy + 2 * nu * exx * eyy) + 2 * E / (2 * (1 + nu)) * exy * exy;
    return w / w_cont;
  }
} // namespace

TEST(Bond, DiscreteBulkStiffnessMatchesSpecTable)
{
  // doc/theory.md §9: Huang kernel with partial volumes, isotropic strain, uniform grid
  const std::vector<std::pair<double, double>> table = {{2, 0.16}, {3, 0.90}, {4, 0.90}, {5, 0.99}, {8, 0.99}};
  for (const auto &[m, expected] : table)
    {
      const double ratio = energy_ratio(m, "none", 1e-6, 1e-6);
      std::cout << "m = " << m << ": W_PD/W = " << ratio << std::endl;
      EXPECT_NEAR(ratio, expected, 0.005) << "m = " << m;
    }
}

TEST(Bond, EnergyCorrectionGivesContinuumEnergy)
{
  const std::string energy = "energy";
  for (const double m : {2., 3., 5.})
    {
      // exact under the calibration strains, on an interior particle, up to
      // the single-precision storage of the stiffness (6e-8 per bond)
      EXPECT_NEAR(energy_ratio(m, energy, 1e-3, 0), 1.0, 1e-7) << "m = " << m;
      EXPECT_NEAR(energy_ratio(m, energy, 0, 1e-3), 1.0, 1e-7) << "m = " << m;
      // isotropic strain is not a calibration state: the square lattice's
      // effective Poisson ratio stays low (printed, for the record)
      std::cout << "m = " << m
                << ": energy-corrected W_PD/W under isotropic strain = " << energy_ratio(m, energy, 1e-3, 1e-3)
                << std::endl;
    }
}

TEST(Bond, TensorCorrectionGivesContinuumEnergyUnderAnyStrain)
{
  const std::string tensor = "tensor";
  // small strains: the fit is on the linearised energy
  const double e = 1e-7;
  for (const double m : {3., 4., 5.})
    {
      EXPECT_NEAR(energy_ratio(m, tensor, e, 0), 1.0, 1e-6) << "m = " << m;
      EXPECT_NEAR(energy_ratio(m, tensor, 0, e), 1.0, 1e-6) << "m = " << m;
      EXPECT_NEAR(energy_ratio(m, tensor, e, e), 1.0, 1e-6) << "m = " << m;
      EXPECT_NEAR(energy_ratio(m, tensor, e, -0.3 * e, 0.7 * e), 1.0, 1e-6) << "m = " << m;
      EXPECT_NEAR(energy_ratio(m, tensor, 0, 0, e), 1.0, 1e-6) << "m = " << m;
    }
}
