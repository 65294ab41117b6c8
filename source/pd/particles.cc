#include <pdfe/pd/particles.h>

#include <algorithm>
#include <cmath>

namespace pdfe::pd
{
  double
  Particles::max_area() const
  {
    return area.empty() ? 0 : *std::max_element(area.begin(), area.end());
  }

  double
  Particles::reference_spacing() const
  {
    return std::sqrt(max_area() / M_PI);
  }

  Particles
  make_particles(const dealii::Triangulation<2> &tria, const double thickness)
  {
    Particles          p;
    const unsigned int n = tria.n_active_cells();
    p.thickness          = thickness;
    p.position.resize(2 * n);
    p.area.resize(n);
    p.volume.resize(n);
    p.radius.resize(n);
    for (const auto &cell : tria.active_cell_iterators())
      {
        // the area centroid, not the vertex average cell->center(): the two
        // differ on distorted quads (SPEC §1)
        const unsigned int     i = cell->active_cell_index();
        const dealii::Point<2> c = cell->barycenter();
        p.position[2 * i]        = c[0];
        p.position[2 * i + 1]    = c[1];
        p.area[i]                = cell->measure();
        p.volume[i]              = p.area[i] * thickness;
        p.radius[i]              = std::sqrt(p.area[i] / M_PI);
      }
    return p;
  }
} // namespace pdfe::pd
