#pragma once

#include <pdfe/base/enum_names.h>
#include <pdfe/coupling/region.h>
#include <pdfe/scene/entries.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/tria.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pdfe::coupling
{
  /// The subsection "Coupling": which cells are PD, and the FE of the others.
  struct Parameters
  {
    /// Whether the body is a hybrid.
    enum class Method
    {
      none,  ///< PD everywhere, as without the subsection
      splice ///< the splice hybrid of doc/theory.md §17
    };
    Method              method = Method::none;        ///< the coupling method (Coupling/Method)
    std::vector<Region> pd_region;                    ///< the parts of the PD region (Coupling/PD region)
    std::string         region_origin;                ///< where the region came from, for messages
    unsigned int        fe_degree              = 1;   ///< p of the FE cells' Q_p elements (1 or 2)
    double              switch_strain_fraction = 0.5; ///< alpha of doc/theory.md §17.8
    /// grow the PD region where the indicators of doc/theory.md §17.9 fire
    bool   adaptive                = false;
    double switch_stretch_fraction = 0.8; ///< beta of doc/theory.md §17.9
    double switch_margin           = 1;   ///< the dilation's margin, in horizons
    /// the times a switching cell is refined first (doc/theory.md §17.10)
    unsigned int refinement_levels = 0;

    /// Declares the entries of the subsection Coupling.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Coupling.
    void
    parse_parameters(scene::Entries &entries);
  };

  /// Per active cell of @p tria: 1 when the cell is PD under @p parameters (every cell for Method = none).
  std::vector<std::uint8_t>
  pd_cells(const dealii::Triangulation<2> &tria, const Parameters &parameters);

} // namespace pdfe::coupling

PDFE_ENUM_NAMES(pdfe::coupling::Parameters::Method, {pdfe::coupling::Parameters::Method::none, "none"},
                {pdfe::coupling::Parameters::Method::splice, "splice"})
