#include <pdfe/base/rigid_pins.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pdfe
{
  namespace
  {
    using dealii::Point;
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    /// The rank of a Gram matrix of rigid-motion rows.
    unsigned int
    rank(const SymmetricTensor<2, 3> &gram)
    {
      // Jacobi: the closed-form eigenvalues are off by ~1e-8 for a rank-1 matrix
      const auto   pairs = eigenvectors(gram, dealii::SymmetricTensorEigenvectorMethod::jacobi);
      unsigned int r     = 0;
      for (const auto &pair : pairs)
        r += pair.first > 1e-9 * std::max(1., pairs[0].first);
      return r;
    }

    /// The row of held component @p component at @p x: the rigid motion's value there.
    Tensor<1, 3>
    rigid_row(const Point<2> &x, const unsigned int component, const double length)
    {
      return component == 0 ? Tensor<1, 3>({1., 0., -x[1] / length}) : Tensor<1, 3>({0., 1., x[0] / length});
    }
  } // namespace

  std::vector<Tensor<1, 3>>
  free_rigid_motions(const std::vector<std::pair<Point<2>, unsigned int>> &held, const Point<2> &centre,
                     const double length)
  {
    SymmetricTensor<2, 3> gram;
    for (const auto &[x, component] : held)
      {
        const auto r = rigid_row(Point<2>(x - centre), component, length);
        gram += symmetrize(outer_product(r, r));
      }
    const auto                pairs = eigenvectors(gram, dealii::SymmetricTensorEigenvectorMethod::jacobi);
    std::vector<Tensor<1, 3>> free;
    for (const auto &pair : pairs)
      if (!(pair.first > 1e-9 * std::max(1., pairs[0].first)))
        free.push_back(pair.second);
    return free;
  }

  RigidPins
  rigid_motion_pins(const std::vector<Point<2>> &points, const std::vector<std::uint8_t> &can_pin,
                    const std::vector<std::pair<Point<2>, unsigned int>> &held)
  {
    RigidPins result;
    if (points.empty())
      return result;
    Point<2> lower = points.front(), upper = points.front();
    for (const auto &p : points)
      for (unsigned int d = 0; d < 2; ++d)
        {
          lower[d] = std::min(lower[d], p[d]);
          upper[d] = std::max(upper[d], p[d]);
        }
    const double length = std::max(lower.distance(upper), std::numeric_limits<double>::min());
    const auto   row = [&](const Point<2> &x, const unsigned int component) { return rigid_row(x, component, length); };
    SymmetricTensor<2, 3> gram;
    for (const auto &[x, component] : held)
      gram += symmetrize(outer_product(row(x, component), row(x, component)));
    result.complete = rank(gram) == 3;
    if (result.complete)
      return result;

    const auto             free_at = [&](const unsigned int p) { return can_pin[2 * p] || can_pin[2 * p + 1]; };
    constexpr unsigned int none    = std::numeric_limits<unsigned int>::max();
    unsigned int           first   = none;
    for (unsigned int p = 0; p < points.size(); ++p)
      if (free_at(p) && (first == none || lower.distance(points[p]) < lower.distance(points[first])))
        first = p;
    if (first == none)
      return result;
    unsigned int far = first;
    for (unsigned int p = 0; p < points.size(); ++p)
      if (free_at(p) && points[first].distance(points[p]) > points[first].distance(points[far]))
        far = p;

    const Tensor<1, 2>                  arm      = points[far] - points[first];
    const unsigned int                  rotation = std::abs(arm[0]) >= std::abs(arm[1]) ? 1 : 0;
    const std::array<PointComponent, 4> candidates{{{first, 0}, {first, 1}, {far, rotation}, {far, 1 - rotation}}};
    for (const auto &c : candidates)
      {
        if (!can_pin[2 * c.point + c.component])
          continue;
        const auto more =
          gram + symmetrize(outer_product(row(points[c.point], c.component), row(points[c.point], c.component)));
        if (rank(more) > rank(gram))
          {
            result.pins.push_back(c);
            gram = more;
          }
      }
    result.complete = rank(gram) == 3;
    return result;
  }
} // namespace pdfe
