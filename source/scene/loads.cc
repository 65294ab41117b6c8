#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/scene/loads.h>

namespace pdfe::scene
{
  namespace
  {
    /// Splits at commas that are not inside parentheses (muParser arguments).
    std::vector<std::string>
    split_top_level(const std::string &text)
    {
      std::vector<std::string> pieces(1);
      int                      depth = 0;
      for (const char c : text)
        {
          depth += (c == '(') - (c == ')');
          if (c == ',' && depth == 0)
            pieces.emplace_back();
          else
            pieces.back() += c;
        }
      for (auto &p : pieces)
        p = trim(p);
      return pieces;
    }

    /// "selector: rest" items separated by ';'.
    std::vector<std::pair<std::string, std::string>>
    load_items(const Entries &entries, const std::string &name)
    {
      std::vector<std::pair<std::string, std::string>> items;
      for (const auto &item : split(entries.get(name), ';'))
        {
          if (item.empty())
            continue;
          const auto colon = item.find(':');
          if (colon == std::string::npos)
            entries.fail(name, "item '" + item + "' has no ':' between boundary and value");
          items.emplace_back(trim(item.substr(0, colon)), trim(item.substr(colon + 1)));
        }
      return items;
    }
  } // namespace

  void
  DisplacementLoad::compile()
  {
    for (unsigned int c = 0; c < 2; ++c)
      {
        if (expression[c].empty())
          continue;
        functions[c] = std::make_shared<dealii::FunctionParser<2>>(1);
        // deal.II's parser prints muParser's diagnosis (five lines) on std::cerr
        const StreamCapture capture;
        try
          {
            functions[c]->initialize("x,y,t", expression[c], {}, true);
            functions[c]->value(dealii::Point<2>());
          }
        catch (const std::exception &)
          {
            const std::string diagnosis = capture.text();
            const std::string tag       = "Message:  <";
            const auto        begin     = diagnosis.find(tag);
            const auto        end       = begin == std::string::npos ? begin : diagnosis.find(">\n", begin);
            throw InputError(where + ": '" + expression[c] + "' is not a valid expression in x, y, t" +
                             (end == std::string::npos ?
                                "" :
                                " (" + diagnosis.substr(begin + tag.size(), end - begin - tag.size()) + ")"));
          }
      }
  }

  double
  DisplacementLoad::value(const dealii::Point<2> &point, const unsigned int component, const double t) const
  {
    functions[component]->set_time(t);
    return functions[component]->value(point);
  }

  void
  Loads::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Anything;
    prm.enter_subsection("Loads");
    prm.declare_entry("Traction", "", Anything(),
                      "Tractions, separated by ';', each 'BOUNDARY: normal SIGMA' (normal stress "
                      "[Pa], positive in tension) or 'BOUNDARY: TX, TY' (traction vector [Pa]). "
                      "BOUNDARY is 'id N', 'x=min', 'x=max', 'y=min', 'y=max', 'x=VALUE' or "
                      "'y=VALUE' [m]. Scaled by the load factor.");
    prm.declare_entry("Prescribed displacement", "", Anything(),
                      "Prescribed displacements, separated by ';', each 'BOUNDARY: UX, UY' with "
                      "UX, UY expressions [m] in x, y [m] and the load factor t, or 'free' for "
                      "an unconstrained component. BOUNDARY as for Traction, or 'point X, Y' "
                      "[m] for a support on the particle (PD) and the vertex (FE) nearest the "
                      "point. Example: 'y=min: free, 0; y=max: free, 1e-5*t; point 0, 0: 0, 0'.");
    prm.declare_entry("Layer depth", "0", Anything(),
                      "Depth [m] of the PD boundary layer that follows a prescribed displacement; "
                      "0 = the particles of the cells with a face on that boundary.");
    prm.leave_subsection();
  }

  void
  Loads::parse_parameters(Entries &entries, const mesh::BoundaryNames &names)
  {
    entries.enter_subsection("Loads");
    tractions.clear();
    displacements.clear();
    const std::string where_traction = entries.where("Traction");
    for (const auto &[boundary, value] : load_items(entries, "Traction"))
      {
        TractionLoad load;
        load.where    = where_traction;
        load.boundary = mesh::BoundarySelector::parse(boundary, where_traction, names);
        if (value.rfind("normal", 0) == 0)
          {
            load.normal = true;
            if (!parse_double(value.substr(6), load.normal_stress))
              entries.fail("Traction", "normal stress '" + trim(value.substr(6)) + "' is not a finite number");
          }
        else
          {
            load.normal       = false;
            const auto pieces = split_top_level(value);
            if (pieces.size() != 2 || !parse_double(pieces[0], load.vector[0]) ||
                !parse_double(pieces[1], load.vector[1]))
              entries.fail("Traction", "'" + value + "' is neither 'normal SIGMA' nor two finite numbers TX, TY");
          }
        tractions.push_back(load);
      }

    const std::string where_displacement = entries.where("Prescribed displacement");
    for (const auto &[boundary, value] : load_items(entries, "Prescribed displacement"))
      {
        DisplacementLoad load;
        load.where = where_displacement;
        if (boundary.rfind("point", 0) == 0)
          {
            const auto xy = split_top_level(boundary.substr(5));
            load.at_point = true;
            if (xy.size() != 2 || !parse_double(xy[0], load.point[0]) || !parse_double(xy[1], load.point[1]))
              entries.fail("Prescribed displacement", "'" + boundary + "' is not 'point X, Y' [m]");
          }
        else
          load.boundary = mesh::BoundarySelector::parse(boundary, where_displacement, names);
        const auto pieces = split_top_level(value);
        if (pieces.size() != 2)
          entries.fail("Prescribed displacement", "'" + value + "' must be two components UX, UY");
        for (unsigned int c = 0; c < 2; ++c)
          load.expression[c] = pieces[c] == "free" ? "" : pieces[c];
        if (!load.constrains(0) && !load.constrains(1))
          entries.fail("Prescribed displacement", "'" + boundary + "' has both components free");
        load.compile();
        displacements.push_back(load);
      }
    layer_depth = entries.get_double_above("Layer depth", 0, true);
    entries.leave_subsection();
  }
} // namespace pdfe::scene
