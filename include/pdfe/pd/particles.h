#pragma once

#include <deal.II/grid/tria.h>

#include <vector>

namespace pdfe::pd
{
  /**
   * PD material particles at the area centroids of the active cells of a quad
   * mesh (SPEC §1): particle i is active cell i (`active_cell_index()`).
   * Flat arrays indexed by particle; positions interleaved (x0, y0, x1, ...).
   */
  struct Particles
  {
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
  };

  /// One particle per active cell of @p tria, at `cell->barycenter()`.
  Particles
  make_particles(const dealii::Triangulation<2> &tria, double thickness);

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
   * The volume-weighted least-squares rigid motion of @p field (2 values per
   * particle). Deterministic for any number of threads.
   */
  RigidMotion
  rigid_motion(const Particles &particles, const std::vector<double> &field);

  /// Subtracts rigid_motion(particles, field) from @p field.
  void
  remove_rigid_motion(const Particles &particles, std::vector<double> &field);
} // namespace pdfe::pd
