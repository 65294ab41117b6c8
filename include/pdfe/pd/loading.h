#pragma once

#include <pdfe/pd/particles.h>
#include <pdfe/scene/loads.h>

#include <deal.II/grid/tria.h>

#include <cstdint>
#include <vector>

namespace pdfe::pd
{
  /// The outward unit normal and the length of a straight boundary face.
  std::pair<dealii::Tensor<1, 2>, double>
  face_normal(const mesh::BoundaryFace &face);

  /**
   * The particles of the layer along @p boundary: those whose cell has a face
   * on it and, for @p depth > 0, every particle closer than @p depth [m] to
   * one of its faces (1 = in the layer).
   */
  std::vector<std::uint8_t>
  boundary_layer(const dealii::Triangulation<2> &tria, const Particles &particles,
                 const mesh::BoundarySelector &boundary, double depth);

  /**
   * The body force density b (2 per particle, load factor 1) of the tractions
   * (24): a particle whose cell has faces on a loaded boundary gets
   * b_i = sum_faces traction L_f t / V_i, so that sum_i b_i V_i = traction L t.
   */
  std::vector<double>
  traction_body_force(const dealii::Triangulation<2> &tria, const Particles &particles,
                      const std::vector<scene::TractionLoad> &tractions);

  /**
   * The particles that follow the prescribed displacements: those whose cell
   * has a face on the boundary, and, for a layer depth > 0, every particle
   * closer than the depth to one of the boundary's faces. Where loads overlap
   * (a corner) the later load wins for the components it prescribes.
   */
  class DisplacementConstraints
  {
  public:
    /// The particles that @p loads hold, within @p layer_depth of their boundaries (0: the cells on them).
    DisplacementConstraints(const dealii::Triangulation<2> &tria, const Particles &particles,
                            const std::vector<scene::DisplacementLoad> &loads, double layer_depth);

    /// Constrained degrees of freedom 2 i + component, sorted.
    /// The load that prescribes each of dofs().
    const std::vector<unsigned int> &
    load_of_dof() const
    {
      return load_of;
    }

    /// The held degrees of freedom, sorted.
    const std::vector<unsigned int> &
    dofs() const
    {
      return constrained;
    }

    /// The prescribed value of each of dofs() at load factor @p t.
    std::vector<double>
    values(double t) const;

    /// Whether nothing is held.
    bool
    empty() const
    {
      return constrained.empty();
    }

    /// The number of prescribed-displacement loads (the values of load_of_dof() are below it).
    std::size_t
    n_loads() const
    {
      return loads.size();
    }

  private:
    const Particles                            &particles;
    const std::vector<scene::DisplacementLoad> &loads;
    std::vector<unsigned int>                   constrained;
    std::vector<unsigned int>                   load_of; ///< which load sets each dof
  };
} // namespace pdfe::pd
