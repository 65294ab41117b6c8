#include <pdfe/scene/scene.h>

namespace pdfe::scene
{
  // B1 (BENCHMARKS.md): 50 mm x 50 mm plate with a central hole of radius
  // 5 mm, uniform tension 30 MPa on top and bottom, locally refined mesh
  // (fine band |y| < 5 mm), horizon factor m = 3, FE reference Q2.
  const char *const default_scene = R"(
set Name = pdfe_default
subsection Mesh
  set Source = plate with hole
  subsection Plate with hole
    set Centre      = 0, 0
    set Hole radius = 0.005
    set Half width  = 0.025
  end
end
subsection Material
  set Young's modulus = 30e9
  set Poisson's ratio = 0.3333333333333333
  set Thickness       = 1e-3
end
subsection Peridynamics
  set Horizon factor    = 3
  set Micromodulus      = huang
  set Stiffness correction = tensor
end
subsection Loads
  set Traction = y=max: normal 30e6; y=min: normal 30e6
end
subsection Solver
  set Tolerance = 1e-6
end
subsection FE reference
  set Degree      = 2
  set Refinements = 1
end
subsection Postprocessing
  set Stress concentration points = 0.005, 0; -0.005, 0
  set Nominal stress              = 30e6
end
)";
} // namespace pdfe::scene
