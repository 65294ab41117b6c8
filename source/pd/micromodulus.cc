#include <pdfe/base/exceptions.h>
#include <pdfe/pd/micromodulus.h>

#include <cmath>

namespace pdfe::pd
{
  namespace
  {
    struct KernelConstants
    {
      const char *name;
      double      c0;  ///< c0 = this * E / (t delta^3)
      double      g0;  ///< G0 = this * E delta s0^2
    };
    // indexed by MicromodulusKind
    constexpr KernelConstants kernels[] = {
      {"huang", 315. / (8 * M_PI), 105. / (64 * M_PI)},
      {"constant", 9. / M_PI, 9. / (4 * M_PI)},
    };
  } // namespace

  std::string
  micromodulus_names()
  {
    std::string names;
    for (const auto &k : kernels)
      names += (names.empty() ? "" : "|") + std::string(k.name);
    return names;
  }

  MicromodulusKind
  micromodulus_kind(const std::string &name)
  {
    for (unsigned int k = 0; k < std::size(kernels); ++k)
      if (name == kernels[k].name)
        return static_cast<MicromodulusKind>(k);
    throw InputError("unknown micromodulus '" + name + "' (known: " +
                     micromodulus_names() + ")");
  }

  std::string
  name(const MicromodulusKind kind)
  {
    return kernels[static_cast<int>(kind)].name;
  }

  Micromodulus::Micromodulus(const MicromodulusKind kind_,
                             const double           youngs_modulus_,
                             const double           thickness,
                             const double           horizon_)
    : kind(kind_)
    , youngs_modulus(youngs_modulus_)
    , horizon(horizon_)
    , c0(kernels[static_cast<int>(kind_)].c0 * youngs_modulus_ /
         (thickness * horizon_ * horizon_ * horizon_))
  {}

  double
  Micromodulus::critical_stretch(const double fracture_energy,
                                 const bool   paper_rounding) const
  {
    const double g0 = (paper_rounding && kind == MicromodulusKind::huang) ?
                        8. / (5 * M_PI) :
                        kernels[static_cast<int>(kind)].g0;
    return std::sqrt(fracture_energy / (g0 * youngs_modulus * horizon));
  }
} // namespace pdfe::pd
