#pragma once

#include <pdfe/base/registry.h>

#include <deal.II/base/point.h>

#include <memory>
#include <string>
#include <vector>

namespace pdfe::coupling
{
  /**
   * A shape of the PD region (`Coupling/PD region = NAME V1, V2, ...`,
   * doc/theory.md §17.6): a cell is PD when its barycentre lies in a part.
   * Each shape is one class registered in RegionShapeRegistry (the built-in
   * disc, ring and box: coupling/source/region_shapes.cc; a program's own:
   * examples/step-3), constructed from the numbers after its name.
   */
  class RegionShape
  {
  public:
    virtual ~RegionShape() = default;

    /// Whether @p x lies in the shape (its boundary included).
    virtual bool
    contains(const dealii::Point<2> &x) const = 0;
  };

  /**
   * The region shapes by name. A shape's constructor takes the numbers of
   * the scene entry, in metres, and throws InputError, saying what they
   * must be, when they do not fit; its description is its syntax, e.g.
   * "disc CX, CY, R (R > 0)".
   */
  using RegionShapeRegistry = Registry<RegionShape, const std::vector<double> &>;

  /**
   * One part of the PD region: every cell, no cell (an adaptive hybrid that
   * starts all FE), or the cells in a shape.
   */
  struct Region
  {
    /// What the part holds.
    enum class Kind
    {
      none, ///< no cell: an adaptive hybrid that starts all FE
      all,
      shape ///< the cells in `shape`
    };
    Kind                               kind = Kind::all; ///< all, none, or the cells in the shape
    std::shared_ptr<const RegionShape> shape;            ///< with Kind::shape
    std::string                        text;             ///< as the scene wrote it, for messages

    /// Whether @p x lies in the part.
    bool
    contains(const dealii::Point<2> &x) const
    {
      return kind == Kind::all || (kind == Kind::shape && shape->contains(x));
    }
  };
} // namespace pdfe::coupling

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::coupling::RegionShape, const std::vector<double> &>)
