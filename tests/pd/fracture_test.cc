// Fracture building blocks: reverse entries, pre-crack cutting, brittle
// breaking of over-stretched bonds and its energy, the worst stretch ratio,
// and the damage (16). Every expectation is computed independently here from
// the particle geometry.
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>

#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <grids.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <utility>
#include <vector>

using namespace pdfe;

namespace
{
  constexpr double E         = 30e9; // [Pa]
  constexpr double thickness = 1e-3; // [m]
  constexpr double G0        = 100;  // [J/m^2]

  /// Particles, families and bonds of an nx x ny grid of cells of size h,
  /// optionally distorted; horizon m dx_r; s0 from G0.
  struct Body
  {
    pd::Particles particles;
    pd::Family    family;
    pd::Bonds     bonds;
    double        s0 = 0;
    double        h  = 0;
    pd::BondLaw   law; ///< brittle at s0

    unsigned int
    size() const
    {
      return particles.size();
    }
    double
    x(const unsigned int i) const
    {
      return particles.position[2 * i];
    }
    double
    y(const unsigned int i) const
    {
      return particles.position[2 * i + 1];
    }
  };

  Body
  make_body(const unsigned int nx, const unsigned int ny, const double h, const double distortion = 0,
            const double m = 5)
  {
    dealii::Triangulation<2> tria;
    test::uniform_grid(tria, nx, ny, h);
    if (distortion > 0)
      dealii::GridTools::distort_random(distortion, tria, true, 5);
    Body body;
    body.h             = h;
    body.particles     = pd::make_particles(tria, thickness);
    const double delta = m * body.particles.reference_spacing();
    body.family        = pd::build_family(body.particles, delta);
    const pd::Micromodulus c("huang", E, thickness, delta);
    body.bonds = pd::make_bonds(body.particles, body.family, c, pd::PartialVolume::paper);
    body.s0    = c.critical_stretch(G0);
    body.law   = pd::BondLaw::brittle(body.s0, body.family.n_entries());
    return body;
  }

  /// Whether bond (i, j) = family entry @p b carries force (the count of broken bonds counts only those).
  bool
  carries_force(const Body &body, const std::size_t b)
  {
    const unsigned int i = body.family.owner(b);
    const unsigned int j = body.family.neighbours[b];
    for (std::size_t r = body.family.offsets[j]; r < body.family.offsets[j + 1]; ++r)
      if (body.family.neighbours[r] == i)
        return body.bonds.stiffness[b] > 0 || body.bonds.stiffness[r] > 0;
    return body.bonds.stiffness[b] > 0;
  }

  /// The stretch of bond (i, j) under the displacement u, from scratch.
  double
  stretch_of(const Body &body, const std::vector<double> &u, const unsigned int i, const unsigned int j)
  {
    const double xi0 = body.x(j) - body.x(i), xi1 = body.y(j) - body.y(i);
    const double y0 = xi0 + (u[2 * j] - u[2 * i]), y1 = xi1 + (u[2 * j + 1] - u[2 * i + 1]);
    const double l0 = std::sqrt(xi0 * xi0 + xi1 * xi1);
    return (std::sqrt(y0 * y0 + y1 * y1) - l0) / l0;
  }

  /// The displacement u(x) = f(x, y), 2 values per particle.
  template <typename F>
  std::vector<double>
  displacement(const Body &body, const F &f)
  {
    std::vector<double> u(2 * body.size());
    for (unsigned int i = 0; i < body.size(); ++i)
      {
        const auto [ux, uy] = f(body.x(i), body.y(i));
        u[2 * i]            = ux;
        u[2 * i + 1]        = uy;
      }
    return u;
  }

  /// The family entry (i, j), by a linear search (independent of reverse_entries).
  std::size_t
  entry_of(const pd::Family &family, const unsigned int i, const unsigned int j)
  {
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      if (family.neighbours[b] == j)
        return b;
    return family.n_entries();
  }

  /// Orientation of c with respect to the line a -> b (twice the signed area).
  double
  orientation(const dealii::Point<2> &a, const dealii::Point<2> &b, const dealii::Point<2> &c)
  {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  }

  /// Whether [p, q] and [a, b] properly cross (each strictly separates the other's end points).
  bool
  proper_crossing(const dealii::Point<2> &p, const dealii::Point<2> &q, const dealii::Point<2> &a,
                  const dealii::Point<2> &b)
  {
    return orientation(p, q, a) * orientation(p, q, b) < 0 && orientation(a, b, p) * orientation(a, b, q) < 0;
  }

  /// Distance from c to the segment [a, b].
  double
  distance_to_segment(const dealii::Point<2> &a, const dealii::Point<2> &b, const dealii::Point<2> &c)
  {
    const dealii::Tensor<1, 2> ab = b - a;
    const double               t  = std::clamp((c - a) * ab / ab.norm_square(), 0., 1.);
    return (c - (a + t * ab)).norm();
  }

  dealii::Point<2>
  point(const Body &body, const unsigned int i)
  {
    return dealii::Point<2>(body.x(i), body.y(i));
  }

  /// Whether the reference bond (i, j) crosses one of the cracks, brute force.
  bool
  crosses(const Body &body, const std::vector<pd::Polyline> &cracks, const unsigned int i, const unsigned int j)
  {
    for (const auto &crack : cracks)
      for (std::size_t k = 0; k + 1 < crack.size(); ++k)
        if (proper_crossing(point(body, i), point(body, j), crack[k], crack[k + 1]))
          return true;
    return false;
  }

  /// The partial-volume factor (14), written out again.
  double
  beta(const double xi, const double delta, const double r)
  {
    if (xi <= delta - r)
      return 1;
    return std::max(0., std::min(1., (delta + r - xi) / (2 * r)));
  }
} // namespace

TEST(Fracture, ReverseEntriesPairTheTwoDirections)
{
  const Body  body    = make_body(12, 10, 1e-3, 0.3);
  const auto &family  = body.family;
  const auto  reverse = pd::reverse_entries(family);
  ASSERT_EQ(reverse.size(), family.n_entries());
  ASSERT_GT(family.n_entries(), 0u);
  std::vector<unsigned int> hits(family.n_entries(), 0);
  for (unsigned int i = 0; i < family.n_particles(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j = family.neighbours[b];
        ASSERT_LT(reverse[b], family.n_entries());
        // reverse[b] lies in row j and points back to i
        EXPECT_GE(reverse[b], family.offsets[j]) << "entry " << b;
        EXPECT_LT(reverse[b], family.offsets[j + 1]) << "entry " << b;
        EXPECT_EQ(family.neighbours[reverse[b]], i) << "entry " << b;
        EXPECT_EQ(reverse[b], entry_of(family, j, i)) << "entry " << b;
        EXPECT_EQ(reverse[reverse[b]], b) << "entry " << b;
        ++hits[reverse[b]];
      }
  // a permutation: every entry is the reverse of exactly one entry
  for (std::size_t b = 0; b < hits.size(); ++b)
    EXPECT_EQ(hits[b], 1u) << "entry " << b;
}

TEST(Fracture, BondBreaksExactlyAtCriticalStretchAndNeverHeals)
{
  const Body                      base    = make_body(10, 8, 1e-3);
  const auto                     &family  = base.family;
  const double                    s0      = base.s0;
  const auto                      reverse = pd::reverse_entries(family);
  const std::vector<std::uint8_t> no_mask;
  ASSERT_GT(s0, 0);
  const auto stretched = [&](const double eps) {
    return displacement(base, [eps](const double x, const double) { return std::pair(eps * x, 0.); });
  };
  // stretch of (i, j) under u = eps x, from the geometry: |y| = |((1 + eps) xi_x, xi_y)|
  const auto stretch_under = [&](const double eps, const unsigned int i, const unsigned int j) {
    const double xi0 = base.x(j) - base.x(i), xi1 = base.y(j) - base.y(i);
    return std::hypot((1 + eps) * xi0, xi1) / std::hypot(xi0, xi1) - 1;
  };
  std::vector<std::size_t> broken;

  // just below s0: the bonds along x are the most stretched, s = eps < s0
  {
    pd::Bonds  bonds = base.bonds;
    const auto b     = pd::break_overstretched(base.particles, family, reverse, stretched((1 - 1e-9) * s0), base.law,
                                               no_mask, bonds, broken);
    EXPECT_EQ(b.n_broken, 0u);
    EXPECT_EQ(b.energy, 0.);
    EXPECT_TRUE(broken.empty());
    EXPECT_EQ(std::count(bonds.intact.begin(), bonds.intact.end(), 0), 0);
  }

  // just above s0: exactly the bonds whose stretch exceeds s0
  const double          eps   = (1 + 1e-9) * s0;
  pd::Bonds             bonds = base.bonds;
  std::set<std::size_t> expected_entries;
  std::size_t           expected_pairs = 0, along_x = 0, expected_carrying = 0;
  for (unsigned int i = 0; i < base.size(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j = family.neighbours[b];
        const double       s = stretch_under(eps, i, j);
        // the classification is not decided by round-off
        ASSERT_GT(std::abs(s - s0), 1e-11 * s0) << i << " " << j;
        if (s > s0)
          {
            expected_entries.insert(b);
            expected_pairs += i < j;
            expected_carrying += i < j && carries_force(base, b);
          }
        along_x += (i < j && std::abs(base.y(j) - base.y(i)) < 1e-9 * base.h);
      }
  // only bonds along x are stretched beyond eps cos^2 < s0
  EXPECT_EQ(expected_pairs, along_x);
  ASSERT_GT(expected_pairs, 0u);
  ASSERT_LT(expected_pairs, family.n_entries() / 2);

  const auto first =
    pd::break_overstretched(base.particles, family, reverse, stretched(eps), base.law, no_mask, bonds, broken);
  // every over-stretched pair breaks; only the force-carrying ones count
  ASSERT_LT(expected_carrying, expected_pairs);
  EXPECT_EQ(first.n_broken, expected_carrying);
  EXPECT_EQ(first.carrying.size(), expected_carrying);
  EXPECT_EQ(broken.size(), 2 * expected_pairs);
  EXPECT_EQ(std::set<std::size_t>(broken.begin(), broken.end()), expected_entries);
  for (unsigned int i = 0; i < base.size(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const bool should_break = expected_entries.count(b) > 0;
        // both directions
        EXPECT_EQ(expected_entries.count(entry_of(family, family.neighbours[b], i)) > 0, should_break);
        EXPECT_EQ(bonds.intact[b], should_break ? 0 : 1) << "entry " << b;
        EXPECT_EQ(bonds.stiffness[b], should_break ? 0.f : base.bonds.stiffness[b]) << "entry " << b;
      }

  // back to the reference state: no healing, nothing new
  const pd::Bonds after_first = bonds;
  const auto      unloaded =
    pd::break_overstretched(base.particles, family, reverse, std::vector<double>(2 * base.size(), 0.), base.law,
                            no_mask, bonds, broken);
  EXPECT_EQ(unloaded.n_broken, 0u);
  EXPECT_TRUE(broken.empty());
  EXPECT_EQ(bonds.intact, after_first.intact);
  EXPECT_EQ(bonds.stiffness, after_first.stiffness);
  // reloading does not break the broken bonds a second time
  const auto reloaded =
    pd::break_overstretched(base.particles, family, reverse, stretched(eps), base.law, no_mask, bonds, broken);
  EXPECT_EQ(reloaded.n_broken, 0u);
  EXPECT_EQ(reloaded.energy, 0.);
  EXPECT_EQ(bonds.intact, after_first.intact);

  // compression never breaks a bond, however large
  for (const double c : {-10 * s0, -1000 * s0, -0.5, -0.9})
    {
      pd::Bonds  fresh = base.bonds;
      const auto b =
        pd::break_overstretched(base.particles, family, reverse, stretched(c), base.law, no_mask, fresh, broken);
      EXPECT_EQ(b.n_broken, 0u) << "eps = " << c;
      EXPECT_EQ(std::count(fresh.intact.begin(), fresh.intact.end(), 0), 0) << "eps = " << c;
    }
  // isotropic compression too
  {
    pd::Bonds  fresh = base.bonds;
    const auto u     = displacement(base, [](const double x, const double y) { return std::pair(-0.3 * x, -0.3 * y); });
    EXPECT_EQ(pd::break_overstretched(base.particles, family, reverse, u, base.law, no_mask, fresh, broken).n_broken,
              0u);
  }
}

TEST(Fracture, BreakingEnergyIsTheStrainEnergyOfTheBrokenPairs)
{
  // distorted cells: V_i != V_j and k_ij != k_ji (paper partial volumes)
  const Body   base    = make_body(14, 12, 1e-3, 0.3);
  const auto  &family  = base.family;
  const double s0      = base.s0;
  const double L       = 14e-3;
  const auto   reverse = pd::reverse_entries(family);
  // a non-uniform field: stretch up to ~3 s0, a spread of broken stretches
  const auto u     = displacement(base, [&](const double x, const double y) {
    return std::pair(1.5 * s0 * x * x / L + 0.4 * s0 * y, 0.7 * s0 * x * y / L - 0.2 * s0 * y);
  });
  pd::Bonds  bonds = base.bonds;

  double                expected_energy = 0;
  std::size_t           expected_pairs  = 0;
  std::set<std::size_t> expected_entries;
  bool                  asymmetric = false;
  for (unsigned int i = 0; i < base.size(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j = family.neighbours[b];
        const double       s = stretch_of(base, u, i, j);
        ASSERT_GT(std::abs(s - s0), 1e-9 * s0);
        if (!(s > s0))
          continue;
        expected_entries.insert(b);
        if (j < i)
          continue;
        const std::size_t r   = entry_of(family, j, i);
        const double      xi  = std::hypot(base.x(j) - base.x(i), base.y(j) - base.y(i));
        const double      e   = s * xi; // |y| - |xi|
        const double      kij = base.bonds.stiffness[b], kji = base.bonds.stiffness[r];
        asymmetric |= std::abs(base.particles.volume[i] * kij - base.particles.volume[j] * kji) >
                      1e-3 * base.particles.volume[i] * kij;
        expected_energy += (base.particles.volume[i] * kij + base.particles.volume[j] * kji) * e * e / 4;
        expected_pairs += kij > 0 || kji > 0;
      }
  ASSERT_GT(expected_pairs, 10u);
  ASSERT_LT(expected_pairs, family.n_entries() / 2);
  ASSERT_TRUE(asymmetric); // the two halves of the energy differ somewhere

  std::vector<std::size_t> broken;
  const auto breakage = pd::break_overstretched(base.particles, family, reverse, u, base.law, {}, bonds, broken);
  EXPECT_EQ(breakage.n_broken, expected_pairs);
  EXPECT_EQ(std::set<std::size_t>(broken.begin(), broken.end()), expected_entries);
  EXPECT_GT(breakage.energy, 0);
  EXPECT_NEAR(breakage.energy, expected_energy, 1e-12 * expected_energy);
  // the stiffness is read before the bond breaks: a second pass finds nothing
  const auto again = pd::break_overstretched(base.particles, family, reverse, u, base.law, {}, bonds, broken);
  EXPECT_EQ(again.n_broken, 0u);
  EXPECT_EQ(again.energy, 0.);
}

TEST(Fracture, PreCrackCutsExactlyTheBondsThatCrossIt)
{
  const double h      = 1e-3;
  const Body   base   = make_body(16, 14, h, 0.3);
  const auto  &family = base.family;
  // a kinked crack entering from the left edge, tip inside the body, and a
  // second, straight one in the upper right
  const std::vector<pd::Polyline> cracks = {
    {dealii::Point<2>(-1.31 * h, 7.37 * h), dealii::Point<2>(5.213 * h, 8.129 * h),
     dealii::Point<2>(8.771 * h, 5.917 * h), dealii::Point<2>(10.43 * h, 6.58 * h)},
    {dealii::Point<2>(11.23 * h, 11.66 * h), dealii::Point<2>(14.39 * h, 9.23 * h)}};
  // no particle on a crack, no crack vertex on a bond: the brute force is unambiguous
  for (const auto &crack : cracks)
    for (std::size_t k = 0; k + 1 < crack.size(); ++k)
      for (unsigned int i = 0; i < base.size(); ++i)
        {
          ASSERT_GT(distance_to_segment(crack[k], crack[k + 1], point(base, i)), 1e-4 * h);
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              ASSERT_GT(distance_to_segment(point(base, i), point(base, j), crack[k]), 1e-4 * h)
                << "vertex " << k << " of a crack on bond " << i << " - " << j;
              ASSERT_GT(distance_to_segment(point(base, i), point(base, j), crack[k + 1]), 1e-4 * h);
            }
        }

  pd::Bonds         bonds          = base.bonds;
  const std::size_t n              = pd::cut_bonds(base.particles, family, cracks, bonds);
  std::size_t       expected_pairs = 0, broken_entries = 0;
  for (unsigned int i = 0; i < base.size(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j     = family.neighbours[b];
        const bool         cross = crosses(base, cracks, i, j);
        expected_pairs += cross && i < j;
        broken_entries += !bonds.intact[b];
        EXPECT_EQ(bonds.intact[b], cross ? 0 : 1) << "bond " << i << " - " << j;
        EXPECT_EQ(bonds.stiffness[b], cross ? 0.f : base.bonds.stiffness[b]) << "bond " << i << " - " << j;
      }
  ASSERT_GT(expected_pairs, 20u);
  EXPECT_EQ(n, expected_pairs);
  EXPECT_EQ(broken_entries, 2 * n);
  // cutting again breaks nothing more
  EXPECT_EQ(pd::cut_bonds(base.particles, family, cracks, bonds), 0u);

  // cracks outside the body (one bending round its lower right corner) cut nothing
  pd::Bonds                       untouched = base.bonds;
  const std::vector<pd::Polyline> outside   = {
      {dealii::Point<2>(-3 * h, -2 * h), dealii::Point<2>(20 * h, -0.7 * h), dealii::Point<2>(25 * h, 18 * h)},
      {dealii::Point<2>(-0.2 * h, 14.3 * h), dealii::Point<2>(16.4 * h, 15.1 * h)}};
  EXPECT_EQ(pd::cut_bonds(base.particles, family, outside, untouched), 0u);
  EXPECT_EQ(untouched.intact, base.bonds.intact);
  EXPECT_EQ(untouched.stiffness, base.bonds.stiffness);
  // nor does an empty list
  EXPECT_EQ(pd::cut_bonds(base.particles, family, {}, untouched), 0u);
}

TEST(Fracture, DamageCountsTheBrokenFamilyVolume)
{
  const double       h  = 1e-3;
  const unsigned int nx = 20, ny = 20;
  const Body         base   = make_body(nx, ny, h);
  const auto        &family = base.family;
  const double       delta  = family.horizon;

  // intact: no damage anywhere
  for (const double d : pd::damage(base.particles, family, base.bonds))
    EXPECT_EQ(d, 0.);

  // all bonds of one particle broken: damage 1 there, and on each neighbour
  // the fraction of its family weight that bond carried
  {
    pd::Bonds          bonds = base.bonds;
    const unsigned int p     = test::closest_particle(base.particles, dealii::Point<2>(6.5 * h, 13.5 * h));
    for (std::size_t b = family.offsets[p]; b < family.offsets[p + 1]; ++b)
      {
        pd::break_bond(bonds, b);
        pd::break_bond(bonds, entry_of(family, family.neighbours[b], p));
      }
    const auto d = pd::damage(base.particles, family, bonds);
    EXPECT_EQ(d[p], 1.);
    for (unsigned int i = 0; i < base.size(); ++i)
      {
        if (i == p)
          continue;
        const std::size_t r     = entry_of(family, i, p);
        double            total = 0;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          total += beta(pd::reference_length(base.particles.position, i, family.neighbours[b]), delta,
                        base.particles.radius[family.neighbours[b]]) *
                   base.particles.volume[family.neighbours[b]];
        const double expected = r == family.n_entries() ? 0. :
                                                          beta(pd::reference_length(base.particles.position, i, p),
                                                               delta, base.particles.radius[p]) *
                                                            base.particles.volume[p] / total;
        EXPECT_NEAR(d[i], expected, 1e-12) << "particle " << i;
      }
  }

  // a straight crack through the middle, x = nx h / 2, across the whole height
  const double                    xc     = nx / 2 * h;
  const std::vector<pd::Polyline> cracks = {{dealii::Point<2>(xc, -h), dealii::Point<2>(xc, (ny + 1) * h)}};
  pd::Bonds                       bonds  = base.bonds;
  ASSERT_GT(pd::cut_bonds(base.particles, family, cracks, bonds), 0u);
  const auto d = pd::damage(base.particles, family, bonds);
  // on both sides, an interior particle next to the crack and one further away
  for (const double x : {xc - 0.5 * h, xc + 0.5 * h, xc - 1.5 * h, xc + 2.5 * h, xc - 6.5 * h})
    {
      const unsigned int i = test::closest_particle(base.particles, dealii::Point<2>(x, 10.5 * h));
      // the family weight across the crack, (14) and (16) by hand
      double across = 0, total = 0;
      for (unsigned int j = 0; j < base.size(); ++j)
        {
          if (j == i)
            continue;
          const double xi = std::hypot(base.x(j) - base.x(i), base.y(j) - base.y(i));
          if (!(xi < delta + std::max(base.particles.radius[i], base.particles.radius[j])))
            continue;
          const double w = beta(xi, delta, base.particles.radius[j]) * base.particles.volume[j];
          total += w;
          if ((base.x(i) < xc) != (base.x(j) < xc))
            across += w;
        }
      const double fraction = across / total;
      EXPECT_NEAR(d[i], fraction, 1e-12) << "x = " << x / h << " h";
      // and close to the continuum value: the circular segment of the horizon
      // disc beyond the crack, at distance a from its centre
      const double a = std::abs(base.x(i) - xc);
      const double continuum =
        a >= delta ?
          0. :
          (delta * delta * std::acos(a / delta) - a * std::sqrt(delta * delta - a * a)) / (M_PI * delta * delta);
      std::cout << "distance " << a / h << " h: damage " << d[i] << ", continuum " << continuum << std::endl;
      EXPECT_NEAR(d[i], continuum, 0.03) << "x = " << x / h << " h";
      if (a > delta + h)
        {
          EXPECT_EQ(d[i], 0.);
        }
      else
        {
          EXPECT_GT(d[i], 0.);
        }
    }
}

TEST(Fracture, UnbreakableParticlesKeepTheirBonds)
{
  const double h       = 1e-3;
  const Body   base    = make_body(12, 10, h, 0.2);
  const auto  &family  = base.family;
  const double s0      = base.s0;
  const auto   reverse = pd::reverse_entries(family);
  // the left two columns (a clamped edge) and a scattering of others
  std::vector<std::uint8_t> unbreakable(base.size(), 0);
  for (unsigned int i = 0; i < base.size(); ++i)
    unbreakable[i] = base.x(i) < 2 * h || i % 7 == 3;
  // twice the critical stretch along x
  const auto u = displacement(base, [&](const double x, const double) { return std::pair(2 * s0 * x, 0.); });

  pd::Bonds                bonds = base.bonds;
  std::vector<std::size_t> broken;
  const auto               breakage =
    pd::break_overstretched(base.particles, family, reverse, u, base.law, unbreakable, bonds, broken);
  std::size_t expected_pairs = 0, expected_all = 0, protected_overstretched = 0;
  for (unsigned int i = 0; i < base.size(); ++i)
    for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
      {
        const unsigned int j     = family.neighbours[b];
        const double       s     = stretch_of(base, u, i, j);
        const bool         guard = unbreakable[i] || unbreakable[j];
        ASSERT_GT(std::abs(s - s0), 1e-9 * s0);
        if (guard)
          {
            protected_overstretched += s > s0 && i < j && carries_force(base, b);
            EXPECT_EQ(bonds.intact[b], 1) << "bond " << i << " - " << j;
            EXPECT_EQ(bonds.stiffness[b], base.bonds.stiffness[b]) << "bond " << i << " - " << j;
          }
        else
          {
            expected_pairs += s > s0 && i < j && carries_force(base, b);
            expected_all += s > s0 && i < j;
            EXPECT_EQ(bonds.intact[b], s > s0 ? 0 : 1) << "bond " << i << " - " << j;
          }
      }
  // the mask mattered, and the rest still broke
  ASSERT_GT(protected_overstretched, 10u);
  ASSERT_GT(expected_pairs, 10u);
  EXPECT_EQ(breakage.n_broken, expected_pairs);
  EXPECT_EQ(broken.size(), 2 * expected_all);

  // without the mask, the protected bonds break as well
  pd::Bonds unmasked = base.bonds;
  EXPECT_EQ(pd::break_overstretched(base.particles, family, reverse, u, base.law, {}, unmasked, broken).n_broken,
            expected_pairs + protected_overstretched);
}

TEST(Fracture, LargestStretchRatioIsTheWorstIntactBreakableBond)
{
  const double h      = 1e-3;
  const Body   base   = make_body(14, 12, h, 0.3);
  const auto  &family = base.family;
  const double s0     = base.s0;
  const double L      = 14e-3;

  // the brute-force maximum of s / s0 over the bonds that pass the filter
  const auto brute = [&](const pd::Bonds &bonds, const std::vector<double> &u, const std::vector<std::uint8_t> &mask,
                         const bool all) {
    double best = -std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < base.size(); ++i)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        {
          const unsigned int j = family.neighbours[b];
          if (!all && (!bonds.intact[b] || (!mask.empty() && (mask[i] || mask[j]))))
            continue;
          best = std::max(best, stretch_of(base, u, i, j) / s0);
        }
    return best;
  };
  const auto check = [&](const pd::Bonds &bonds, const std::vector<double> &u, const std::vector<std::uint8_t> &mask,
                         const char *what) {
    const auto [ratio, b] = pd::largest_stretch_ratio(base.particles, family, bonds, u, base.law, mask);
    const double expected = brute(bonds, u, mask, false);
    EXPECT_NEAR(ratio, expected, 1e-12 * std::abs(expected)) << what;
    if (b >= family.n_entries())
      {
        ADD_FAILURE() << what << ": no entry returned (" << b << "), ratio " << ratio;
        return expected;
      }
    const unsigned int i = family.owner(b);
    const unsigned int j = family.neighbours[b];
    EXPECT_EQ(bonds.intact[b], 1) << what;
    EXPECT_FALSE(!mask.empty() && (mask[i] || mask[j])) << what;
    EXPECT_NEAR(stretch_of(base, u, i, j) / s0, expected, 1e-12 * std::abs(expected)) << what;
    return expected;
  };

  // stretch growing with x (du_x/dx = 2 a x / L) plus some shear
  const auto                      u = displacement(base, [&](const double x, const double y) {
    return std::pair(0.8 * s0 * x * x / L + 0.1 * s0 * y, 0.3 * s0 * x * y / L);
  });
  const std::vector<std::uint8_t> none;
  const double                    all_max = brute(base.bonds, u, none, true);
  EXPECT_GT(check(base.bonds, u, none, "all bonds"), 0);

  // protect the right edge, where the worst bonds are
  std::vector<std::uint8_t> right(base.size(), 0);
  for (unsigned int i = 0; i < base.size(); ++i)
    right[i] = base.x(i) > 11 * h;
  EXPECT_LT(check(base.bonds, u, right, "right edge unbreakable"), all_max - 1e-6);

  // break the worst bonds by a crack near the right edge instead
  pd::Bonds                       cut         = base.bonds;
  const std::vector<pd::Polyline> right_crack = {
    pd::Polyline{dealii::Point<2>(13.02 * h, -h), dealii::Point<2>(12.97 * h, 13 * h)}};
  ASSERT_GT(pd::cut_bonds(base.particles, family, right_crack, cut), 0u);
  EXPECT_LT(check(cut, u, none, "right edge cut"), all_max - 1e-6);

  // both, with another field
  const auto v = displacement(base, [&](const double x, const double y) {
    return std::pair(-0.2 * s0 * y * y / L, 0.9 * s0 * y * y / L + 0.05 * s0 * x);
  });
  check(cut, v, right, "cut, right edge unbreakable, field v");

  // no bond in tension: the largest ratio is still that of an intact bond
  const auto compressed =
    displacement(base, [&](const double x, const double y) { return std::pair(-2 * s0 * x, -s0 * y); });
  EXPECT_LT(check(base.bonds, compressed, none, "compression"), 0);
}

TEST(Fracture, CriticalStretchScalesWithFractureEnergyAndHorizon)
{
  // (10)-(12): G0 = g E delta s0^2 for a kernel-dependent g
  for (const auto &kernel : pd::MicromodulusRegistry::entries())
    {
      const double           delta = 1.5e-3;
      const pd::Micromodulus c(kernel.name, E, thickness, delta), c2(kernel.name, E, 2 * thickness, 4 * delta),
        stiff(kernel.name, 9 * E, thickness, delta);
      const double s0 = c.critical_stretch(G0);
      ASSERT_GT(s0, 0);
      EXPECT_NEAR(c.critical_stretch(4 * G0), 2 * s0, 1e-14 * s0);
      EXPECT_NEAR(c2.critical_stretch(G0), s0 / 2, 1e-14 * s0); // independent of thickness
      EXPECT_NEAR(stiff.critical_stretch(G0), s0 / 3, 1e-14 * s0);
    }
}

// The breaking search's pre-test on squares (may_exceed) never hides a bond
// whose stretch() exceeds its threshold, also with the threshold set to the
// stretch itself or to the next double below it, for both kinematics, on a
// distorted mesh far from the origin (round-off in the differences).
TEST(Fracture, PreTestNeverHidesAnOverstretchedBond)
{
  dealii::Triangulation<2> tria;
  test::uniform_grid(tria, 12, 10, 1e-3);
  dealii::GridTools::distort_random(0.3, tria, true, 9);
  dealii::GridTools::shift(dealii::Tensor<1, 2>({3., -2.}), tria);
  const pd::Particles particles = pd::make_particles(tria, thickness);
  const pd::Family    family    = pd::build_family(particles, 3.5 * particles.reference_spacing());
  std::uint64_t       state     = 88172645463325252ull;
  const auto          uniform   = [&] { // xorshift: the same numbers everywhere
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) / 9007199254740992.;
  };
  std::size_t compared = 0, hidden = 0, filtered = 0;
  for (const auto kinematics : {pd::Kinematics::nonlinear, pd::Kinematics::linearized})
    for (const double scale : {1e-9, 1e-6, 1e-4, 1e-2})
      {
        std::vector<double> u(2 * particles.size());
        for (double &value : u)
          value = scale * (2 * uniform() - 1);
        for (unsigned int i = 0; i < particles.size(); ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const double s = pd::stretch(kinematics, particles, family, u, i, b);
              for (const double t : {s, std::nextafter(s, -1.), 0.5 * s, 2 * s, 1e-3})
                {
                  const bool may = pd::may_exceed(kinematics, particles, family, u, i, b, t);
                  hidden += s > t && !may;
                  filtered += !may;
                  ++compared;
                }
            }
      }
  EXPECT_EQ(hidden, 0u) << "of " << compared;
  // and it does filter: a threshold of twice a positive stretch, or 1e-3
  // above a small one, is rejected on the squares (about a quarter of all)
  EXPECT_GT(filtered, compared / 5);
}
