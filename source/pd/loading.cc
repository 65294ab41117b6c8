#include <pdfe/base/exceptions.h>
#include <pdfe/pd/loading.h>

#include <cmath>
#include <limits>
#include <map>

namespace pdfe::pd
{
  std::pair<dealii::Tensor<1, 2>, double>
  face_normal(const mesh::BoundaryFace &face)
  {
    const auto &[cell, f]             = face;
    const dealii::Tensor<1, 2> edge   = cell->face(f)->vertex(1) - cell->face(f)->vertex(0);
    const double               length = edge.norm();
    dealii::Tensor<1, 2>       n;
    n[0] = edge[1] / length;
    n[1] = -edge[0] / length;
    // orient away from the cell
    if (n * (cell->face(f)->center() - cell->center()) < 0)
      n = -n;
    return {n, length};
  }

  namespace
  {
    /// Distance from @p p to the segment [a, b].
    double
    distance_to_segment(const dealii::Point<2> &p, const dealii::Point<2> &a, const dealii::Point<2> &b)
    {
      const dealii::Tensor<1, 2> ab = b - a;
      const double               t  = std::clamp(((p - a) * ab) / ab.norm_square(), 0., 1.);
      return (p - (a + t * ab)).norm();
    }
  } // namespace

  std::vector<std::uint8_t>
  boundary_layer(const dealii::Triangulation<2> &tria, const Particles &particles,
                 const mesh::BoundarySelector &boundary, const double depth)
  {
    const auto                faces = boundary.select(tria);
    std::vector<std::uint8_t> in_layer(particles.size(), 0);
    for (const auto &[cell, f] : faces)
      in_layer[particles.particle_of_cell[cell->active_cell_index()]] = 1;
    if (depth > 0)
      for (unsigned int i = 0; i < particles.size(); ++i)
        {
          const dealii::Point<2> p(particles.position[2 * i], particles.position[2 * i + 1]);
          for (const auto &[cell, f] : faces)
            if (distance_to_segment(p, cell->face(f)->vertex(0), cell->face(f)->vertex(1)) < depth)
              {
                in_layer[i] = 1;
                break;
              }
        }
    return in_layer;
  }

  std::vector<double>
  traction_body_force(const dealii::Triangulation<2> &tria, const Particles &particles,
                      const std::vector<scene::TractionLoad> &tractions)
  {
    std::vector<double> b(2 * particles.size(), 0.);
    for (const auto &load : tractions)
      for (const auto &face : load.boundary.select(tria))
        {
          const auto [normal, length]  = face_normal(face);
          const unsigned int         i = particles.particle_of_cell[face.first->active_cell_index()];
          const dealii::Tensor<1, 2> t = load.traction(normal);
          for (unsigned int c = 0; c < 2; ++c)
            b[2 * i + c] += t[c] * length * particles.thickness / particles.volume[i];
        }
    return b;
  }

  DisplacementConstraints::DisplacementConstraints(const dealii::Triangulation<2> &tria, const Particles &particles_,
                                                   const std::vector<scene::DisplacementLoad> &loads_,
                                                   const double                                layer_depth)
    : particles(particles_)
    , loads(loads_)
  {
    std::map<unsigned int, unsigned int> owner; // dof -> load
    for (unsigned int l = 0; l < loads.size(); ++l)
      {
        std::vector<std::uint8_t> in_layer;
        if (loads[l].at_point)
          {
            // the particle nearest the point
            in_layer.assign(particles.size(), 0);
            unsigned int nearest = 0;
            double       best    = std::numeric_limits<double>::max();
            for (unsigned int i = 0; i < particles.size(); ++i)
              if (const double d = std::hypot(particles.position[2 * i] - loads[l].point[0],
                                              particles.position[2 * i + 1] - loads[l].point[1]);
                  d < best)
                {
                  best    = d;
                  nearest = i;
                }
            in_layer[nearest] = 1;
          }
        else
          in_layer = boundary_layer(tria, particles, loads[l].boundary, layer_depth);
        for (unsigned int i = 0; i < particles.size(); ++i)
          if (in_layer[i])
            for (unsigned int c = 0; c < 2; ++c)
              if (loads[l].constrains(c))
                owner[2 * i + c] = l;
      }
    for (const auto &[dof, l] : owner)
      {
        constrained.push_back(dof);
        load_of.push_back(l);
      }
  }

  std::vector<double>
  DisplacementConstraints::values(const double t) const
  {
    std::vector<double> v(constrained.size());
    for (std::size_t k = 0; k < constrained.size(); ++k)
      {
        const unsigned int     i = constrained[k] / 2;
        const dealii::Point<2> x(particles.position[2 * i], particles.position[2 * i + 1]);
        v[k] = loads[load_of[k]].value(x, constrained[k] % 2, t);
        if (!std::isfinite(v[k]))
          {
            const auto &load = loads[load_of[k]];
            throw NumericalFailure(load.where + ": '" + load.expression[constrained[k] % 2] + "' is " +
                                   scene::to_text(v[k]) + " at " + scene::point_text(x) + ", t = " + scene::to_text(t));
          }
      }
    return v;
  }
} // namespace pdfe::pd
