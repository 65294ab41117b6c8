// The macroscopic strain and stress (27)-(28) of every state (doc/theory.md §9)
// on the gauge boundary: Postprocessing/Stress-strain boundary, else the first
// loaded boundary.
#include <pdfe/io/tables.h>
#include <pdfe/pd/force.h>
#include <pdfe/pd/loading.h>
#include <pdfe/postprocess/interface.h>
#include <pdfe/solvers/solver.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace pdfe::postprocess
{
  namespace
  {
    class StressStrain : public Interface
    {
    public:
      explicit StressStrain(const Context &context_)
        : context(context_)
      {}

      bool
      needed() const override
      {
        return selector() != nullptr;
      }

      std::vector<std::string>
      columns() const override
      {
        return {"strain", "stress"};
      }

      std::vector<double>
      execute(const State &state) override
      {
        if (layer.empty() && width == 0)
          make_gauge();
        const auto &m = state.body.model;
        const auto &x = m.particles.position;
        const auto &u = state.displacement;
        if (layer.empty())
          return {0., 0.};
        double delta = 0, reaction = 0;
        for (const unsigned int i : layer)
          {
            delta += (u[2 * i] * normal[0] + u[2 * i + 1] * normal[1]) / layer.size();
            if (support < 0 || state.solver == nullptr)
              {
                const auto f = pd::internal_force_density(x, m.family, m.bonds, u, i);
                reaction -= (f[0] * normal[0] + f[1] * normal[1]) * m.particles.volume[i];
              }
          }
        if (support >= 0 && state.solver != nullptr)
          {
            // the gauge boundary's support: its reaction in the system solved (doc/theory.md §9)
            const auto r = state.solver->reaction(state.body, u, state.load_factor).supports[support];
            reaction     = r[0] * normal[0] + r[1] * normal[1];
          }
        // (27): the elongation between the gauge layer and the opposite one over L
        double opposite_delta = 0;
        for (const unsigned int i : opposite)
          opposite_delta += (u[2 * i] * normal[0] + u[2 * i + 1] * normal[1]) / opposite.size();
        const double stress = traction ? state.load_factor * applied : reaction / (width * m.particles.thickness);
        return {(delta - opposite_delta) / length, stress};
      }

      void
      summarize(const io::Table &history, const State &, io::JsonObject &summary) const override
      {
        const auto stress      = column(history, "stress");
        const auto equilibrium = column(history, "equilibrium");
        double     peak        = 0;
        for (std::size_t k = 0; k < stress.size(); ++k)
          if (equilibrium[k] > 0)
            peak = std::max(peak, stress[k]);
        summary.set("peak_stress", peak);
        summary.set("stress_strain_csv", "load_steps.csv");
      }

      void
      write_files(const io::Table &history, const State &, const std::string &folder, std::ostream &log) const override
      {
        if (!context.scene.output.plots || history.rows.size() < 2)
          return;
        const std::string why =
          io::plot_csv(folder + "/load_steps.csv", folder + "/stress_strain.png", "macroscopic stress-strain (27)-(28)",
                       "strain (Delta - Delta_opposite) / L [-]", "stress [Pa]",
                       {{column_number(history, "strain"), column_number(history, "stress"), "PD", "linespoints"}});
        if (!why.empty())
          log << "  (no stress-strain plot: " << why << ")\n";
      }

    private:
      const Context             context;
      std::vector<unsigned int> layer;        ///< the particles of the gauge layer
      std::vector<unsigned int> opposite;     ///< the particles of the layer along the opposite edge
      dealii::Tensor<1, 2>      normal;       ///< outward, the mean over the faces
      double                    width    = 0; ///< W: the length of the boundary [m]
      double                    length   = 0; ///< L: the body's extent along the normal [m]
      bool                      traction = false;
      int                       support  = -1; ///< the prescribed-displacement load on the gauge boundary, or -1
      double                    applied  = 0;  ///< the traction's normal stress at load factor 1 [Pa]

      const mesh::BoundarySelector *
      selector() const
      {
        const auto &scene = context.scene;
        if (!scene.postprocessing.stress_strain_boundary.empty())
          return &scene.postprocessing.stress_strain_boundary.front();
        if (!scene.loads.tractions.empty())
          return &scene.loads.tractions.front().boundary;
        for (const auto &load : scene.loads.displacements)
          if (!load.at_point)
            return &load.boundary;
        return nullptr;
      }

      void
      make_gauge()
      {
        const auto *s = selector();
        for (const auto &face : s->select(context.tria))
          {
            const auto [n, face_length] = pd::face_normal(face);
            normal += n * face_length;
            width += face_length;
          }
        normal /= normal.norm();
        double low = 1e300, high = -1e300;
        for (const auto &v : context.tria.get_vertices())
          {
            low  = std::min(low, v * normal);
            high = std::max(high, v * normal);
          }
        length                = high - low;
        const auto &particles = context.model.particles;
        const auto  in_layer  = pd::boundary_layer(context.tria, particles, *s, context.scene.loads.layer_depth);
        const auto  along     = [&](const unsigned int i) {
          return particles.position[2 * i] * normal[0] + particles.position[2 * i + 1] * normal[1];
        };
        double depth = 0; // of the gauge layer, from the gauge edge inwards
        for (unsigned int i = 0; i < in_layer.size(); ++i)
          if (in_layer[i])
            {
              layer.push_back(i);
              depth = std::max(depth, high - along(i));
            }
        // the opposite layer: the particles as deep inside the far edge (at
        // least the nearest to it): a symmetric test (B4) gives the paper's 2 Delta / L,
        // a test with the far edge held Delta / L
        double nearest = 1e300;
        for (unsigned int i = 0; i < particles.size(); ++i)
          nearest = std::min(nearest, along(i) - low);
        for (unsigned int i = 0; i < particles.size(); ++i)
          if (along(i) - low <= std::max(depth, nearest) * (1 + 1e-9))
            opposite.push_back(i);
        for (const auto &t : context.scene.loads.tractions)
          if (t.boundary.description() == s->description())
            {
              traction = true;
              applied  = t.normal ? t.normal_stress : t.vector * normal;
            }
        const auto &displacements = context.scene.loads.displacements;
        for (std::size_t k = 0; k < displacements.size() && support < 0; ++k)
          if (!displacements[k].at_point && displacements[k].boundary.description() == s->description())
            support = static_cast<int>(k);
      }
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::StressStrain, "stress-strain",
              "the macroscopic strain (Delta - Delta_opposite) / L and stress (27)-(28) on the gauge boundary")
