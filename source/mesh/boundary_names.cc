// The names a Gmsh file gives its boundaries (physical groups of dimension 1),
// and the keys of edges by which Abaqus names are matched (mesh/abaqus.cc).
#include <pdfe/mesh/boundary.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace pdfe::mesh
{
  EdgeKey
  edge_key(const dealii::Point<2> &a, const dealii::Point<2> &b, const double step)
  {
    const auto               grid = [step](const double x) { return std::llround(x / step); };
    std::array<long long, 2> p{grid(a[0]), grid(a[1])}, q{grid(b[0]), grid(b[1])};
    if (q < p)
      std::swap(p, q);
    return {p[0], p[1], q[0], q[1]};
  }

  BoundaryNames
  gmsh_boundary_names(const std::string &file)
  {
    BoundaryNames names;
    std::ifstream in(file);
    std::string   line;
    while (std::getline(in, line) && line.rfind("$PhysicalNames", 0) != 0)
      if (line.rfind("$Nodes", 0) == 0)
        return names; // the section comes before the nodes
    unsigned int n = 0;
    if (!(in >> n))
      return names;
    std::getline(in, line);
    for (unsigned int k = 0; k < n && std::getline(in, line); ++k)
      {
        std::istringstream entry(line);
        unsigned int       dimension = 0, tag = 0;
        const auto         open = line.find('"'), close = line.rfind('"');
        if (entry >> dimension >> tag && dimension == 1 && open != std::string::npos && close > open &&
            tag < dealii::numbers::internal_face_boundary_id)
          names[line.substr(open + 1, close - open - 1)].id = static_cast<dealii::types::boundary_id>(tag);
      }
    return names;
  }

} // namespace pdfe::mesh
