#pragma once

#include <pdfe/pd/particles.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pdfe::pd
{
  /**
   * The families of all particles in compressed rows: the family of particle
   * i is `neighbours[offsets[i]] ... neighbours[offsets[i+1] - 1]`, sorted by
   * index. Particle j is in the family of i when either particle's partial
   * volume in the other's horizon is non-zero (doc/theory.md §1, (14)):
   * |xi_ij| < delta + max(R_i, R_j). The relation is symmetric, so every bond
   * appears in both rows; a family entry is a directed bond (i, j).
   */
  struct Family
  {
    std::vector<std::size_t>  offsets;     ///< n + 1 row starts
    std::vector<unsigned int> neighbours;  ///< j of each directed bond (i, j)
    double                    horizon = 0; ///< delta [m]

    /// The number of rows (particles).
    unsigned int
    n_particles() const
    {
      return offsets.empty() ? 0 : static_cast<unsigned int>(offsets.size() - 1);
    }
    /// Number of directed bonds (family entries), twice the number of bonds.
    std::size_t
    n_entries() const
    {
      return neighbours.size();
    }
    /// The particle i of family entry @p b (the directed bond (i, j)).
    unsigned int
    owner(const std::size_t b) const
    {
      return static_cast<unsigned int>(std::upper_bound(offsets.begin(), offsets.end(), b) - offsets.begin() - 1);
    }
  };

  /// Builds all families for horizon @p horizon with a nanoflann k-d tree.
  Family
  build_family(const Particles &particles, double horizon);
} // namespace pdfe::pd
