#include <pdfe/base/exceptions.h>
#include <pdfe/scene/material.h>

#include <cmath>

namespace pdfe::scene
{
  void
  Material::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    prm.enter_subsection("Material");
    prm.declare_entry("Young's modulus", "30e9", Double(), "E [Pa].");
    prm.declare_entry("Poisson's ratio", "0.3333333333333333", Double(),
                      "nu [-]. The bond-based PD model in plane stress has "
                      "nu = 1/3; the FE model takes any nu in (-1, 0.5).");
    prm.declare_entry("Thickness", "1e-3", Double(), "Plate thickness t [m].");
    prm.declare_entry("Fracture energy", "110", Double(), "Critical energy release rate G0 [J/m^2].");
    prm.leave_subsection();
  }

  void
  Material::parse_parameters(Entries &entries)
  {
    entries.enter_subsection("Material");
    youngs_modulus = entries.get_double_above("Young's modulus", 0);
    entries.check_magnitude("Young's modulus", youngs_modulus, 1e-3, 1e15, "Pa");
    poissons_ratio = entries.get_double("Poisson's ratio");
    if (!(poissons_ratio > -1 && poissons_ratio < 0.5))
      entries.fail("Poisson's ratio", "must lie in (-1, 0.5)");
    thickness = entries.get_double_above("Thickness", 0);
    entries.check_magnitude("Thickness", thickness, 1e-9, 1e3, "m");
    fracture_energy = entries.get_double_above("Fracture energy", 0);
    entries.check_magnitude("Fracture energy", fracture_energy, 1e-9, 1e9, "J/m^2");
    entries.leave_subsection();
  }
} // namespace pdfe::scene
