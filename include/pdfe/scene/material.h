#pragma once

#include <pdfe/scene/entries.h>

namespace pdfe::scene
{
  /// The solid: linear elastic, plane stress, SI units.
  struct Material
  {
    double youngs_modulus  = 30e9;    ///< E [Pa]
    double poissons_ratio  = 1. / 3.; ///< nu [-]
    double thickness       = 1e-3;    ///< t [m]
    double fracture_energy = 110;     ///< G0 [J/m^2]

    /// Plane-stress Lame constant lambda* = E nu / (1 - nu^2).
    double
    lame_lambda() const
    {
      return youngs_modulus * poissons_ratio / (1 - poissons_ratio * poissons_ratio);
    }
    /// Shear modulus mu = E / (2 (1 + nu)).
    double
    lame_mu() const
    {
      return youngs_modulus / (2 * (1 + poissons_ratio));
    }

    /// Declares the entries of the subsection Material.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Material.
    void
    parse_parameters(Entries &entries);
  };
} // namespace pdfe::scene
