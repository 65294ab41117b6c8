// The bond laws of doc/theory.md §3.2 (brittle, bilinear softening) and the
// discrete energy calibration of §3.3. Every expectation is computed here
// independently: the envelope integrated numerically, the energies of the
// bonds summed from the geometry, the cut lines intersected segment by segment.
#include <pdfe/pd/bonds.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>

#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <grids.h>

#include <cmath>
#include <cstdint>
#include <vector>

using namespace pdfe;

namespace
{
  constexpr double E         = 30e9; // [Pa]
  constexpr double thickness = 1e-3; // [m]
  constexpr double G0        = 100;  // [J/m^2]

  pd::BondLaw
  bilinear(const double s_star, const double alpha, const double peak = 0)
  {
    pd::BondLaw law     = pd::BondLaw::brittle(s_star, 1);
    law.kind            = pd::BondLaw::Kind::bilinear;
    law.softening_ratio = alpha;
    law.peak_stretch    = peak;
    return law;
  }

  /// The force envelope per unit K l: (1 - d(s)) s on first loading.
  double
  envelope(const pd::BondLaw &law, const double s)
  {
    return law.integrity(0, s) * s;
  }

  /// The integral of the envelope from 0 to @p kappa (composite Simpson, 20,000 intervals per linear piece).
  double
  area(const pd::BondLaw &law, const double kappa)
  {
    const auto simpson = [&](const double a, const double b) {
      constexpr int n   = 20000;
      const double  h   = (b - a) / n;
      double        sum = envelope(law, a) + envelope(law, b);
      for (int k = 1; k < n; ++k)
        sum += (k % 2 ? 4 : 2) * envelope(law, a + k * h);
      return sum * h / 3;
    };
    const double s_p = law.peak(0);
    return kappa <= s_p ? simpson(0, kappa) : simpson(0, s_p) + simpson(s_p, std::min(kappa, law.final(0)));
  }

  /// Particles, families and the tensor-corrected bonds of an nx x ny grid of cells of size h, distorted by @p distortion.
  struct Lattice
  {
    pd::Particles             particles;
    pd::Family                family;
    pd::Bonds                 bonds;
    std::vector<unsigned int> reverse;
    double                    s0 = 0, width = 0, height = 0;
  };

  Lattice
  make_lattice(const unsigned int nx, const unsigned int ny, const double m, const double distortion,
               const std::string &correction = "tensor")
  {
    const double             h = 1e-3;
    dealii::Triangulation<2> tria;
    test::uniform_grid(tria, nx, ny, h);
    if (distortion > 0)
      dealii::GridTools::distort_random(distortion, tria, true, 7);
    Lattice l;
    l.width            = nx * h;
    l.height           = ny * h;
    l.particles        = pd::make_particles(tria, thickness);
    const double delta = m * l.particles.reference_spacing();
    l.family           = pd::build_family(l.particles, delta);
    const pd::Micromodulus c("huang", E, thickness, delta);
    l.bonds = pd::make_bonds(l.particles, l.family, c, pd::PartialVolume::paper);
    pd::apply_stiffness_correction(correction, l.particles, l.family, E, l.bonds);
    l.reverse = pd::reverse_entries(l.family);
    l.s0      = c.critical_stretch(G0);
    return l;
  }

  /// K_p l_p^2 of the pair of entry b: (V_i k_ij + V_j k_ji) / 2 |xi|^2.
  double
  pair_scale(const Lattice &l, const std::size_t b)
  {
    const unsigned int i = l.family.owner(b), j = l.family.neighbours[b];
    const double       k =
      (l.particles.volume[i] * l.bonds.stiffness[b] + l.particles.volume[j] * l.bonds.stiffness[l.reverse[b]]) / 2;
    const double xi = pdfe::pd::reference_length(l.particles.position, i, j);
    return k * xi * xi;
  }

  /**
   * The energy per unit crack area [J/m^2] of the bonds, at their critical
   * stretch @p critical, that cross the line through @p centre in direction
   * @p angle, within @p half_length of the centre: the bonds are counted by
   * where they cross it.
   */
  double
  cut_energy(const Lattice &l, const std::vector<double> &critical, const dealii::Point<2> &centre, const double angle,
             const double half_length)
  {
    const double tx = std::cos(angle), ty = std::sin(angle);
    const auto  &x      = l.particles.position;
    double       energy = 0;
    for (unsigned int i = 0; i < l.particles.size(); ++i)
      for (std::size_t b = l.family.offsets[i]; b < l.family.offsets[i + 1]; ++b)
        {
          const unsigned int j = l.family.neighbours[b];
          if (j < i)
            continue;
          // signed distances from the line, and where the segment crosses it
          const double di = -(x[2 * i] - centre[0]) * ty + (x[2 * i + 1] - centre[1]) * tx;
          const double dj = -(x[2 * j] - centre[0]) * ty + (x[2 * j + 1] - centre[1]) * tx;
          if (di * dj >= 0)
            continue;
          const double w  = di / (di - dj);
          const double cx = x[2 * i] + w * (x[2 * j] - x[2 * i]), cy = x[2 * i + 1] + w * (x[2 * j + 1] - x[2 * i + 1]);
          // half open: a window of whole lattice periods counts each kind of bond as often
          if (const double along = (cx - centre[0]) * tx + (cy - centre[1]) * ty;
              - half_length <= along && along < half_length)
            energy += pair_scale(l, b) * critical[b] * critical[b] / 2;
        }
    return energy / (2 * half_length * thickness);
  }
} // namespace

TEST(BondLaw, BilinearEnvelopeHasTheBrittleFractureEnergy)
{
  const double s_star = 1.3e-3;
  for (const auto &law :
       {bilinear(s_star, 0.5), bilinear(s_star, 0.35), bilinear(s_star, 0.7), bilinear(s_star, 0.5, 0.4e-3)})
    {
      const double s_p = law.peak(0), s_f = law.final(0);
      // the strength route: s_p = f_t / E, s_f = s*^2 / s_p; else alpha s*, s* / alpha
      if (law.peak_stretch > 0)
        {
          EXPECT_EQ(s_p, 0.4e-3);
          EXPECT_NEAR(s_f, s_star * s_star / 0.4e-3, 1e-15);
        }
      else
        {
          EXPECT_NEAR(s_p, law.softening_ratio * s_star, 1e-18);
          EXPECT_NEAR(s_f, s_star / law.softening_ratio, 1e-15);
        }
      // linear to the peak, then a straight line to zero force at s_f
      EXPECT_EQ(law.integrity(0, 0.99 * s_p), 1.);
      EXPECT_EQ(law.integrity(0, s_p), 1.);
      for (const double t : {0.1, 0.25, 0.5, 0.75, 0.9})
        {
          const double s = s_p + t * (s_f - s_p);
          EXPECT_NEAR(envelope(law, s), s_p * (1 - t), 1e-15 * s_p) << "t = " << t;
        }
      EXPECT_EQ(law.integrity(0, s_f), 0.);
      EXPECT_EQ(law.integrity(0, 2 * s_f), 0.);
      // the area is the brittle bond's fracture energy, (1/2) s*^2 per unit K l^2
      EXPECT_NEAR(area(law, s_f), s_star * s_star / 2, 1e-12 * s_star * s_star);
      EXPECT_NEAR(law.dissipation(0, s_f), s_star * s_star / 2, 1e-15 * s_star * s_star);
      // the energy dissipated up to kappa: the area so far less what the secant stores
      for (const double kappa : {0.5 * s_p, s_p, 0.3 * (s_p + s_f), 0.5 * (s_p + s_f), 0.95 * s_f, s_f, 3 * s_f})
        {
          const double stored = law.integrity(0, kappa) * kappa * kappa / 2;
          EXPECT_NEAR(law.dissipation(0, kappa), area(law, kappa) - stored, 1e-12 * s_star * s_star)
            << "kappa = " << kappa;
        }
    }
  // brittle: the full force up to s*, then none, and (1/2) s*^2 dissipated at s*
  const pd::BondLaw brittle = pd::BondLaw::brittle(s_star, 1);
  EXPECT_EQ(brittle.peak(0), s_star);
  EXPECT_EQ(brittle.final(0), s_star);
  EXPECT_EQ(brittle.dissipation(0, 0.999 * s_star), 0.);
  EXPECT_EQ(brittle.dissipation(0, s_star), s_star * s_star / 2);
}

TEST(BondLaw, SawToothDissipatesTheEnvelopesEnergyToothByTooth)
{
  const double s_star = 1.3e-3;
  for (const unsigned int teeth : {2u, 8u, 16u, 32u})
    for (auto law :
         {bilinear(s_star, 0.5), bilinear(s_star, 0.35), bilinear(s_star, 0.7), bilinear(s_star, 0.5, 0.4e-3)})
      {
        law.teeth        = teeth;
        const double s_p = law.peak(0), s_f = law.final(0);
        // a bond stretched monotonically, one tooth per change: the force
        // d_j s on tooth j from the last peak to its own, then a drop at
        // constant stretch (no work); the work done, integrated numerically
        // (Simpson), is what the teeth dissipate once the bond is broken
        double       kappa = 0, work = 0, last_peak = 0, last_fraction = 2;
        unsigned int changes = 0;
        while (law.integrity(0, kappa) > 0)
          {
            const double peak = law.threshold(0, kappa), fraction = law.integrity(0, kappa);
            EXPECT_GT(peak, last_peak) << teeth << " teeth: the peaks rise";
            EXPECT_LT(fraction, last_fraction) << teeth << " teeth: the secants fall";
            constexpr int n   = 200;
            const double  h   = (peak - last_peak) / n;
            double        sum = last_peak + peak;
            for (int k = 1; k < n; ++k)
              sum += (k % 2 ? 4 : 2) * (last_peak + k * h);
            work += fraction * sum * h / 3;
            // the energy of this drop: (1/2) (d_j - d_{j+1}) sigma_j^2
            const double before = law.dissipation(0, kappa);
            kappa               = law.advanced(0, kappa, peak * (1 + 1e-9));
            EXPECT_EQ(kappa, peak) << "one tooth per change, kappa at the peak passed";
            EXPECT_NEAR(law.dissipation(0, kappa) - before, (fraction - law.integrity(0, kappa)) * peak * peak / 2,
                        1e-13 * s_star * s_star);
            last_peak = peak, last_fraction = fraction;
            ++changes;
          }
        EXPECT_EQ(changes, teeth);
        // the first tooth ends at s_p, the onset of softening
        EXPECT_NEAR(law.threshold(0, 0), s_p, 1e-18);
        // the saw-tooth's energy is the envelope's, (1/2) s_p s_f = (1/2) s*^2
        EXPECT_NEAR(work, s_star * s_star / 2, 1e-12 * s_star * s_star) << teeth << " teeth";
        EXPECT_NEAR(law.dissipation(0, kappa), s_star * s_star / 2, 1e-12 * s_star * s_star) << teeth << " teeth";
        // every peak's force within two force drops (s_p / N) of the envelope:
        // the ripple raises the peaks after the first by 1-4 % at 8-32 teeth
        double k = 0;
        for (unsigned int j = 0; j < teeth; ++j)
          {
            const double peak = law.threshold(0, k), force = law.integrity(0, k) * peak;
            EXPECT_NEAR(force, std::max(0., s_p * (s_f - std::min(peak, s_f)) / (s_f - s_p)), 2 * s_p / teeth)
              << "tooth " << j << " of " << teeth;
            k = law.advanced(0, k, peak);
          }
      }
}

TEST(BondLaw, SofteningIsIrreversibleWithSecantUnloading)
{
  Lattice           l   = make_lattice(10, 8, 3, 0, "none");
  const std::size_t n   = l.family.n_entries();
  pd::BondLaw       law = pd::BondLaw::brittle(l.s0, n);
  law.kind              = pd::BondLaw::Kind::bilinear;
  law.softening_ratio   = 0.5;
  l.bonds.kappa.assign(n, 0.);
  l.bonds.undamaged_stiffness               = l.bonds.stiffness;
  const Lattice                   undamaged = l; // pair_scale() of the undamaged stiffness
  const double                    s_p = law.peak(0), s_f = law.final(0);
  const std::vector<std::uint8_t> no_mask;
  std::vector<std::size_t>        changed;
  const auto                      stretched = [&](const double eps) {
    std::vector<double> u(2 * l.particles.size(), 0.);
    for (unsigned int i = 0; i < l.particles.size(); ++i)
      u[2 * i] = eps * l.particles.position[2 * i];
    return u;
  };
  // the stretch of entry b under u = (eps x, 0), from the geometry
  const auto stretch_of = [&](const std::size_t b, const double eps) {
    const unsigned int i = l.family.owner(b), j = l.family.neighbours[b];
    const double       dx = l.particles.position[2 * j] - l.particles.position[2 * i];
    const double       dy = l.particles.position[2 * j + 1] - l.particles.position[2 * i + 1];
    return std::hypot((1 + eps) * dx, dy) / std::hypot(dx, dy) - 1;
  };
  // the largest stretch each bond has seen over the loads so far (tension beyond the peak)
  std::vector<double> seen(n, 0.);
  const auto          load = [&](const double eps) {
    for (std::size_t b = 0; b < n; ++b)
      if (const double s = stretch_of(b, eps); s > std::max(s_p, seen[b]))
        seen[b] = s;
    return pd::break_overstretched(l.particles, l.family, l.reverse, stretched(eps), law, no_mask, l.bonds, changed);
  };
  // the energy of the envelope up to what each pair has seen: K l^2 D(kappa)
  const auto expected_work = [&]() {
    double sum = 0;
    for (std::size_t b = 0; b < n; ++b)
      if (l.family.owner(b) < l.family.neighbours[b])
        sum += pair_scale(undamaged, b) * law.dissipation(b, seen[b]);
    return sum;
  };
  const auto check_state = [&](const std::string &what) {
    for (std::size_t b = 0; b < n; ++b)
      {
        if (seen[b] >= s_f * (1 + 1e-9))
          {
            EXPECT_EQ(l.bonds.intact[b], 0) << what;
            EXPECT_EQ(l.bonds.stiffness[b], 0.f) << what;
            continue;
          }
        ASSERT_LT(seen[b], s_f * (1 - 1e-9)) << "a bond at s_f to round-off: another load";
        EXPECT_EQ(l.bonds.intact[b], 1) << what;
        EXPECT_NEAR(l.bonds.kappa[b], seen[b], 1e-12 * s_f) << what;
        // the secant: (1 - d(kappa)) of the undamaged stiffness
        EXPECT_NEAR(l.bonds.stiffness[b], law.integrity(b, seen[b]) * l.bonds.undamaged_stiffness[b],
                    1e-6 * l.bonds.undamaged_stiffness[b])
          << what;
      }
  };

  // beyond the peak: bonds near the x direction soften, none breaks
  double       work  = 0;
  const double eps1  = 0.5 * (s_p + s_f);
  const auto   first = load(eps1);
  work += first.fracture_work;
  EXPECT_EQ(first.n_broken, 0u);
  EXPECT_GT(first.n_softened, 0u);
  EXPECT_FALSE(changed.empty());
  EXPECT_EQ(first.energy, first.fracture_work);
  check_state("eps1");
  EXPECT_NEAR(work, expected_work(), 1e-9 * expected_work());

  // unloading, reloading below kappa and compression change nothing: the secant holds
  const pd::Bonds after_first = l.bonds;
  for (const double eps : {0., 0.9 * eps1, -eps1, -10 * s_f})
    {
      const auto again = load(eps);
      EXPECT_EQ(again.n_broken + again.n_softened, 0u) << "eps = " << eps;
      EXPECT_EQ(again.fracture_work, 0.);
      EXPECT_TRUE(changed.empty());
      EXPECT_EQ(l.bonds.kappa, after_first.kappa);
      EXPECT_EQ(l.bonds.stiffness, after_first.stiffness);
    }

  // further, then past s_f: kappa grows, bonds break for ever; the energy
  // dissipated is the envelope's up to kappa whatever the path, and (1/2) K (s* l)^2 for a broken pair
  for (const double eps : {0.9 * s_f, 1.3 * s_f})
    {
      work += load(eps).fracture_work;
      check_state("eps = " + std::to_string(eps / s_f) + " s_f");
      EXPECT_NEAR(work, expected_work(), 1e-9 * expected_work());
    }
  double broken_work = 0, broken = 0;
  for (std::size_t b = 0; b < n; ++b)
    if (l.family.owner(b) < l.family.neighbours[b] && !l.bonds.intact[b])
      {
        broken_work += pair_scale(undamaged, b) * l.s0 * l.s0 / 2;
        ++broken;
      }
  EXPECT_GT(broken, 0);
  double softened_work = 0;
  for (std::size_t b = 0; b < n; ++b)
    if (l.family.owner(b) < l.family.neighbours[b] && l.bonds.intact[b])
      softened_work += pair_scale(undamaged, b) * law.dissipation(b, seen[b]);
  EXPECT_NEAR(work, broken_work + softened_work, 1e-9 * work);

  // damage counts a softened bond by the stiffness it has lost
  const auto d = pd::damage(l.particles, l.family, after_first);
  for (unsigned int i = 0; i < l.particles.size(); ++i)
    {
      double lost = 0, all = 0;
      for (std::size_t b = l.family.offsets[i]; b < l.family.offsets[i + 1]; ++b)
        {
          const double left = after_first.undamaged_stiffness[b] > 0 ? law.integrity(b, after_first.kappa[b]) : 1.;
          lost += (1 - left) * pdfe::pd::damage_weight(l.particles, l.family, i, b);
          all += pdfe::pd::damage_weight(l.particles, l.family, i, b);
        }
      EXPECT_NEAR(d[i], lost / all, 1e-6) << "particle " << i;
    }
}

TEST(BondLaw, DiscreteCalibrationCostsG0AveragedOverAllLines)
{
  // Crofton: averaged over the lines' positions and directions, a line
  // crosses the pair (i, j) with probability (2 / pi) |xi| per unit area:
  // with the calibrated s*, sum_pairs (1/2) K l^2 s*^2 (2 / pi) l = G0 sum_i V_i,
  // on any mesh (uniform, distorted) and horizon
  for (const double distortion : {0., 0.3})
    for (const double m : {3., 4.})
      {
        const Lattice l        = make_lattice(24, 20, m, distortion);
        const auto    critical = pd::discrete_critical_stretch(l.particles, l.family, l.bonds, l.reverse, G0, l.s0);
        double        cut = 0, volume = 0;
        for (std::size_t b = 0; b < l.family.n_entries(); ++b)
          if (l.family.owner(b) < l.family.neighbours[b])
            cut += pair_scale(l, b) * critical[b] * critical[b] / 2 * (2 / M_PI) *
                   pdfe::pd::reference_length(l.particles.position, l.family.owner(b), l.family.neighbours[b]);
        for (const double v : l.particles.volume)
          volume += v;
        EXPECT_NEAR(cut / volume, G0, 1e-12 * G0) << "m = " << m << ", distortion " << distortion;
        // both ends give the same s* (a symmetric law)
        for (std::size_t b = 0; b < l.family.n_entries(); ++b)
          ASSERT_EQ(critical[b], critical[l.reverse[b]]);
      }
}

TEST(BondLaw, DiscreteCalibrationGivesG0AlongStraightCuts)
{
  // interior cuts of a 60 x 60 lattice (the window 15 cells, over 5 delta,
  // from the edges): the energy of the bonds a straight crack breaks, per unit area
  const double h = 1e-3;
  for (const double m : {3., 4., 5.})
    {
      const Lattice l        = make_lattice(60, 60, m, 0);
      const auto    critical = pd::discrete_critical_stretch(l.particles, l.family, l.bonds, l.reverse, G0, l.s0);
      const std::vector<double> continuum(l.family.n_entries(), l.s0);
      // (every line between two rows of particles crosses the same bonds; the
      // window's ends off any crossing point, so it holds whole lattice periods)
      const dealii::Point<2> centre(30.13 * h, 30.2 * h);
      // measured: 0.976, 0.969, 0.975 (the square lattice's anisotropy, doc/theory.md §3.3)
      EXPECT_NEAR(cut_energy(l, critical, centre, 0, 15 * h) / G0, 1, 0.04) << "m = " << m;
      // what the calibration mends: the continuum s0 costs 27 % more at m = 3 (measured 1.273)
      if (m == 3)
        {
          EXPECT_GT(cut_energy(l, continuum, centre, 0, 15 * h) / G0, 1.2);
        }
    }
  // a distorted lattice, lines through the centre at 0, 30, 45 and 90 degrees
  for (const double m : {3., 4.})
    {
      const Lattice l        = make_lattice(60, 60, m, 0.3);
      const auto    critical = pd::discrete_critical_stretch(l.particles, l.family, l.bonds, l.reverse, G0, l.s0);
      for (const double degrees : {0., 30., 45., 90.})
        EXPECT_NEAR(cut_energy(l, critical, dealii::Point<2>(30 * h, 30.3 * h), degrees * M_PI / 180, 15 * h) / G0, 1,
                    0.08)
          << "m = " << m << ", " << degrees << " degrees";
    }
}

TEST(BondLaw, DiscreteCalibrationTendsToTheContinuumAtLargeHorizons)
{
  // m = 8, no correction, uniform: an interior particle's s* is the continuum s0
  const Lattice      l        = make_lattice(41, 41, 8, 0, "none");
  const auto         critical = pd::discrete_critical_stretch(l.particles, l.family, l.bonds, l.reverse, G0, l.s0);
  const unsigned int centre   = test::closest_particle(l.particles, dealii::Point<2>(20.5e-3, 20.5e-3));
  for (std::size_t b = l.family.offsets[centre]; b < l.family.offsets[centre + 1]; ++b)
    EXPECT_NEAR(critical[b] / l.s0, 1, 0.01);
}
