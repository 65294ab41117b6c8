// The reaction force of every support (doc/theory.md §9): on its prescribed
// degrees of freedom, R = -sum_i (F_i^int + b_i) V_i, the force the support
// exerts on the body [N], per component and load state.
#include <pdfe/pd/force.h>
#include <pdfe/postprocess/interface.h>

namespace pdfe::postprocess
{
  namespace
  {
    class Reactions : public Interface
    {
    public:
      explicit Reactions(const Context &context_)
        : context(context_)
      {}

      bool
      needed() const override
      {
        return !context.scene.loads.displacements.empty();
      }

      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> names;
        for (const auto &load : context.scene.loads.displacements)
          for (const char *c : {"x", "y"})
            names.push_back(std::string("reaction_") + c + "(" + load.description() + ")");
        return names;
      }

      std::vector<double>
      execute(const State &state) override
      {
        const auto         &m    = state.body.model;
        const auto         &dofs = m.constraints.dofs();
        const auto         &load = m.constraints.load_of_dof();
        std::vector<double> reaction(2 * context.scene.loads.displacements.size(), 0.);
        for (std::size_t k = 0; k < dofs.size(); ++k)
          {
            const unsigned int i = dofs[k] / 2, c = dofs[k] % 2;
            const auto f = pd::internal_force_density(m.particles.position, m.family, m.bonds, state.displacement, i);
            reaction[2 * load[k] + c] -= (f[c] + state.load_factor * m.body_force[dofs[k]]) * m.particles.volume[i];
          }
        return reaction;
      }

      void
      summarize(const io::Table &history, const State &, io::JsonObject &summary) const override
      {
        const auto names = columns();
        for (std::size_t k = 0; k < names.size(); k += 2)
          summary.set(names[k].substr(0, 8) + names[k].substr(10), // "reaction(y=min)": [R_x, R_y]
                      std::vector<double>{column(history, names[k]).back(), column(history, names[k + 1]).back()});
      }

    private:
      const Context context;
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::Reactions, "reactions",
              "the reaction force [N] of every prescribed-displacement boundary")
