#pragma once

#include <pdfe/base/registry.h>

#include <memory>
#include <string>

namespace pdfe::pd
{
  /**
   * A bond micromodulus kernel (doc/theory.md §2): c(|xi|) = c0 shape(|xi| / delta),
   * with the two constants that fix it for given E, t and delta. Every
   * kernel's c0 gives the continuum plane-stress energy E/(1-nu) eps^2 with
   * nu = 1/3 under isotropic strain. Each kernel is one file under
   * source/pd/micromodulus/ that registers itself in MicromodulusRegistry; it
   * is evaluated while the bonds are set up, never in the force kernel.
   */
  class MicromodulusKernel
  {
  public:
    virtual ~MicromodulusKernel() = default;

    /// c(xi) / c0 at r = |xi| / delta, at most 1; r may exceed 1, since the
    /// partial volume (14) reaches delta + R_j.
    virtual double
    shape(double r) const = 0;

    /// c0 / (E / (t delta^3)).
    virtual double
    c0_coefficient() const = 0;

    /**
     * G0 / (E delta s0^2), the fracture energy (10)-(12) in plane stress of
     * the critical stretch s0. @p paper_rounding asks for the paper's rounded
     * constant where the kernel has one.
     */
    virtual double
    g0_coefficient(bool paper_rounding) const = 0;
  };

  /// The micromodulus kernels by name (Peridynamics/Micromodulus).
  using MicromodulusRegistry = Registry<MicromodulusKernel>;

  /// c(|xi|) of one kernel for given E, t and horizon, and its critical stretch.
  class Micromodulus
  {
  public:
    /// @p kernel: a name in MicromodulusRegistry
    Micromodulus(const std::string &kernel, double youngs_modulus, double thickness, double horizon);

    /// c(|xi|) [N/m^6].
    double
    operator()(const double xi) const
    {
      return c0 * kernel->shape(xi / horizon);
    }

    /// c0, the largest value of c.
    double
    peak() const
    {
      return c0;
    }

    /// s0 from the fracture energy G0 (10)-(12), plane stress; @p paper_rounding:
    /// the paper's rounded constant where the kernel has one (huang).
    double
    critical_stretch(double fracture_energy, bool paper_rounding = false) const;

  private:
    std::shared_ptr<const MicromodulusKernel> kernel;
    double                                    youngs_modulus;
    double                                    horizon;
    double                                    c0;
  };
} // namespace pdfe::pd

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::pd::MicromodulusKernel>)
