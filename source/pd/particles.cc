#include <pdfe/base/parallel.h>
#include <pdfe/pd/particles.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/cell_id.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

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

  double
  Particles::diameter(const unsigned int n_owned, const MPI_Comm communicator) const
  {
    double low[2] = {1e300, 1e300}, high[2] = {-1e300, -1e300};
    for (std::size_t i = 0; i < std::min(n_owned, size()); ++i)
      for (unsigned int c = 0; c < 2; ++c)
        {
          low[c]  = std::min(low[c], position[2 * i + c]);
          high[c] = std::max(high[c], position[2 * i + c]);
        }
    for (unsigned int c = 0; c < 2; ++c) // exact: the same bits for any split
      {
        low[c]  = dealii::Utilities::MPI::min(low[c], communicator);
        high[c] = dealii::Utilities::MPI::max(high[c], communicator);
      }
    return std::hypot(high[0] - low[0], high[1] - low[1]);
  }

  unsigned int
  farthest_moved(const Particles &particles, const std::vector<double> &u)
  {
    unsigned int worst = 0;
    for (unsigned int i = 1; i < particles.size(); ++i)
      if (std::hypot(u[2 * i], u[2 * i + 1]) > std::hypot(u[2 * worst], u[2 * worst + 1]))
        worst = i;
    return worst;
  }

  HilbertSquare
  HilbertSquare::around(const std::vector<double> &points, const MPI_Comm communicator)
  {
    double low[2]  = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double high[2] = {-low[0], -low[1]};
    for (std::size_t i = 0; i < points.size() / 2; ++i)
      for (unsigned int d = 0; d < 2; ++d)
        {
          low[d]  = std::min(low[d], points[2 * i + d]);
          high[d] = std::max(high[d], points[2 * i + d]);
        }
    HilbertSquare square;
    for (unsigned int d = 0; d < 2; ++d) // min and max are exact: any split of the points gives these bits
      {
        square.low[d] = dealii::Utilities::MPI::min(low[d], communicator);
        high[d]       = dealii::Utilities::MPI::max(high[d], communicator);
      }
    square.side = std::max({high[0] - square.low[0], high[1] - square.low[1], 1e-300});
    return square;
  }

  std::vector<std::uint64_t>
  hilbert_keys(const std::vector<double> &points, const HilbertSquare &square)
  {
    // deal.II's curve on a square 2^32 x 2^32 grid. Not deal.II's
    // floating-point overload: it scales each axis to its own extent, which
    // loses locality on elongated domains (an 8:1 strip, 80,000 particles,
    // m = 3: 17.2 instead of 14.2 cache lines of positions per family,
    // median |i - j| 40 instead of 13; equal on square domains). The curve
    // is nested and the scaling a power of two, so points apart on the
    // former 2^16 grid keep that grid's order (tests/pd).
    constexpr int                             bits  = 32;
    constexpr double                          cells = 4294967296.; // 2^32
    const std::size_t                         n     = points.size() / 2;
    std::vector<std::array<std::uint64_t, 2>> grid(n);
    for (std::size_t i = 0; i < n; ++i)
      for (unsigned int d = 0; d < 2; ++d)
        grid[i][d] = std::min<std::uint64_t>((std::uint64_t(1) << bits) - 1,
                                             static_cast<std::uint64_t>((points[2 * i + d] - square.low[d]) /
                                                                        square.side * cells));
    const auto                 index = dealii::Utilities::inverse_Hilbert_space_filling_curve<2>(grid, bits);
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i)
      keys[i] = dealii::Utilities::pack_integers<2>(index[i], bits);
    return keys;
  }

  Particles
  make_particles(const dealii::Triangulation<2> &tria, const double thickness, const MPI_Comm communicator)
  {
    // the owned cells, k = 0 .. n - 1 in cell order
    std::vector<dealii::Triangulation<2>::active_cell_iterator> owned;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        owned.push_back(cell);
    const unsigned int          n = static_cast<unsigned int>(owned.size());
    std::vector<double>         centroid(2 * n);
    std::vector<dealii::CellId> id(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        // the area centroid, not the vertex average cell->center(): the two
        // differ on distorted quads (doc/theory.md §1)
        const dealii::Point<2> c = owned[k]->barycenter();
        centroid[2 * k]          = c[0];
        centroid[2 * k + 1]      = c[1];
        id[k]                    = owned[k]->id();
      }
    // the global ids (doc/theory.md §18.1): Hilbert keys, ties by CellId
    const auto                keys = hilbert_keys(centroid, HilbertSquare::around(centroid, communicator));
    std::vector<unsigned int> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
      return keys[a] != keys[b] ? keys[a] < keys[b] : id[a] < id[b];
    });
    Particles p;
    p.thickness = thickness;
    p.cell.resize(n);
    p.particle_of_cell.assign(tria.n_active_cells(), dealii::numbers::invalid_unsigned_int);
    p.position.resize(2 * n);
    p.area.resize(n);
    p.volume.resize(n);
    p.radius.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const auto &cell                              = owned[order[i]];
        p.cell[i]                                     = cell->active_cell_index();
        p.particle_of_cell[cell->active_cell_index()] = i;
        p.position[2 * i]                             = centroid[2 * order[i]];
        p.position[2 * i + 1]                         = centroid[2 * order[i] + 1];
        p.area[i]                                     = cell->measure();
        p.volume[i]                                   = p.area[i] * thickness;
        p.radius[i]                                   = std::sqrt(p.area[i] / M_PI);
      }
    return p;
  }

  RigidModes::RigidModes(const Particles &particles, const unsigned int n_owned, const MPI_Comm communicator)
    : position(particles.position)
    , volume(particles.volume)
  {
    const std::size_t n = std::min(n_owned, particles.size());
    const auto        m = parallel::sum<3>(
      n,
      [&](const std::size_t i, std::array<double, 3> &s) {
        s[0] += volume[i];
        s[1] += volume[i] * position[2 * i];
        s[2] += volume[i] * position[2 * i + 1];
      },
      communicator);
    total_volume = m[0];
    centre[0]    = m[1] / m[0];
    centre[1]    = m[2] / m[0];
    polar_moment = parallel::sum<1>(
      n,
      [&](const std::size_t i, std::array<double, 1> &s) {
        const double rx = position[2 * i] - centre[0], ry = position[2 * i + 1] - centre[1];
        s[0] += volume[i] * (rx * rx + ry * ry);
      },
      communicator)[0];
  }

  RigidMotion
  rigid_motion(const Particles &particles, const std::vector<double> &field)
  {
    const RigidModes modes(particles);
    const auto       sums = parallel::sum<3>(particles.size(), [&](const std::size_t i, std::array<double, 3> &s) {
      modes.add_moments(i, field[2 * i], field[2 * i + 1], s.data());
    });
    return modes.motion(sums.data());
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
