#include <pdfe/base/parallel.h>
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
  RigidMotion
  rigid_motion(const Particles &particles, const std::vector<double> &field)
  {
    const auto       &x = particles.position;
    const auto       &v = particles.volume;
    const std::size_t n = particles.size();
    const auto m = parallel::sum<5>(n, [&](const std::size_t i, std::array<double, 5> &s) {
      s[0] += v[i];
      s[1] += v[i] * x[2 * i];
      s[2] += v[i] * x[2 * i + 1];
      s[3] += v[i] * field[2 * i];
      s[4] += v[i] * field[2 * i + 1];
    });
    RigidMotion motion;
    motion.centre[0]      = m[1] / m[0];
    motion.centre[1]      = m[2] / m[0];
    motion.translation[0] = m[3] / m[0];
    motion.translation[1] = m[4] / m[0];
    // with the centroid as centre, rotation and translation decouple
    const auto r = parallel::sum<2>(n, [&](const std::size_t i, std::array<double, 2> &s) {
      const double rx = x[2 * i] - motion.centre[0], ry = x[2 * i + 1] - motion.centre[1];
      s[0] += v[i] * (rx * (field[2 * i + 1] - motion.translation[1]) -
                      ry * (field[2 * i] - motion.translation[0]));
      s[1] += v[i] * (rx * rx + ry * ry);
    });
    motion.rotation = r[0] / r[1];
    return motion;
  }

  void
  remove_rigid_motion(const Particles &particles, std::vector<double> &field)
  {
    const RigidMotion motion = rigid_motion(particles, field);
    const auto       &x      = particles.position;
    parallel::for_each_range(particles.size(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (unsigned int c = 0; c < 2; ++c)
          field[2 * i + c] -= motion(x[2 * i], x[2 * i + 1], c);
    });
  }
} // namespace pdfe::pd
