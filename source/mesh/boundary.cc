#include <pdfe/base/exceptions.h>
#include <pdfe/mesh/boundary.h>
#include <pdfe/scene/entries.h>

#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace pdfe::mesh
{
  std::vector<dealii::types::boundary_id>
  boundary_ids(const dealii::Triangulation<2> &tria)
  {
    std::set<dealii::types::boundary_id> ids;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary())
          ids.insert(cell->face(f)->boundary_id());
    return {ids.begin(), ids.end()};
  }

  BoundarySelector
  BoundarySelector::parse(const std::string &text_in, const std::string &where, const BoundaryNames &names)
  {
    BoundarySelector s;
    s.where                   = where;
    const std::string trimmed = scene::trim(text_in);
    auto              named   = names.find(trimmed);
    const auto        lower   = [](std::string n) {
      std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
      return n;
    };
    if (named == names.end())
      named =
        std::find_if(names.begin(), names.end(), [&](const auto &name) { return lower(name.first) == lower(trimmed); });
    if (named != names.end())
      {
        s.kind  = named->second.edges ? Kind::named_edges : Kind::boundary_id;
        s.id    = named->second.id;
        s.named = named->second;
        s.text  = named->first;
        return s;
      }
    std::string t;
    for (const char c : text_in)
      if (c != ' ' && c != '\t')
        t += c;
    s.text = t;

    const auto bad = [&]() {
      std::string known;
      for (const auto &[name, id] : names)
        known += (known.empty() ? "" : ", ") + name;
      throw InputError(where + ": boundary '" + text_in +
                       "' is not 'id N', 'x=min', 'x=max', 'y=min', 'y=max', "
                       "'x=VALUE' or 'y=VALUE'" +
                       (names.empty() ? std::string() : " or a boundary name of the mesh file (" + known + ")"));
    };
    if (t.empty())
      bad();

    const auto is_integer = [](const std::string &n) {
      return !n.empty() && n.find_first_not_of("0123456789") == std::string::npos && n.size() < 9;
    };
    if (t.rfind("id", 0) == 0 && is_integer(t.substr(2)))
      t = t.substr(2);
    if (is_integer(t))
      {
        const long id = std::stol(t);
        if (id >= dealii::numbers::internal_face_boundary_id)
          bad();
        s.kind = Kind::boundary_id;
        s.id   = static_cast<dealii::types::boundary_id>(id);
        s.text = "id " + std::to_string(id);
        return s;
      }
    if (t.size() < 3 || (t[0] != 'x' && t[0] != 'y') || t[1] != '=')
      bad();
    s.kind          = t[0] == 'x' ? Kind::x_line : Kind::y_line;
    const auto rest = t.substr(2);
    if (rest == "min")
      s.extreme = Extreme::min;
    else if (rest == "max")
      s.extreme = Extreme::max;
    else if (!scene::parse_double(rest, s.value))
      bad();
    return s;
  }

  std::vector<BoundaryFace>
  BoundarySelector::select(const dealii::Triangulation<2> &tria) const
  {
    std::vector<BoundaryFace> faces;
    if (kind == Kind::boundary_id)
      {
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
              faces.emplace_back(cell, f);
        if (faces.empty())
          {
            std::ostringstream ids;
            for (const auto b : boundary_ids(tria))
              ids << (ids.tellp() > 0 ? ", " : "") << b;
            throw InputError(where + ": the mesh has no boundary id " + std::to_string(id) + " (it has: " + ids.str() +
                             ")");
          }
        return faces;
      }

    if (kind == Kind::named_edges)
      {
        // a face refined from a coarse boundary face f of a coarse cell is
        // face f of its cell too; the coarse vertices on the boundary never
        // move (the random distortion keeps the boundary)
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                auto coarse = static_cast<dealii::Triangulation<2>::cell_iterator>(cell);
                while (coarse->level() > 0)
                  coarse = coarse->parent();
                if (named.edges->count(edge_key(coarse->face(f)->vertex(0), coarse->face(f)->vertex(1), named.step)) >
                    0)
                  faces.emplace_back(cell, f);
              }
        if (faces.empty())
          throw InputError(where + ": no boundary face of the mesh is an edge of the mesh file's set '" + text +
                           "' (a node set picks the element edges whose two nodes it holds, an element "
                           "set the edges of its elements, a surface its element faces)");
        return faces;
      }

    const unsigned int axis      = kind == Kind::x_line ? 0 : 1;
    const auto         box       = dealii::GridTools::compute_bounding_box(tria);
    const double       line      = extreme == Extreme::min ? box.get_boundary_points().first[axis] :
                                   extreme == Extreme::max ? box.get_boundary_points().second[axis] :
                                                             value;
    const double       tolerance = 1e-9 * box.side_length(0) + 1e-9 * box.side_length(1);
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && std::abs(cell->face(f)->vertex(0)[axis] - line) <= tolerance &&
            std::abs(cell->face(f)->vertex(1)[axis] - line) <= tolerance)
          faces.emplace_back(cell, f);
    if (faces.empty())
      {
        std::ostringstream message;
        message << where << ": no boundary face of the mesh lies on " << text << " (" << (axis == 0 ? "x" : "y")
                << " = " << line << " m; the mesh spans x in [" << box.get_boundary_points().first[0] << ", "
                << box.get_boundary_points().second[0] << "], y in [" << box.get_boundary_points().first[1] << ", "
                << box.get_boundary_points().second[1] << "])";
        throw InputError(message.str());
      }
    return faces;
  }
} // namespace pdfe::mesh
