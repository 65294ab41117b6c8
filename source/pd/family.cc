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
    const double       r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
    PointCloud         cloud{particles.position};
    KdTree             tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();

    // Rows are searched in parallel, a block of rows at a time, each block
    // into one list, and then packed in order: one list per block instead of
    // one per row (a header and spare capacity each) lowers the peak of the
    // build (benchmarks/memory/README.md, 2026-12-24).
    constexpr std::size_t                  rows_per_block = 4096;
    const std::size_t                      n_blocks       = (std::size_t{n} + rows_per_block - 1) / rows_per_block;
    std::vector<std::vector<unsigned int>> blocks(n_blocks);
    Family                                 family;
    family.horizon = horizon;
    family.offsets.assign(n + 1, 0);
    const double search_radius = horizon + r_max;
    parallel::for_each_range(
      n_blocks,
      [&](const std::size_t first_block, const std::size_t end_block) {
        std::vector<std::pair<unsigned int, double>> found;
        nanoflann::SearchParams                      params(32, 0, false);
        for (std::size_t k = first_block; k < end_block; ++k)
          for (std::size_t i = k * rows_per_block; i < std::min<std::size_t>(n, (k + 1) * rows_per_block); ++i)
            {
              found.clear();
              tree.radiusSearch(&particles.position[2 * i], search_radius * search_radius, found, params);
              auto             &list  = blocks[k];
              const std::size_t start = list.size();
              for (const auto &[j, distance_squared] : found)
                {
                  const double reach = horizon + std::max(particles.radius[i], particles.radius[j]);
                  if (j != i && std::sqrt(distance_squared) < reach)
                    list.push_back(j);
                }
              std::sort(list.begin() + start, list.end());
              family.offsets[i + 1] = list.size() - start;
            }
      },
      1);

    for (unsigned int i = 0; i < n; ++i)
      family.offsets[i + 1] += family.offsets[i];
    family.neighbours.resize(family.offsets[n]);
    for (std::size_t k = 0; k < n_blocks; ++k)
      {
        std::copy(blocks[k].begin(), blocks[k].end(), family.neighbours.begin() + family.offsets[k * rows_per_block]);
        std::vector<unsigned int>().swap(blocks[k]);
      }
    return family;
  }
} // namespace pdfe::pd
