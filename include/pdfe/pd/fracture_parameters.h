#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/mesh/boundary.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/scene/entries.h>

#include <string>
#include <vector>

namespace pdfe::pd
{
  /// Particles within @p depth of a boundary keep their bonds (e.g. a loaded layer).
  struct NoFailZone
  {
    mesh::BoundarySelector boundary;  ///< the boundary the zone lies along
    double                 depth = 0; ///< [m]
  };

  /// Where the critical stretch s* comes from (doc/theory.md §3).
  enum class CriticalStretch
  {
    exact,   ///< s0 of the kernel's closed form
    paper,   ///< the paper's rounded constant
    discrete ///< per bond, from the particles' own bonds (§3.3)
  };

  /// Failure (subsection "Fracture", doc/theory.md §3).
  struct FractureParameters
  {
    bool                    enabled          = false;                  ///< Fracture/Enabled
    CriticalStretch         critical_stretch = CriticalStretch::exact; ///< how s0 follows from G0
    bool                    bilinear         = false;                  ///< Bond law = bilinear (§3.2)
    double                  softening_ratio  = 0.5;                    ///< alpha
    double                  tensile_strength = 0;                      ///< f_t [Pa]; 0: from alpha
    unsigned int            teeth = 32;        ///< the implicit solver's saw-tooth (§3.4); the scene sets 0 for ADR
    std::vector<Polyline>   pre_cracks;        ///< cut at set-up, also when breaking is off
    std::string             pre_cracks_origin; ///< where Fracture/Pre-cracks came from, for messages
    std::vector<NoFailZone> no_fail_zones;     ///< bands along boundaries where no bond breaks

    /// Declares the entries of the subsection Fracture.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Fracture; @p names: the boundary names of the mesh file,
    /// usable in No-fail zones as in the loads
    void
    parse_parameters(scene::Entries &entries, const mesh::BoundaryNames &names = {});
  };
} // namespace pdfe::pd

PDFE_ENUM_NAMES(pdfe::pd::CriticalStretch, {pdfe::pd::CriticalStretch::exact, "exact"},
                {pdfe::pd::CriticalStretch::paper, "paper"}, {pdfe::pd::CriticalStretch::discrete, "discrete"})
