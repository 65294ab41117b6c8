#pragma once

#include <array>
#include <cmath>
#include <utility>
#include <vector>

namespace pdfe
{
  /**
   * The forces on the held rows of a solved system (doc/theory.md §4, §9):
   * on each held row r, R_r = (K q - f)_r = -(f_int(q) + f_ext)_r, the force
   * the support exerts on the body [N], summed per support. The reactions
   * and the load sum to zero when the system conserves momentum and its free
   * rows are in equilibrium; imbalance() says by how much they do not.
   */
  struct Reaction
  {
    /// per prescribed-displacement load (Loads/Prescribed displacement, in order): its x and y [N]
    std::vector<std::array<double, 2>> supports;
    /**
     * the rows held otherwise [N]: the pins against the rigid motions the
     * supports leave free, frozen pieces, and a free body's gauge (the rigid
     * part of the load or force a solver takes out)
     */
    std::array<double, 2> pins           = {{0, 0}};
    std::array<double, 2> load           = {{0, 0}}; ///< the applied load f_ext, summed over every row [N]
    std::array<double, 2> load_magnitude = {{0, 0}}; ///< sum over the rows of |f_ext| [N]
    /// the force f_int + f_ext left on the free rows, summed (0 in equilibrium; a free body's gauge takes its rigid part) [N]
    std::array<double, 2> residual = {{0, 0}};

    /// The load @p f [N] of a row of component @p c, added to load and load_magnitude.
    void
    add_load(const unsigned int c, const double f)
    {
      load[c] += f;
      load_magnitude[c] += std::abs(f);
    }

    /**
     * |sum of the supports, the pins and the load| over the force that runs
     * through the body, the larger over both components of half the sum of
     * the magnitudes of all of them (30 N for a clamped plate under 30 N, or
     * for a free one pulled by 30 N at both ends); 0 without any force.
     */
    double
    imbalance() const;

    /**
     * The part of imbalance() that is not the free rows' residual: the sum
     * of the internal forces over every row, which a momentum-conserving
     * system keeps at zero, over the same force.
     */
    double
    unconserved() const;

  private:
    /// The sum of the supports, the pins and the load, and the force through the body.
    std::pair<std::array<double, 2>, double>
    net() const;
  };
} // namespace pdfe
