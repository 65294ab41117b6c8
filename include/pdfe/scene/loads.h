#pragma once

#include <pdfe/mesh/boundary.h>
#include <pdfe/scene/entries.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pdfe::scene
{
  /**
   * A traction on a boundary: a normal stress (positive in tension, along the
   * outward normal of each face) or a fixed vector [Pa]. Scaled by the load
   * factor t in [0, 1].
   */
  struct TractionLoad
  {
    mesh::BoundarySelector boundary;             ///< where the traction acts
    bool                   normal        = true; ///< along the outward normal (normal_stress), or a vector
    double                 normal_stress = 0;    ///< [Pa], when normal
    dealii::Tensor<1, 2>   vector;               ///< [Pa], when not normal
    std::string            where;                ///< origin, for messages

    /// The traction [Pa] at load factor 1 on a face with outward @p normal_vector.
    dealii::Tensor<1, 2>
    traction(const dealii::Tensor<1, 2> &normal_vector) const
    {
      return normal ? normal_stress * normal_vector : vector;
    }
  };

  /**
   * A prescribed displacement on a boundary: per component a muParser
   * expression in x, y (reference position, m) and t (load factor), or free.
   * PD applies it to a boundary layer of particles, FE as a Dirichlet condition.
   * On a point ('point X, Y: UX, UY', a pin or a roller as in Abaqus) PD
   * holds the particle nearest the point and FE the vertex nearest it.
   */
  struct DisplacementLoad
  {
    mesh::BoundarySelector     boundary;         ///< where the displacement is prescribed
    bool                       at_point = false; ///< a support on a point ('point X, Y: ...'), not a boundary
    dealii::Point<2>           point;            ///< [m], when at_point
    std::array<std::string, 2> expression;       ///< empty = component free
    std::string                where;            ///< origin, for messages

    /// "y=min", "id 3", "point 0.03 0": what it holds, for messages and column names (no comma: CSV).
    std::string
    description() const
    {
      return at_point ? "point " + to_text(point[0]) + " " + to_text(point[1]) : boundary.description();
    }

    /// Whether component @p component is prescribed.
    bool
    constrains(const unsigned int component) const
    {
      return !expression[component].empty();
    }
    /// The prescribed component @p component at @p point and load factor @p t.
    double
    value(const dealii::Point<2> &point, unsigned int component, double t) const;

    /// Compiles the expressions; throws InputError naming `where` if invalid.
    void
    compile();

  private:
    std::array<std::shared_ptr<dealii::FunctionParser<2>>, 2> functions;
  };

  /**
   * All loads and constraints of a scene (subsection "Loads"):
   *   set Traction = y=max: normal 30e6; y=min: normal 30e6
   *   set Prescribed displacement = y=min: 0, 0; y=max: free, 1e-5*t
   */
  struct Loads
  {
    std::vector<TractionLoad>     tractions;     ///< Loads/Traction
    std::vector<DisplacementLoad> displacements; ///< Loads/Prescribed displacement
    /// Depth [m] of the PD boundary layer that follows a prescribed
    /// displacement; 0 = the cells with a face on the boundary.
    double layer_depth = 0;

    /// True when no displacement is prescribed: rigid-body modes are free.
    bool
    pure_traction() const
    {
      return displacements.empty();
    }

    /// Declares the entries of the subsection Loads.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @p names: the boundary names of the mesh file, usable as selectors
    void
    parse_parameters(Entries &entries, const mesh::BoundaryNames &names = {});
  };
} // namespace pdfe::scene
