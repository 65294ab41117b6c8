#include <pdfe/base/reaction.h>

#include <algorithm>

namespace pdfe
{
  std::pair<std::array<double, 2>, double>
  Reaction::net() const
  {
    std::array<double, 2> sum{};
    double                scale = 0;
    for (unsigned int c = 0; c < 2; ++c)
      {
        double magnitude = load_magnitude[c] + std::abs(pins[c]);
        sum[c]           = load[c] + pins[c];
        for (const auto &r : supports)
          {
            sum[c] += r[c];
            magnitude += std::abs(r[c]);
          }
        scale = std::max(scale, magnitude / 2);
      }
    return {sum, scale};
  }

  double
  Reaction::imbalance() const
  {
    const auto [sum, scale] = net();
    return scale > 0 ? std::hypot(sum[0], sum[1]) / scale : 0.;
  }

  double
  Reaction::unconserved() const
  {
    // sum = -(internal forces over every row) + residual (doc/theory.md §9)
    const auto [sum, scale] = net();
    return scale > 0 ? std::hypot(sum[0] - residual[0], sum[1] - residual[1]) / scale : 0.;
  }
} // namespace pdfe
