#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace pdfe
{
  /// A degree of freedom at a point: the point's index and the component (0: x, 1: y).
  struct PointComponent
  {
    unsigned int point;     ///< the point (a vertex or particle index)
    unsigned int component; ///< the displacement component held (0: x, 1: y)
  };

  /// The pins that rigid_motion_pins() chose.
  struct RigidPins
  {
    std::vector<PointComponent> pins;             ///< the pinned components
    bool                        complete = false; ///< false: some rigid motion is still free
  };

  /**
   * The small rigid motions u = (a - w (y - c_y), b + w (x - c_x)) that the
   * @p held components leave free, as an orthonormal basis of the vectors
   * (a, b, w L) (c: @p centre, L: @p length, so that all three have the
   * units of a displacement). Empty when the held components rule out every
   * rigid motion.
   */
  std::vector<dealii::Tensor<1, 3>>
  free_rigid_motions(const std::vector<std::pair<dealii::Point<2>, unsigned int>> &held, const dealii::Point<2> &centre,
                     double length);

  /**
   * Degrees of freedom to hold at zero so that no small rigid motion
   * u = (a - w y, b + w x) is left free by the @p held ones. A rigid motion
   * is ruled out unless it vanishes at all held components: the free ones
   * are the null space of the Gram matrix of the rows (1, 0, -y/L) of held x
   * components and (0, 1, x/L) of held y components (L: the diagonal of the
   * points' bounding box). Pins are added greedily from both components at
   * the candidate nearest the lower-left corner of the bounding box and at
   * the candidate farthest from it (the component a rotation about the first
   * moves most first) until no rigid motion is left: three pins without
   * supports, one (u_x) for rollers `y=min: free, 0`. A load in equilibrium
   * in the free directions puts no reaction on them, so they only select
   * one of the rigid motions.
   *
   * @param points   the points that carry degrees of freedom (FE vertices, PD particles)
   * @param can_pin  can_pin[2 p + c] != 0: component c at point p is free and may be pinned
   * @param held     where components are held already, and which
   */
  RigidPins
  rigid_motion_pins(const std::vector<dealii::Point<2>> &points, const std::vector<std::uint8_t> &can_pin,
                    const std::vector<std::pair<dealii::Point<2>, unsigned int>> &held);
} // namespace pdfe
