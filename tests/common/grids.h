#pragma once
// Small meshes and particle sets for tests.

#include <pdfe/pd/particles.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>

namespace pdfe::test
{
  /// A colorized nx x ny grid of square cells of size h with lower left corner at the origin.
  inline void
  uniform_grid(dealii::Triangulation<2> &tria, const unsigned int nx, const unsigned int ny, const double h)
  {
    dealii::GridGenerator::subdivided_hyper_rectangle(tria, {nx, ny}, dealii::Point<2>(0, 0),
                                                      dealii::Point<2>(nx * h, ny * h), true);
  }

  /// The particle closest to @p p.
  inline unsigned int
  closest_particle(const pd::Particles &particles, const dealii::Point<2> &p)
  {
    unsigned int best = 0;
    double       d    = 1e300;
    for (unsigned int i = 0; i < particles.size(); ++i)
      {
        const double e = std::hypot(particles.position[2 * i] - p[0], particles.position[2 * i + 1] - p[1]);
        if (e < d)
          {
            d    = e;
            best = i;
          }
      }
    return best;
  }
} // namespace pdfe::test
