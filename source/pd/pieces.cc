#include <pdfe/base/rigid_pins.h>
#include <pdfe/pd/pieces.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pdfe::pd
{
  std::string
  rigid_motion_text(const dealii::Tensor<1, 3> &motion, const dealii::Point<2> &centre, const double length)
  {
    // u = (a - w (y - c_y), b + w (x - c_x)) vanishes at c + (-b, a) / w
    const double       a = motion[0], b = motion[1], w = motion[2] / length;
    std::ostringstream text;
    if (std::abs(motion[2]) > 1e-3 * std::hypot(a, b))
      text << "the rotation about (" << centre[0] - b / w << ", " << centre[1] + a / w << ")";
    else if (std::abs(b) <= 1e-6 * std::abs(a))
      text << "the translation along x";
    else if (std::abs(a) <= 1e-6 * std::abs(b))
      text << "the translation along y";
    else
      text << "the translation along (" << a / std::hypot(a, b) << ", " << b / std::hypot(a, b) << ")";
    return text.str();
  }

  Pieces
  describe_pieces(const Particles &particles, std::vector<unsigned int> of, const unsigned int n_pieces,
                  const std::vector<std::uint8_t> &held, const std::vector<double> &force)
  {
    Pieces result;
    result.of = std::move(of);
    result.list.resize(n_pieces);
    const auto        &x = particles.position;
    const unsigned int n = particles.size();
    struct Moments
    {
      double volume = 0, centre[2] = {0, 0}, lower[2] = {1e300, 1e300}, upper[2] = {-1e300, -1e300};
      std::vector<std::pair<dealii::Point<2>, unsigned int>> held;
    };
    std::vector<Moments> m(n_pieces);
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int k = result.of[i];
        Piece             &p = result.list[k];
        if (p.size++ == 0)
          p.first = i;
        auto &q = m[k];
        q.volume += particles.volume[i];
        for (unsigned int d = 0; d < 2; ++d)
          {
            q.centre[d] += particles.volume[i] * x[2 * i + d];
            q.lower[d] = std::min(q.lower[d], x[2 * i + d]);
            q.upper[d] = std::max(q.upper[d], x[2 * i + d]);
            if (held[2 * i + d])
              q.held.emplace_back(dealii::Point<2>(x[2 * i], x[2 * i + 1]), d);
          }
      }
    for (unsigned int k = 0; k < n_pieces; ++k)
      {
        auto &q = m[k];
        for (unsigned int d = 0; d < 2; ++d)
          q.centre[d] /= q.volume;
        result.list[k].supported = !q.held.empty();
      }
    // the load of each piece: force and moment about its centroid
    std::vector<std::array<double, 3>> load(n_pieces, {0., 0., 0.});
    if (!force.empty())
      for (unsigned int i = 0; i < n; ++i)
        {
          const unsigned int k  = result.of[i];
          const double       fx = force[2 * i], fy = force[2 * i + 1];
          load[k][0] += fx;
          load[k][1] += fy;
          load[k][2] += (x[2 * i] - m[k].centre[0]) * fy - (x[2 * i + 1] - m[k].centre[1]) * fx;
          result.list[k].load += std::hypot(fx, fy);
        }
    for (unsigned int k = 0; k < n_pieces; ++k)
      {
        auto        &q = m[k];
        const double length =
          std::max(std::hypot(q.upper[0] - q.lower[0], q.upper[1] - q.lower[1]), particles.reference_spacing());
        const auto free = free_rigid_motions(q.held, dealii::Point<2>(q.centre[0], q.centre[1]), length);
        Piece     &p    = result.list[k];
        p.held          = free.empty();
        p.centre        = dealii::Point<2>(q.centre[0], q.centre[1]);
        p.length        = length;
        // (a, b, w L) . (F_x, F_y, M / L): the work of the load along the free motion
        for (const auto &mode : free)
          {
            const double work = mode[0] * load[k][0] + mode[1] * load[k][1] + mode[2] * load[k][2] / length;
            p.driving_force   = std::max(p.driving_force, std::abs(work));
            p.driven_motion += work * mode;
          }
      }
    result.largest = std::max_element(result.list.begin(), result.list.end(),
                                      [](const Piece &a, const Piece &b) { return a.size < b.size; }) -
                     result.list.begin();
    return result;
  }
} // namespace pdfe::pd
