#pragma once

#include <deal.II/grid/tria.h>

#include <vector>

namespace pdfe::pd
{
  /**
   * PD material particles at the area centroids of the active cells of a quad
   * mesh (doc/theory.md §1), one per cell, numbered along a Hilbert curve so that
   * neighbours in space are neighbours in memory: particle i belongs to the
   * active cell `cell[i]`, and cell c carries particle `particle_of_cell[c]`.
   * Flat arrays indexed by particle; positions interleaved (x0, y0, x1, ...).
   */
  struct Particles
  {
    std::vector<unsigned int> cell;              ///< active cell index of particle i
    std::vector<unsigned int> particle_of_cell;  ///< particle of active cell c
    std::vector<double> position;  ///< reference position x_i [m], 2 per particle
    std::vector<double> area;      ///< S_i = cell->measure() [m^2]
    std::vector<double> volume;    ///< V_i = S_i t [m^3]
    std::vector<double> radius;    ///< equivalent radius R_i = sqrt(S_i / pi) [m]
    double              thickness = 0;

    unsigned int
    size() const
    {
      return static_cast<unsigned int>(area.size());
    }

    /// S_max, the largest cell area.
    double
    max_area() const;

    /// dx_r = sqrt(S_max / pi), the reference spacing of the horizon (3.1.2).
    double
    reference_spacing() const;

    /// The diagonal of the particles' bounding box [m]: no displacement of a
    /// converging solution may exceed it (the solvers' divergence guard).
    double
    diameter() const;
  };

  /// The particle that moved farthest under the displacement @p u (2 per particle).
  unsigned int
  farthest_moved(const Particles &particles, const std::vector<double> &u);

  /// One particle per active cell of @p tria, at `cell->barycenter()`, in Hilbert order.
  Particles
  make_particles(const dealii::Triangulation<2> &tria, double thickness);

  /**
   * The order of @p points (2 per point) along a Hilbert curve through their
   * bounding box: order[k] is the k-th point. Ties keep the input order.
   */
  std::vector<unsigned int>
  hilbert_order(const std::vector<double> &points);

  /// A small rigid motion u(x) = translation + rotation e_z x (x - centre).
  struct RigidMotion
  {
    double centre[2]      = {0, 0};
    double translation[2] = {0, 0};
    double rotation       = 0;

    /// Component @p c of the motion at (x, y).
    double
    operator()(const double x, const double y, const unsigned int c) const
    {
      return c == 0 ? translation[0] - rotation * (y - centre[1]) :
                      translation[1] + rotation * (x - centre[0]);
    }
  };

  /**
   * The rigid-body modes of a particle set, for volume-weighted least-squares
   * fits: with the volume centroid as centre, translation and rotation
   * decouple, so a field's rigid motion follows from three sums,
   * sum V u_x, sum V u_y and sum V (r x u), r = x - centre.
   */
  class RigidModes
  {
  public:
    explicit RigidModes(const Particles &particles);

    /// Adds particle @p i's terms of the three sums for the value (u0, u1).
    void
    add_moments(const unsigned int i, const double u0, const double u1, double *sums) const
    {
      const double v = volume[i];
      sums[0] += v * u0;
      sums[1] += v * u1;
      sums[2] += v * ((position[2 * i] - centre[0]) * u1 - (position[2 * i + 1] - centre[1]) * u0);
    }

    /// The rigid motion of the three sums.
    RigidMotion
    motion(const double *sums) const
    {
      RigidMotion m;
      m.centre[0]      = centre[0];
      m.centre[1]      = centre[1];
      m.translation[0] = sums[0] / total_volume;
      m.translation[1] = sums[1] / total_volume;
      m.rotation       = sums[2] / polar_moment;
      return m;
    }

  private:
    const std::vector<double> &position;
    const std::vector<double> &volume;
    double                     centre[2];
    double                     total_volume;
    double                     polar_moment;  ///< sum V |r|^2
  };

  /**
   * The volume-weighted least-squares rigid motion of @p field (2 values per
   * particle). Deterministic for any number of threads.
   */
  RigidMotion
  rigid_motion(const Particles &particles, const std::vector<double> &field);

  /// Subtracts rigid_motion(particles, field) from @p field.
  void
  remove_rigid_motion(const Particles &particles, std::vector<double> &field);
} // namespace pdfe::pd
