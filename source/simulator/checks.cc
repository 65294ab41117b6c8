// The checks of a scene that need its mesh (doc/theory.md §14): they run
// after the mesh is built and before the first file is written, so that bad
// input ends with one line and nothing on disk.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/memory.h>
#include <pdfe/pd/loading.h>
#include <pdfe/simulator/simulator.h>
#include <pdfe/solvers/load_protocol.h>

#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace pdfe::simulator
{
  namespace
  {
    std::string
    face_text(const mesh::BoundaryFace &face)
    {
      return scene::point_text(face.first->face(face.second)->center());
    }

    /**
     * Two loads of one kind on one face would add up silently, and a
     * traction along a component that a displacement holds on the same face
     * would go into the support's reaction, not into the body: refused.
     */
    void
    check_overlaps(const dealii::Triangulation<2> &tria, const scene::Loads &loads)
    {
      std::map<unsigned int, std::size_t> traction_of;
      for (std::size_t k = 0; k < loads.tractions.size(); ++k)
        for (const auto &face : loads.tractions[k].boundary.select(tria))
          if (const auto [it, fresh] = traction_of.emplace(face.first->face_index(face.second), k); !fresh)
            throw InputError(loads.tractions[k].where + ": '" + loads.tractions[it->second].boundary.description() +
                             "' and '" + loads.tractions[k].boundary.description() +
                             "' both load the boundary face at " + face_text(face) +
                             ": a face takes one traction (two would add up)");
      std::map<std::pair<unsigned int, unsigned int>, std::size_t> displacement_of;
      for (std::size_t k = 0; k < loads.displacements.size(); ++k)
        for (const auto &face : loads.displacements[k].at_point ? std::vector<mesh::BoundaryFace>() :
                                                                  loads.displacements[k].boundary.select(tria))
          for (unsigned int c = 0; c < 2; ++c)
            if (loads.displacements[k].constrains(c))
              if (const auto [it, fresh] =
                    displacement_of.emplace(std::make_pair(face.first->face_index(face.second), c), k);
                  !fresh)
                throw InputError(loads.displacements[k].where + ": '" + loads.displacements[it->second].description() +
                                 "' and '" + loads.displacements[k].description() + "' both prescribe u_" +
                                 (c == 0 ? "x" : "y") + " on the boundary face at " + face_text(face) +
                                 ": give each face one value per component");
      for (const auto &load : loads.tractions)
        for (const auto &face : load.boundary.select(tria))
          for (unsigned int c = 0; c < 2; ++c)
            if (const auto held = displacement_of.find(std::make_pair(face.first->face_index(face.second), c));
                held != displacement_of.end())
              {
                const auto t = load.traction(pd::face_normal(face).first);
                if (!(std::abs(t[c]) > 1e-9 * std::hypot(t[0], t[1])))
                  continue; // a normal traction next to a roller along the face
                const auto &support = loads.displacements[held->second];
                const char *u       = c == 0 ? "u_x" : "u_y";
                throw InputError(load.where + ": the traction on '" + load.boundary.description() + "' acts along " +
                                 u + " on the boundary face at " + face_text(face) + ", which " + support.where + " '" +
                                 support.description() +
                                 "' holds: it would go into the support's reaction, "
                                 "not into the body; a face takes a traction or a prescribed displacement in each "
                                 "direction");
              }
    }

    /**
     * With no prescribed displacement nothing holds the body: its tractions
     * must balance in force and moment, or the rigid-motion gauge would supply
     * the reaction silently.
     */
    void
    check_balance(const dealii::Triangulation<2> &tria, const scene::Loads &loads)
    {
      if (!loads.pure_traction() || loads.tractions.empty())
        return;
      // the sums in units of the largest traction's power of two, exactly the
      // sums in Pa scaled, so that the test is relative at any size (1e-300 Pa
      // does not underflow)
      double largest = 0;
      for (const auto &load : loads.tractions)
        largest =
          std::max(largest, load.normal ? std::abs(load.normal_stress) : std::hypot(load.vector[0], load.vector[1]));
      if (!(largest > 0))
        return;
      const double         unit   = std::ldexp(1., std::ilogb(largest));
      const auto           box    = dealii::GridTools::compute_bounding_box(tria);
      const auto           centre = box.center();
      dealii::Tensor<1, 2> force;
      double               moment = 0, scale = 0;
      for (const auto &load : loads.tractions)
        for (const auto &face : load.boundary.select(tria))
          {
            const auto [normal, length] = pd::face_normal(face);
            const auto f                = load.traction(normal) / unit * length;
            const auto arm              = face.first->face(face.second)->center() - centre;
            force += f;
            moment += arm[0] * f[1] - arm[1] * f[0];
            scale += f.norm();
          }
      const double size = box.side_length(0) + box.side_length(1);
      if (force.norm() <= 1e-6 * scale && std::abs(moment) <= 1e-6 * scale * size)
        return;
      std::ostringstream message;
      message << loads.tractions.front().where << ": the tractions do not balance (net force (" << force[0] * unit
              << ", " << force[1] * unit << ") N/m, net moment " << moment * unit
              << " N about the box centre, per unit thickness) and no displacement is prescribed, so nothing "
                 "holds the body; add a support in Loads/Prescribed displacement (e.g. 'x=min: 0, free') or "
                 "balance the tractions";
      throw InputError(message.str());
    }

    /// Tractions and prescribed displacements within reach of small-deformation elasticity.
    void
    check_magnitudes(const dealii::Triangulation<2> &tria, const scene::Scene &scene)
    {
      const double youngs_modulus = scene.material.youngs_modulus;
      for (const auto &load : scene.loads.tractions)
        {
          const double magnitude = load.normal ? std::abs(load.normal_stress) : load.vector.norm();
          if (magnitude > 1e3 * youngs_modulus)
            {
              std::ostringstream message;
              message << load.where << ": the traction on '" << load.boundary.description() << "' (" << magnitude
                      << " Pa) is more than 1000 times Young's modulus (" << youngs_modulus
                      << " Pa): far beyond any strain this model describes";
              throw InputError(message.str());
            }
        }

      // the expressions at the vertices of their faces, over the load factors of the protocol
      double largest_factor = 0;
      for (const auto &stage : solvers::LoadProtocolRegistry::create(scene.loading.protocol, scene.loading)->stages())
        largest_factor = std::max(largest_factor, stage.factor);
      const auto   box  = dealii::GridTools::compute_bounding_box(tria);
      const double size = box.side_length(0) + box.side_length(1);
      for (const auto &load : scene.loads.displacements)
        {
          // where the expressions are used: the point, or the vertices of the faces
          std::vector<dealii::Point<2>> points;
          if (load.at_point)
            points.push_back(load.point);
          else
            for (const auto &face : load.boundary.select(tria))
              for (const unsigned int v : face.first->face(face.second)->vertex_indices())
                points.push_back(face.first->face(face.second)->vertex(v));
          for (const auto &x : points)
            for (unsigned int c = 0; c < 2; ++c)
              for (unsigned int k = 0; k <= 10 && load.constrains(c); ++k)
                {
                  const double t     = largest_factor * k / 10;
                  const double value = load.value(x, c, t);
                  if (std::isfinite(value) && std::abs(value) <= 1e3 * size)
                    continue;
                  std::ostringstream message;
                  message << load.where << ": '" << load.expression[c] << "' is " << value
                          << (std::isfinite(value) ? " m" : "") << " at " << scene::point_text(x) << ", t = " << t;
                  if (std::isfinite(value))
                    message << ", more than 1000 times the body's size (" << size << " m)";
                  throw InputError(message.str());
                }
        }
    }

    /// Whether @p p lies in a cell of @p tria (on its boundary included).
    bool
    in_body(const dealii::Triangulation<2> &tria, const dealii::Point<2> &p)
    {
      const dealii::MappingQ<2> mapping(1);
      try
        {
          return dealii::GridTools::find_active_cell_around_point(mapping, tria, p).first.state() ==
                 dealii::IteratorState::valid;
        }
      catch (const std::exception &)
        {
          return false;
        }
    }

    /// The points of the stress concentration and of point supports lie in the body.
    void
    check_points(const dealii::Triangulation<2> &tria, const scene::Scene &scene)
    {
      for (const auto &load : scene.loads.displacements)
        if (load.at_point && !in_body(tria, load.point))
          throw InputError(load.where + ": the point " + scene::point_text(load.point) + " lies outside the body");
      for (const auto &p : scene.postprocessing.stress_points)
        {
          if (!in_body(tria, p))
            throw InputError("Postprocessing/Stress concentration points: the point " + scene::point_text(p) +
                             " lies outside the body");
        }
    }
  } // namespace

  void
  Simulator::check_scene_on_mesh()
  {
    // the FE reference refines a copy of the mesh: its cells, at about 4 kB
    // each at the least (Q1; Q2 measured 38 kB), must fit
    if (scene.fe_reference.enabled)
      {
        const double cells = tria.n_active_cells() * std::pow(4., scene.fe_reference.refinements);
        if (const auto memory = memory_shortfall(cells * 4e3 * scene.fe_reference.degree * scene.fe_reference.degree);
            !memory.empty())
          throw InputError("FE reference/Refinements = " + std::to_string(scene.fe_reference.refinements) + ": " +
                           scene::to_text(cells) + " cells of degree " + std::to_string(scene.fe_reference.degree) +
                           " would need " + memory);
      }
    check_overlaps(tria, scene.loads);
    check_balance(tria, scene.loads);
    check_magnitudes(tria, scene);
    check_points(tria, scene);
    // the default profiles (y=max, x=min) where the mesh has those edges
    const bool default_profiles = scene.output.edge_profiles_origin.rfind("default", 0) == 0;
    edge_profiles.clear();
    for (const auto &selector : scene.output.edge_profiles)
      try
        {
          selector.select(tria);
          edge_profiles.push_back(selector);
        }
      catch (const InputError &e)
        {
          if (!default_profiles)
            throw;
          pcout << "  (no edge profile on " << selector.description() << ": no boundary face of the mesh lies there)\n";
        }
    for (const auto &selector : scene.postprocessing.stress_strain_boundary)
      selector.select(tria);
  }
} // namespace pdfe::simulator
