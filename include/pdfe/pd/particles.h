#pragma once

#include <deal.II/grid/tria.h>

#include <mpi.h>

#include <cstdint>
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
    std::vector<unsigned int> cell;             ///< active cell index of particle i
    std::vector<unsigned int> particle_of_cell; ///< particle of active cell c
    std::vector<double>       position;         ///< reference position x_i [m], 2 per particle
    std::vector<double>       area;             ///< S_i = cell->measure() [m^2]
    std::vector<double>       volume;           ///< V_i = S_i t [m^3]
    std::vector<double>       radius;           ///< equivalent radius R_i = sqrt(S_i / pi) [m]
    double                    thickness = 0;    ///< t [m]

    /// The number of particles.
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
    /// Distributed: of the first @p n_owned particles of every rank of @p communicator.
    double
    diameter(unsigned int n_owned = static_cast<unsigned int>(-1), MPI_Comm communicator = MPI_COMM_SELF) const;
  };

  /// The particle that moved farthest under the displacement @p u (2 per particle).
  unsigned int
  farthest_moved(const Particles &particles, const std::vector<double> &u);

  /**
   * One particle per locally owned active cell of @p tria (every cell of a
   * serial Triangulation), at `cell->barycenter()`, in Hilbert order (ties by
   * CellId) over the bounding square of the owned cells of all ranks of
   * @p communicator. `particle_of_cell` is invalid_unsigned_int for the cells
   * that are not owned. Collective. For the gids of a distributed mesh see
   * owned_particles().
   */
  Particles
  make_particles(const dealii::Triangulation<2> &tria, double thickness, MPI_Comm communicator = MPI_COMM_SELF);

  /// The square over which particles are numbered: the points' bounding box, widened to its longer side.
  struct HilbertSquare
  {
    double low[2] = {0, 0}; ///< the lower left corner [m]
    double side   = 1;      ///< the side [m]

    /// Around @p points (2 per point) of all ranks of @p communicator: the same bits for any split of them.
    static HilbertSquare
    around(const std::vector<double> &points, MPI_Comm communicator);
  };

  /**
   * The Hilbert key of each of @p points (2 per point) on a 2^32 x 2^32 grid
   * over @p square. The particles are numbered by (key, CellId) (doc/theory.md
   * §18.1): a function of each cell alone once the square is known, so that
   * ranks that hold different cells number them as one.
   */
  std::vector<std::uint64_t>
  hilbert_keys(const std::vector<double> &points, const HilbertSquare &square);

  /// A small rigid motion u(x) = translation + rotation e_z x (x - centre).
  struct RigidMotion
  {
    double centre[2]      = {0, 0}; ///< the volume-weighted centre [m]
    double translation[2] = {0, 0}; ///< [m]
    double rotation       = 0;      ///< about the centre [rad]

    /// Component @p c of the motion at (x, y).
    double
    operator()(const double x, const double y, const unsigned int c) const
    {
      return c == 0 ? translation[0] - rotation * (y - centre[1]) : translation[1] + rotation * (x - centre[0]);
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
    /// Distributed: of the first @p n_owned particles of every rank of @p communicator.
    explicit RigidModes(const Particles &particles, unsigned int n_owned = static_cast<unsigned int>(-1),
                        MPI_Comm communicator = MPI_COMM_SELF);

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
    double                     polar_moment; ///< sum V |r|^2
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
