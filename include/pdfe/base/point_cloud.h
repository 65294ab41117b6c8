#pragma once

#include <nanoflann.hpp>

#include <cstddef>
#include <vector>

namespace pdfe
{
  /// nanoflann's view of points given as (x0, y0, x1, y1, ...): all of them, or those of @p subset.
  struct PointCloud
  {
    const std::vector<double>       &position;         ///< the points' coordinates, 2 per point
    const std::vector<unsigned int> *subset = nullptr; ///< the points in the cloud, in order; null: all

    /// The number of points (nanoflann's adaptor interface).
    std::size_t
    kdtree_get_point_count() const
    {
      return subset != nullptr ? subset->size() : position.size() / 2;
    }
    /// Coordinate @p d of point @p k (nanoflann's adaptor interface).
    double
    kdtree_get_pt(const std::size_t k, const std::size_t d) const
    {
      return position[2 * (subset != nullptr ? (*subset)[k] : k) + d];
    }
    template <class BoundingBox>
    /// No precomputed bounding box: nanoflann computes it (its adaptor interface).
    bool
    kdtree_get_bbox(BoundingBox &) const
    {
      return false;
    }
  };

  /// A 2D k-d tree over a PointCloud; its indices count the cloud's points.
  using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>, PointCloud, 2, unsigned int>;

  /// The nearest of a set of points (as PointCloud: all, or those of a subset) to a query point, by a k-d tree.
  class NearestPoint
  {
  public:
    /// @p position must outlive this; the set must not be empty.
    explicit NearestPoint(const std::vector<double> &position, const std::vector<unsigned int> *subset = nullptr)
      : cloud{position, subset}
      , tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16))
    {
      tree.buildIndex();
    }
    NearestPoint(const NearestPoint &) = delete;
    NearestPoint &
    operator=(const NearestPoint &) = delete;

    /// The nearest point and its squared distance.
    struct Found
    {
      unsigned int index;            ///< of the point in the set (counting the subset's points)
      double       squared_distance; ///< to it
    };
    /// The nearest point to (@p x[0], @p x[1]).
    Found
    operator()(const double *x) const
    {
      Found found{0, 0};
      tree.knnSearch(x, 1, &found.index, &found.squared_distance);
      return found;
    }

  private:
    const PointCloud cloud;
    KdTree           tree;
  };
} // namespace pdfe
