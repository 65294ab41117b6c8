#include <pdfe/base/parallel.h>
#include <pdfe/pd/fracture.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
    segments_cross(const double px, const double py, const double qx, const double qy,
                   const dealii::Point<2> &a, const dealii::Point<2> &b)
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
      const auto on = [](const double ux, const double uy, const double vx, const double vy,
                         const double wx, const double wy, const double c) {
        return c == 0 && std::min(ux, vx) <= wx && wx <= std::max(ux, vx) &&
               std::min(uy, vy) <= wy && wy <= std::max(uy, vy);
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
            reverse[b] = static_cast<unsigned int>(
              std::lower_bound(first, last, static_cast<unsigned int>(i)) - family.neighbours.begin());
          }
    });
    return reverse;
  }

  std::size_t
  cut_bonds(const Particles             &particles,
            const Family                &family,
            const std::vector<Polyline> &cracks,
            Bonds                       &bonds)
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
              n += i < j;  // each pair is seen from both ends
            }
        }
    return n;
  }

  Breakage
  break_overstretched(const Particles                 &particles,
                      const Family                    &family,
                      const std::vector<unsigned int> &reverse,
                      const std::vector<double>       &u,
                      const double                     critical_stretch,
                      const std::vector<std::uint8_t> &unbreakable,
                      Bonds                           &bonds,
                      std::vector<std::size_t>        &broken_entries,
                      const std::size_t                max_count,
                      const Kinematics                 kinematics)
  {
    // The candidates (s > s0, i < j) in parallel, per fixed block of
    // particles; then broken in a fixed order (the largest stretch first,
    // ties by entry): the same bonds for any number of threads.
    constexpr std::size_t block    = 1024;
    const std::size_t     n        = family.n_particles();
    const std::size_t     n_blocks = (n + block - 1) / block;
    std::vector<std::vector<std::pair<double, std::size_t>>> found(n_blocks);
    parallel::for_each_range(n_blocks, [&](const std::size_t first, const std::size_t last) {
      for (std::size_t k = first; k < last; ++k)
        for (std::size_t i = k * block; i < std::min(n, (k + 1) * block); ++i)
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            {
              const unsigned int j = family.neighbours[b];
              // bonds beyond delta carry no force (Huang) but count in the
              // damage: they break by their stretch too
              if (j < i || !bonds.intact[b] ||
                  (!unbreakable.empty() && (unbreakable[i] || unbreakable[j])))
                continue;
              const double s = stretch(kinematics, particles, family, bonds, u, i, b);
              if (s > critical_stretch)
                found[k].emplace_back(s, b);
            }
    }, 1);
    std::vector<std::pair<double, std::size_t>> candidates;
    for (const auto &f : found)
      candidates.insert(candidates.end(), f.begin(), f.end());
    if (max_count > 0 && candidates.size() > max_count)
      {
        std::partial_sort(candidates.begin(), candidates.begin() + max_count, candidates.end(),
                          [](const auto &a, const auto &b) {
                            return a.first > b.first || (a.first == b.first && a.second < b.second);
                          });
        candidates.resize(max_count);
      }

    Breakage breakage;
    broken_entries.clear();
    for (const auto &[s, b] : candidates)
      {
        const unsigned int i = family.owner(b), j = family.neighbours[b];
        const std::size_t  r = reverse[b];
        const double       e = s * bonds.length[b], e0 = critical_stretch * bonds.length[b];
        breakage.energy += pair_energy(particles, bonds, i, j, b, r, e);
        breakage.fracture_work += pair_energy(particles, bonds, i, j, b, r, e0);
        if (bonds.stiffness[b] > 0 || bonds.stiffness[r] > 0)
          breakage.carrying.push_back(b);
        breakage.n_broken = breakage.carrying.size();
        break_bond(bonds, b);
        break_bond(bonds, r);
        broken_entries.push_back(b);
        broken_entries.push_back(r);
      }
    return breakage;
  }

  std::pair<double, std::size_t>
  largest_stretch_ratio(const Particles                 &particles,
                        const Family                    &family,
                        const Bonds                     &bonds,
                        const std::vector<double>       &u,
                        const double                     critical_stretch,
                        const std::vector<std::uint8_t> &unbreakable,
                        const Kinematics                 kinematics)
  {
    // not 0: under compression the largest ratio is negative, and its entry must be valid
    std::pair<double, std::size_t> worst{-std::numeric_limits<double>::infinity(), family.n_entries()};
    for (unsigned int i = 0; i < family.n_particles(); ++i)
      for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
        {
          const unsigned int j = family.neighbours[b];
          if (j < i || !bonds.intact[b] ||
              (!unbreakable.empty() && (unbreakable[i] || unbreakable[j])))
            continue;
          const double ratio = stretch(kinematics, particles, family, bonds, u, i, b) / critical_stretch;
          if (ratio > worst.first)
            worst = {ratio, b};
        }
    return worst;
  }
} // namespace pdfe::pd
