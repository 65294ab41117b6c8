#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/family.h>

#include <cstddef>

namespace pdfe::pd
{
  /**
   * The internal force density (13) of particles [begin, end):
   *   force_i = sum_j mu_ij stiffness_ij (|y| - |xi|) / |y| y,  y = p_j - p_i,
   * with @p current the current positions p = x + u (2 per particle).
   * Overwrites force[2i], force[2i+1]. Each particle sums its own row in
   * family order, so the result does not depend on how rows are split.
   */
  inline void
  internal_force(const Family      &family,
                 const Bonds       &bonds,
                 const double      *current,
                 double            *force,
                 const std::size_t  begin,
                 const std::size_t  end)
  {
    const unsigned int *neighbour = family.neighbours.data();
    const double       *length    = bonds.length.data();
    const double       *stiffness = bonds.stiffness.data();
    const std::uint8_t *intact    = bonds.intact.data();
    for (std::size_t i = begin; i < end; ++i)
      {
        const double xi0 = current[2 * i], xi1 = current[2 * i + 1];
        double       f0 = 0, f1 = 0;
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            const unsigned int j  = neighbour[b];
            const double       y0 = current[2 * j] - xi0;
            const double       y1 = current[2 * j + 1] - xi1;
            const double       l  = std::sqrt(y0 * y0 + y1 * y1);
            const double       k  = intact[b] * stiffness[b] * (1 - length[b] / l);
            f0 += k * y0;
            f1 += k * y1;
          }
        force[2 * i]     = f0;
        force[2 * i + 1] = f1;
      }
  }
} // namespace pdfe::pd
