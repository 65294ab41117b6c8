#pragma once

#include <pdfe/scene/material.h>

#include <deal.II/numerics/data_postprocessor.h>

#include <string>
#include <vector>

namespace pdfe::fe
{
  /**
   * Plane-stress Cauchy stress of a 2-component displacement field, for
   * DataOut: `sigma_xx`, `sigma_yy`, `sigma_xy` and the von Mises stress
   * `von_mises` = sqrt(sxx^2 - sxx syy + syy^2 + 3 sxy^2), all in Pa. Works on
   * any DoFHandler whose first two components are the displacement (the FE
   * solution, or the node-averaged PD displacement on the scene mesh).
   *
   * @code
   *   StressPostprocessor stress_output(material);
   *   data_out.add_data_vector(dofs, displacement, stress_output);
   * @endcode
   */
  class StressPostprocessor : public dealii::DataPostprocessor<2>
  {
  public:
    /// @param prefix put before every name, e.g. "pd_" for the PD stress
    explicit StressPostprocessor(const scene::Material &material, const std::string &prefix = "");

    /// The strain and stress components at the evaluation points.
    void
    evaluate_vector_field(const dealii::DataPostprocessorInputs::Vector<2> &inputs,
                          std::vector<dealii::Vector<double>>              &computed_quantities) const override;

    /// The names of the output fields.
    std::vector<std::string>
    get_names() const override;

    /// Each output field is a scalar.
    std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override;

    /// Needs the gradients of the solution.
    dealii::UpdateFlags
    get_needed_update_flags() const override;

  private:
    const scene::Material material;
    const std::string     prefix;
  };

  /// The von Mises stress of a plane-stress state (sigma_zz = 0) [Pa].
  double
  von_mises_stress(const dealii::SymmetricTensor<2, 2> &sigma);
} // namespace pdfe::fe
