#include <pdfe/base/parallel.h>
#include <pdfe/base/point_cloud.h>
#include <pdfe/pd/family.h>


#include <algorithm>
#include <cmath>

namespace pdfe::pd
{
  Family
  build_family(const Particles &particles, const double horizon)
  {
    const unsigned int n     = particles.size();
    const double       r_max = *std::max_element(particles.radius.begin(),
                                           particles.radius.end());
    PointCloud         cloud{particles.position};
    KdTree             tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();

    // rows are searched in parallel into per-row lists, then packed in order
    std::vector<std::vector<unsigned int>> rows(n);
    const double search_radius = horizon + r_max;
    parallel::for_each_range(n, [&](const std::size_t begin, const std::size_t end) {
      std::vector<std::pair<unsigned int, double>> found;
      nanoflann::SearchParams                      params(32, 0, false);
      for (std::size_t i = begin; i < end; ++i)
        {
          found.clear();
          tree.radiusSearch(&particles.position[2 * i],
                            search_radius * search_radius,
                            found,
                            params);
          auto &row = rows[i];
          for (const auto &[j, distance_squared] : found)
            {
              const double reach = horizon + std::max(particles.radius[i],
                                                      particles.radius[j]);
              if (j != i && std::sqrt(distance_squared) < reach)
                row.push_back(j);
            }
          std::sort(row.begin(), row.end());
        }
    });

    Family family;
    family.horizon = horizon;
    family.offsets.resize(n + 1, 0);
    for (unsigned int i = 0; i < n; ++i)
      family.offsets[i + 1] = family.offsets[i] + rows[i].size();
    family.neighbours.resize(family.offsets[n]);
    for (unsigned int i = 0; i < n; ++i)
      std::copy(rows[i].begin(), rows[i].end(),
                family.neighbours.begin() + family.offsets[i]);
    return family;
  }
} // namespace pdfe::pd
