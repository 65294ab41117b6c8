#include <pdfe/pd/fracture_parameters.h>

namespace pdfe::pd
{
  void
  FractureParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Fracture");
    prm.declare_entry("Enabled", "false", Patterns::Bool(),
                      "Bonds break for ever when their stretch exceeds the critical "
                      "stretch s0 (tension only), from Material/Fracture energy.");
    prm.declare_entry("Critical stretch", "exact", Patterns::Selection("exact|paper|discrete"),
                      "exact = s0 from the closed form of the kernel in use; paper = the "
                      "paper's rounded constant G0 = 8 E delta s0^2 / (5 pi) (Huang kernel, "
                      "s0 1.3 % larger); discrete = per bond, calibrated on the bonds each "
                      "particle has (after the stiffness correction) so that a straight crack "
                      "costs G0, averaged over its position and direction (doc/theory.md §3.3).");
    prm.declare_entry("Bond law", "brittle", Patterns::Selection("brittle|bilinear"),
                      "brittle = full force up to the critical stretch s*, none after; "
                      "bilinear = linear softening from the peak s_p to s_f, with the "
                      "fracture energy of the brittle bond (doc/theory.md §3.2; ADR follows the "
                      "envelope, the implicit solver a saw-tooth of it, see Teeth).");
    prm.declare_entry("Softening ratio", "0.5", Patterns::Double(),
                      "Bilinear bonds: alpha in (0, 1), s_p = alpha s*, s_f = s* / alpha. A "
                      "discretisation parameter: the fracture energy does not depend on it.");
    prm.declare_entry("Tensile strength", "0", Patterns::Double(0),
                      "Bilinear bonds: f_t [Pa] > 0 sets s_p = f_t / E (instead of the "
                      "softening ratio) and s_f = s*^2 / s_p; it must give s_p below every s*.");
    prm.declare_entry("Teeth", "32", Patterns::Integer(2),
                      "Bilinear bonds, implicit solver: the number N >= 2 of teeth of the "
                      "saw-tooth that replaces the softening envelope in the sequentially "
                      "linear analysis (positive secant stiffnesses, one tooth per change, "
                      "the envelope's energy; doc/theory.md §3.4). The onset reads about "
                      "1.5 / N high.");
    prm.declare_entry("Pre-cracks", "", Patterns::Anything(),
                      "Pre-existing cracks: polylines 'x0, y0; x1, y1; ...' [m], several "
                      "separated by '|'. Every bond whose reference segment crosses one "
                      "starts broken (also when breaking is off).");
    prm.declare_entry("No-fail zones", "", Patterns::Anything(),
                      "'BOUNDARY: DEPTH; ...': the particles within DEPTH [m] of the "
                      "boundary (0 = the cells on it) keep all their bonds, e.g. loaded "
                      "layers. BOUNDARY as in Loads: 'id N', a name of the mesh file (a Gmsh "
                      "physical group, an Abaqus *NSET, *ELSET or *SURFACE), x=min, x=max, "
                      "y=min, y=max, x=VALUE or y=VALUE.");
    prm.leave_subsection();
  }

  void
  FractureParameters::parse_parameters(scene::Entries &entries, const mesh::BoundaryNames &names)
  {
    using scene::parse_double;
    using scene::split;
    using scene::trim;
    entries.enter_subsection("Fracture");
    enabled          = entries.get_bool("Enabled");
    critical_stretch = enum_value<CriticalStretch>(entries.get("Critical stretch"));
    bilinear         = entries.get("Bond law") == "bilinear";
    softening_ratio  = entries.get_double("Softening ratio");
    tensile_strength = entries.get_double("Tensile strength");
    if (bilinear && !(softening_ratio > 0 && softening_ratio < 1))
      entries.fail("Softening ratio", "must lie in (0, 1): s_p = alpha s* below s*, s_f = s* / alpha above");
    if (!bilinear && softening_ratio != 0.5)
      entries.fail("Softening ratio", "applies to Bond law = bilinear only");
    if (!bilinear && tensile_strength > 0)
      entries.fail("Tensile strength", "applies to Bond law = bilinear only");
    const long n_teeth = entries.get_integer("Teeth", 2);
    if (n_teeth > 1000)
      entries.fail("Teeth", "must be at most 1000");
    if (!bilinear && n_teeth != 32)
      entries.fail("Teeth", "applies to Bond law = bilinear only");
    teeth = static_cast<unsigned int>(n_teeth);

    pre_cracks.clear();
    pre_cracks_origin        = entries.where("Pre-cracks");
    const std::string cracks = trim(entries.get("Pre-cracks"));
    if (!cracks.empty())
      for (const auto &line : split(cracks, '|'))
        {
          Polyline polyline;
          for (const auto &point : split(line, ';'))
            {
              const auto xy = split(point, ',');
              double     x = 0, y = 0;
              if (xy.size() != 2 || !parse_double(xy[0], x) || !parse_double(xy[1], y))
                entries.fail("Pre-cracks", "'" + point + "' is not a point 'x, y' [m]");
              polyline.emplace_back(x, y);
            }
          if (polyline.size() < 2)
            entries.fail("Pre-cracks", "the crack '" + line + "' needs at least two points");
          pre_cracks.push_back(polyline);
        }

    no_fail_zones.clear();
    const std::string where = entries.where("No-fail zones");
    for (const auto &item : split(entries.get("No-fail zones"), ';'))
      {
        if (item.empty())
          continue;
        const auto colon = item.find(':');
        NoFailZone zone;
        if (colon == std::string::npos || !parse_double(item.substr(colon + 1), zone.depth) || zone.depth < 0)
          entries.fail("No-fail zones", "'" + item + "' is not 'BOUNDARY: DEPTH' with a depth >= 0 [m]");
        zone.boundary = mesh::BoundarySelector::parse(trim(item.substr(0, colon)), where, names);
        no_fail_zones.push_back(zone);
      }
    entries.leave_subsection();
  }
} // namespace pdfe::pd
