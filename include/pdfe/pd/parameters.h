#pragma once

#include <pdfe/pd/bonds.h>
#include <pdfe/pd/micromodulus.h>
#include <pdfe/pd/stiffness_correction.h>
#include <pdfe/scene/entries.h>

namespace pdfe::pd
{
  /// The PD model of a scene (subsection "Peridynamics").
  struct Parameters
  {
    bool          enabled        = true;                 ///< Peridynamics/Enabled
    double        horizon_factor = 3;                    ///< m in delta = m dx_r
    double        horizon        = 0;                    ///< absolute delta [m]; 0 = from the factor
    std::string   micromodulus   = "huang";              ///< a name in MicromodulusRegistry
    PartialVolume partial_volume = PartialVolume::paper; ///< how a neighbour's volume is cut at the horizon
    std::string   correction     = "none";               ///< a name in StiffnessCorrectionRegistry
    std::string   horizon_origin;                        ///< where the horizon came from, for messages

    /// delta for reference spacing @p dx_r.
    double
    horizon_for(const double dx_r) const
    {
      return horizon > 0 ? horizon : horizon_factor * dx_r;
    }

    /// Declares the entries of the subsection Peridynamics.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Peridynamics.
    void
    parse_parameters(scene::Entries &entries);
  };
} // namespace pdfe::pd
