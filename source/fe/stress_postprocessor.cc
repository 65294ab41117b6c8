#include <pdfe/fe/elasticity.h>
#include <pdfe/fe/stress_postprocessor.h>

#include <cmath>

namespace pdfe::fe
{
  double
  von_mises_stress(const dealii::SymmetricTensor<2, 2> &sigma)
  {
    const double sxx = sigma[0][0];
    const double syy = sigma[1][1];
    const double sxy = sigma[0][1];
    return std::sqrt(sxx * sxx - sxx * syy + syy * syy + 3 * sxy * sxy);
  }

  StressPostprocessor::StressPostprocessor(const scene::Material &material, const std::string &prefix)
    : material(material)
    , prefix(prefix)
  {}

  void
  StressPostprocessor::evaluate_vector_field(const dealii::DataPostprocessorInputs::Vector<2> &inputs,
                                             std::vector<dealii::Vector<double>> &computed_quantities) const
  {
    const unsigned int n_points = inputs.solution_gradients.size();
    AssertDimension(computed_quantities.size(), n_points);
    Assert(n_points == 0 || inputs.solution_gradients[0].size() >= 2,
           dealii::ExcMessage("the field needs two displacement components"));
    for (unsigned int q = 0; q < n_points; ++q)
      {
        dealii::Tensor<2, 2> gradient;
        for (unsigned int c = 0; c < 2; ++c)
          gradient[c] = inputs.solution_gradients[q][c];
        const auto sigma          = stress(material, dealii::symmetrize(gradient));
        computed_quantities[q](0) = sigma[0][0];
        computed_quantities[q](1) = sigma[1][1];
        computed_quantities[q](2) = sigma[0][1];
        computed_quantities[q](3) = von_mises_stress(sigma);
      }
  }

  std::vector<std::string>
  StressPostprocessor::get_names() const
  {
    return {prefix + "sigma_xx", prefix + "sigma_yy", prefix + "sigma_xy", prefix + "von_mises"};
  }

  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
  StressPostprocessor::get_data_component_interpretation() const
  {
    return std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
      4, dealii::DataComponentInterpretation::component_is_scalar);
  }

  dealii::UpdateFlags
  StressPostprocessor::get_needed_update_flags() const
  {
    return dealii::update_gradients;
  }
} // namespace pdfe::fe
