#include <pdfe/base/parallel.h>
#include <pdfe/pd/fracture.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace pdfe::pd
{
  namespace
  {
    double
    cross(const double ax, const double ay, const double bx, const double by)
    {
      return ax * by - ay * bx;
    }

    /// Whether the segments [p, q] and [a, b] intersect (touching counts).
    bool
    segments_cross(const double px, const double py, const double qx, const double qy, const dealii::Point<2> &a,
                   const dealii::Point<2> &b)
    {
      // the orientation of w relative to u, zero when they are collinear to
      // round-off (a crack on the line of a row of particles, far from them,
      // would otherwise "cross" by the sign of the round-off)
      const auto side = [](const double ux, const double uy, const double wx, const double wy) {
        const double c = cross(ux, uy, wx, wy);
        return std::abs(c) <= 1e-12 * std::hypot(ux, uy) * std::hypot(wx, wy) ? 0. : c;
      };
      const double d1 = side(qx - px, qy - py, a[0] - px, a[1] - py);
      const double d2 = side(qx - px, qy - py, b[0] - px, b[1] - py);
      const double d3 = side(b[0] - a[0], b[1] - a[1], px - a[0], py - a[1]);
      const double d4 = side(b[0] - a[0], b[1] - a[1], qx - a[0], qy - a[1]);
      if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return true;
      // collinear or touching: an end point on the other segment
      const auto on = [](const double ux, const double uy, const double vx, const double vy, const double wx,
                         const double wy, const double c) {
        return c == 0 && std::min(ux, vx) <= wx && wx <= std::max(ux, vx) && std::min(uy, vy) <= wy &&
               wy <= std::max(uy, vy);
      };
      return on(px, py, qx, qy, a[0], a[1], d1) || on(px, py, qx, qy, b[0], b[1], d2) ||
             on(a[0], a[1], b[0], b[1], px, py, d3) || on(a[0], a[1], b[0], b[1], qx, qy, d4);
    }
  } // namespace

  std::vector<unsigned int>
  reverse_entries(const Family &family)
  {
    std::vector<unsigned int> reverse(family.n_entries());
    parallel::for_each_range(family.n_particles(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j     = family.neighbours[b];
            const auto         first = family.neighbours.begin() + family.offsets[j];
            const auto         last  = family.neighbours.begin() + family.offsets[j + 1];
            reverse[b] = static_cast<unsigned int>(std::lower_bound(first, last, static_cast<unsigned int>(i)) -
                                                   family.neighbours.begin());
          }
    });
    return reverse;
  }

  std::size_t
  cut_bonds(const Particles &particles, const Family &family, const std::vector<Polyline> &cracks, Bonds &bonds,
            std::vector<std::size_t> *entries)
  {
    const auto &x = particles.position;
    std::size_t n = 0;
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        {
          const unsigned int j = family.neighbours[b];
          if (!bonds.intact[b])
            continue;
          bool crossed = false;
          for (const auto &crack : cracks)
            for (std::size_t k = 0; k + 1 < crack.size() && !crossed; ++k)
              crossed = segments_cross(x[2 * i], x[2 * i + 1], x[2 * j], x[2 * j + 1], crack[k], crack[k + 1]);
          if (crossed)
            {
              break_bond(bonds, b);
              n += i < j; // each pair is seen from both ends
              if (entries != nullptr)
                entries->push_back(b);
            }
        }
    return n;
  }

  BondLaw
  BondLaw::brittle(const double critical_stretch, const std::size_t n_entries)
  {
    BondLaw law;
    law.critical.assign(n_entries, critical_stretch);
    return law;
  }

  std::pair<std::vector<double>, std::vector<double>>
  BondLaw::saw_tooth(const double ratio, const unsigned int teeth)
  {
    std::vector<double> peaks(teeth), fractions(teeth + 1, 0.);
    for (unsigned int j = 0; j < teeth; ++j)
      {
        const double force = 1 - static_cast<double>(j) / teeth;
        peaks[j]           = ratio - force * (ratio - 1);
        fractions[j]       = force / peaks[j];
      }
    // the ripple: the peaks after the first raised by one factor
    const double first = (fractions[0] - fractions[1]) / 2;
    double       rest  = 0;
    for (unsigned int j = 1; j < teeth; ++j)
      rest += (fractions[j] - fractions[j + 1]) * peaks[j] * peaks[j] / 2;
    const double scale = std::sqrt((ratio / 2 - first) / rest);
    for (unsigned int j = 1; j < teeth; ++j)
      peaks[j] *= scale;
    return {peaks, fractions};
  }

  BondLaw::Tooth
  BondLaw::tooth(const std::size_t b, const double kappa) const
  {
    const double s_p              = peak(b);
    const auto [peaks, fractions] = saw_tooth(final(b) / s_p, teeth);
    Tooth t;
    while (t.index < teeth && s_p * peaks[t.index] <= kappa)
      ++t.index;
    t.peak     = t.index < teeth ? s_p * peaks[t.index] : std::numeric_limits<double>::infinity();
    t.fraction = fractions[t.index];
    return t;
  }

  double
  BondLaw::integrity(const std::size_t b, const double kappa) const
  {
    if (teeth > 0 && kind == Kind::bilinear)
      return tooth(b, kappa).fraction;
    const double s_p = peak(b), s_f = final(b);
    if (kappa <= s_p)
      return 1;
    if (kappa >= s_f)
      return 0;
    return s_p / kappa * (s_f - kappa) / (s_f - s_p);
  }

  double
  BondLaw::dissipation(const std::size_t b, const double kappa) const
  {
    const double s_p = peak(b), s_f = final(b);
    if (teeth > 0 && kind == Kind::bilinear)
      {
        const auto [peaks, fractions] = saw_tooth(s_f / s_p, teeth);
        double sum                    = 0;
        for (unsigned int j = 0; j < teeth && s_p * peaks[j] <= kappa; ++j)
          sum += (fractions[j] - fractions[j + 1]) * (s_p * peaks[j]) * (s_p * peaks[j]) / 2;
        return sum;
      }
    if (kappa >= s_f)
      return s_p * s_f / 2;
    if (kappa <= s_p)
      return 0;
    return s_p * s_f * (kappa - s_p) / (2 * (s_f - s_p));
  }

  std::vector<double>
  discrete_critical_stretch(const Particles &particles, const Family &family, const Bonds &bonds,
                            const std::vector<unsigned int> &reverse, const double fracture_energy,
                            const double continuum)
  {
    const std::size_t   n = family.n_particles();
    const auto         &v = particles.volume;
    std::vector<double> squared(n);
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        {
          // Gamma_i, its bonds summed in family order
          double gamma = 0;
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              const double       k = (v[i] * bonds.stiffness[b] + v[j] * bonds.stiffness[reverse[b]]) / 2;
              const double       l = reference_length(particles.position, static_cast<unsigned int>(i), j);
              gamma += k * l * l * l / M_PI; // (1/2) K l^2 (2 / pi) l
            }
          gamma /= 2 * v[i];
          squared[i] = gamma > 0 ? fracture_energy / gamma : continuum * continuum;
        }
    });
    std::vector<double> critical(family.n_entries());
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        {
          // the same operations from both ends: s*_ij == s*_ji bitwise
          const unsigned int j = family.neighbours[b];
          const double       a = squared[std::min<std::size_t>(i, j)], c = squared[std::max<std::size_t>(i, j)];
          critical[b] = std::sqrt((a + c) / 2);
        }
    return critical;
  }

  std::vector<Overstretched>
  overstretched(const Particles &particles, const Family &family, const Bonds &bonds, const std::vector<double> &u,
                const BondLaw &law, const std::vector<std::uint8_t> &unbreakable, const Kinematics kinematics,
                const std::vector<std::uint64_t> &gid, const std::size_t first_entry)
  {
    // The candidates (i < j) in parallel, per fixed block of particles, then
    // joined in block order: entry order, for any number of threads.
    const bool                              softening = law.kind == BondLaw::Kind::bilinear;
    constexpr std::size_t                   block     = 1024;
    const std::size_t                       n         = family.n_particles();
    const std::size_t                       n_blocks  = (n + block - 1) / block;
    const auto                              global    = [&](const std::size_t l) { return gid.empty() ? l : gid[l]; };
    std::vector<std::vector<Overstretched>> found(n_blocks);
    parallel::for_each_range(
      n_blocks,
      [&](const std::size_t first, const std::size_t last) {
        for (std::size_t k = first; k < last; ++k)
          for (std::size_t i = k * block; i < std::min(n, (k + 1) * block); ++i)
            for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
              {
                const unsigned int j  = family.neighbours[b];
                const std::size_t  gi = global(i), gj = global(j);
                // bonds beyond delta carry no force (Huang) but count in the
                // damage: they break by their stretch too
                if (gj < gi || !bonds.intact[b] || (!unbreakable.empty() && (unbreakable[gi] || unbreakable[gj])))
                  continue;
                const double t = law.threshold(first_entry + b, softening ? bonds.kappa[b] : 0.);
                if (!may_exceed(kinematics, particles, family, u, static_cast<unsigned int>(i), b, t))
                  continue;
                const double s = stretch(kinematics, particles, family, u, static_cast<unsigned int>(i), b);
                if (s > t)
                  found[k].push_back({s / t, s, first_entry + b});
              }
      },
      1);
    std::vector<Overstretched> candidates;
    for (const auto &f : found)
      candidates.insert(candidates.end(), f.begin(), f.end());
    return candidates;
  }

  Breakage
  break_overstretched(const Particles &particles, const Family &family, const std::vector<unsigned int> &reverse,
                      const std::vector<double> &u, const BondLaw &law, const std::vector<std::uint8_t> &unbreakable,
                      Bonds &bonds, std::vector<std::size_t> &changed_entries, const std::size_t max_count,
                      const Kinematics kinematics)
  {
    return break_bonds(particles, family, reverse, law,
                       overstretched(particles, family, bonds, u, law, unbreakable, kinematics), bonds, changed_entries,
                       max_count);
  }

  Breakage
  break_bonds(const Particles &particles, const Family &family, const std::vector<unsigned int> &reverse,
              const BondLaw &law, std::vector<Overstretched> candidates, Bonds &bonds,
              std::vector<std::size_t> &changed_entries, const std::size_t max_count)
  {
    // changed in a fixed order (the largest s / threshold first, ties by entry)
    const bool softening = law.kind == BondLaw::Kind::bilinear;
    if (max_count > 0 && candidates.size() > max_count)
      {
        // the most over-stretched first: the largest s / threshold, ties by entry
        std::partial_sort(candidates.begin(), candidates.begin() + max_count, candidates.end(),
                          [](const Overstretched &a, const Overstretched &b) {
                            return a.ratio > b.ratio || (a.ratio == b.ratio && a.entry < b.entry);
                          });
        candidates.resize(max_count);
      }

    Breakage breakage;
    changed_entries.clear();
    for (const auto &[ratio, s, b] : candidates)
      {
        const unsigned int i = family.owner(b), j = family.neighbours[b];
        const std::size_t  r = reverse[b];
        const double       l = reference_length(particles.position, i, j);
        changed_entries.push_back(b);
        changed_entries.push_back(r);
        if (softening)
          {
            // kappa rises (the envelope: to s; the saw-tooth: past one tooth),
            // dissipating the law's energy between the old and the new kappa
            // (K l^2 per unit of dissipation())
            const double kappa = law.advanced(b, bonds.kappa[b], s);
            const double scale = (particles.volume[i] * bonds.undamaged_stiffness[b] +
                                  particles.volume[j] * bonds.undamaged_stiffness[r]) /
                                 2 * l * l;
            const double dissipated = scale * (law.dissipation(b, kappa) - law.dissipation(b, bonds.kappa[b]));
            breakage.energy += dissipated;
            breakage.fracture_work += dissipated;
            bonds.kappa[b] = bonds.kappa[r] = kappa;
            if (const double left = law.integrity(b, kappa); left > 0)
              {
                bonds.stiffness[b] = static_cast<float>(left * bonds.undamaged_stiffness[b]);
                bonds.stiffness[r] = static_cast<float>(left * bonds.undamaged_stiffness[r]);
                breakage.n_softened += bonds.undamaged_stiffness[b] > 0 || bonds.undamaged_stiffness[r] > 0;
                continue;
              }
            if (bonds.undamaged_stiffness[b] > 0 || bonds.undamaged_stiffness[r] > 0)
              breakage.carrying.push_back(b);
          }
        else
          {
            const double e = s * l, e0 = law.critical[b] * l;
            breakage.energy += pair_energy(particles, bonds, i, j, b, r, e);
            breakage.fracture_work += pair_energy(particles, bonds, i, j, b, r, e0);
            if (bonds.stiffness[b] > 0 || bonds.stiffness[r] > 0)
              breakage.carrying.push_back(b);
          }
        breakage.n_broken = breakage.carrying.size();
        break_bond(bonds, b);
        break_bond(bonds, r);
      }
    return breakage;
  }

  std::pair<double, std::size_t>
  largest_stretch_ratio(const Particles &particles, const Family &family, const Bonds &bonds,
                        const std::vector<double> &u, const BondLaw &law, const std::vector<std::uint8_t> &unbreakable,
                        const Kinematics kinematics)
  {
    // not 0: under compression the largest ratio is negative, and its entry must be valid
    std::pair<double, std::size_t> worst{-std::numeric_limits<double>::infinity(), family.n_entries()};
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        {
          const unsigned int j = family.neighbours[b];
          if (j < i || !bonds.intact[b] || (!unbreakable.empty() && (unbreakable[i] || unbreakable[j])))
            continue;
          const double ratio = stretch(kinematics, particles, family, u, i, b) /
                               law.threshold(b, bonds.kappa.empty() ? 0. : bonds.kappa[b]);
          if (ratio > worst.first)
            worst = {ratio, b};
        }
    return worst;
  }
} // namespace pdfe::pd
