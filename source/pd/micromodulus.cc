#include <pdfe/pd/micromodulus.h>

#include <cmath>

namespace pdfe::pd
{
  Micromodulus::Micromodulus(const std::string &kernel_, const double youngs_modulus_, const double thickness,
                             const double horizon_)
    : kernel(MicromodulusRegistry::create(kernel_))
    , youngs_modulus(youngs_modulus_)
    , horizon(horizon_)
    , c0(kernel->c0_coefficient() * youngs_modulus_ / (thickness * horizon_ * horizon_ * horizon_))
  {}

  double
  Micromodulus::critical_stretch(const double fracture_energy, const bool paper_rounding) const
  {
    return std::sqrt(fracture_energy / (kernel->g0_coefficient(paper_rounding) * youngs_modulus * horizon));
  }
} // namespace pdfe::pd

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::pd::MicromodulusKernel>)
