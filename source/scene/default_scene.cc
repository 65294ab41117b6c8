#include <pdfe/scene/scene.h>

namespace pdfe::scene
{
  // B2 (BENCHMARKS.md), the paper's main case: the B1 plate with a central
  // hole, brittle (G0 = 110 J/m^2), 30 MPa tension on top and bottom raised in
  // 20 load steps, locally refined mesh (14,032 cells), m = 3; two cracks run
  // from the hole along y = 0 to the side edges. The same scene as
  // benchmarks/b2_plate_hole_brittle/b2_locally_refined_steps.prm.
  const char *const default_scene = R"(
set Name = pdfe_default
subsection Mesh
  set Source             = plate with hole
  set Global refinements = 4
  subsection Plate with hole
    set Centre                = 0, 0
    set Hole radius           = 0.005
    set Half width            = 0.025
    set Hole block half width = 0.010
  end
  subsection Local refinement
    set Box           = -0.025, -0.005, 0.025, 0.005
    set Levels        = 1
    set Area fraction = 0.55
  end
end
subsection Material
  set Young's modulus = 30e9
  set Poisson's ratio = 0.3333333333333333
  set Thickness       = 1e-3
  set Fracture energy = 110
end
subsection Peridynamics
  set Horizon factor       = 3
  set Micromodulus         = huang
  set Stiffness correction = tensor
end
subsection Fracture
  set Enabled          = true
  set Critical stretch = exact
  set Pre-cracks       =
  # The traction is a body force on the first cell layer: keep the loaded
  # layers (0.47-0.5 mm high, barycentres ~0.25 mm from the edge) intact.
  set No-fail zones    = y=max: 0.0005; y=min: 0.0005
end
subsection Loads
  set Traction = y=max: normal 30e6; y=min: normal 30e6
end
subsection Loading
  set Protocol          = steps
  set Load steps        = 20
  set Final load factor = 1
end
subsection Solver
  set Tolerance = 1e-6
end
subsection FE reference
  # An elastic reference says nothing once bonds break.
  set Enabled = false
end
subsection Output
  set Edge profiles =
  set Frames        = every step
  set Damage maps   = 0.6, 0.8, 1
end
subsection Postprocessing
  set Expected crack line = 0
end
)";
} // namespace pdfe::scene
