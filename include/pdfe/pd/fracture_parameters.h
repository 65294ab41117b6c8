#pragma once

#include <pdfe/mesh/boundary.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/scene/entries.h>

#include <vector>

namespace pdfe::pd
{
  /// Particles within @p depth of a boundary keep their bonds (e.g. a loaded layer).
  struct NoFailZone
  {
    mesh::BoundarySelector boundary;
    double                 depth = 0;  ///< [m]
  };

  /// Brittle failure (subsection "Fracture", doc/theory.md §3).
  struct FractureParameters
  {
    bool                    enabled                = false;
    bool                    paper_critical_stretch = false;  ///< the paper's rounded constant
    std::vector<Polyline>   pre_cracks;     ///< cut at set-up, also when breaking is off
    std::vector<NoFailZone> no_fail_zones;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(scene::Entries &entries);
  };
} // namespace pdfe::pd
