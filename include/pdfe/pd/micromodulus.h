#pragma once

#include <string>

namespace pdfe::pd
{
  /// The bond micromodulus c(|xi|) (doc/theory.md §2).
  enum class MicromodulusKind
  {
    huang,    ///< c0 (1 - (xi/delta)^2)^2, c0 = 315 E / (8 pi t delta^3) (8)
    constant  ///< c = 9 E / (pi t delta^3) (Madenci & Oterkus, Ha & Bobaru)
  };

  /// "huang|constant", for Patterns::Selection.
  std::string
  micromodulus_names();

  /// The kind named @p name (one of micromodulus_names()).
  MicromodulusKind
  micromodulus_kind(const std::string &name);

  /// The name of @p kind.
  std::string
  name(MicromodulusKind kind);

  /**
   * c(|xi|) of one kind for given E, t and horizon, and its critical stretch.
   * Both kernels give the continuum plane-stress energy E/(1-nu) eps^2 with
   * nu = 1/3 under isotropic strain.
   */
  class Micromodulus
  {
  public:
    Micromodulus(MicromodulusKind kind,
                 double           youngs_modulus,
                 double           thickness,
                 double           horizon);

    /// c(|xi|) [N/m^6]; the constant kernel is not cut at delta: the partial
    /// volume (14) cuts it at delta + R_j.
    double
    operator()(const double xi) const
    {
      if (kind == MicromodulusKind::constant)
        return c0;
      const double r = xi / horizon;
      return r < 1 ? c0 * (1 - r * r) * (1 - r * r) : 0.;
    }

    /// c0, the largest value of c.
    double
    peak() const
    {
      return c0;
    }

    /**
     * s0 from the fracture energy G0 (10)-(12), plane stress, for this kernel:
     * Huang G0 = 105 E delta s0^2 / (64 pi), constant G0 = 9 E delta s0^2 / (4 pi).
     * With @p paper_rounding the Huang kernel uses the paper's
     * G0 = 8 E delta s0^2 / (5 pi) instead (1.3 % larger s0).
     */
    double
    critical_stretch(double fracture_energy, bool paper_rounding = false) const;

  private:
    MicromodulusKind kind;
    double           youngs_modulus;
    double           horizon;
    double           c0;
  };
} // namespace pdfe::pd
