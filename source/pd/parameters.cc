#include <pdfe/pd/parameters.h>

namespace pdfe::pd
{
  void
  Parameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Peridynamics");
    prm.declare_entry("Enabled", "true", Patterns::Bool(), "Build and solve the PD model.");
    prm.declare_entry("Horizon factor", "3", Patterns::Double(),
                      "m in delta = m dx_r, dx_r = sqrt(S_max / pi) with S_max the "
                      "largest cell area (paper: 2..5).");
    prm.declare_entry("Horizon", "0", Patterns::Double(), "Absolute horizon delta [m]; 0 = use the horizon factor.");
    prm.declare_entry("Micromodulus", "huang", Patterns::Selection(MicromodulusRegistry::names()),
                      "The bond micromodulus c(|xi|): " + MicromodulusRegistry::descriptions() + ".");
    prm.declare_entry("Partial volume", "paper", Patterns::Selection(enum_names<PartialVolume>()),
                      "paper: beta_ij V_j as in (14); symmetric: (beta_ij + beta_ji)/2 V_j "
                      "(momentum-conserving on irregular meshes).");
    prm.declare_entry("Stiffness correction", "none", Patterns::Selection(StiffnessCorrectionRegistry::names()),
                      "Scale the bonds so that particles have the continuum energy under "
                      "uniform strain (beyond the paper): " +
                        StiffnessCorrectionRegistry::descriptions() + ".");
    prm.leave_subsection();
  }

  void
  Parameters::parse_parameters(scene::Entries &entries)
  {
    entries.enter_subsection("Peridynamics");
    enabled        = entries.get_bool("Enabled");
    horizon_factor = entries.get_double_above("Horizon factor", 0);
    horizon        = entries.get_double_above("Horizon", 0, true);
    horizon_origin = entries.where(horizon > 0 ? "Horizon" : "Horizon factor");
    micromodulus   = entries.get("Micromodulus");
    partial_volume = enum_value<PartialVolume>(entries.get("Partial volume"));
    correction     = entries.get("Stiffness correction");
    entries.leave_subsection();
  }
} // namespace pdfe::pd
