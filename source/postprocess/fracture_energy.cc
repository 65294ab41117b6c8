// Broken bonds, their energy and the pieces of every state (doc/theory.md §12, §13).
#include <pdfe/postprocess/interface.h>

namespace pdfe::postprocess
{
  namespace
  {
    class FractureEnergy : public Interface
    {
    public:
      explicit FractureEnergy(const Context &context_)
        : context(context_)
      {}

      bool
      needed() const override
      {
        return context.scene.fracture.enabled;
      }

      std::vector<std::string>
      columns() const override
      {
        return {"broken_bonds", "dissipated_energy", "fracture_work", "pieces"};
      }

      std::vector<double>
      execute(const State &state) override
      {
        const auto &b = state.body;
        return {double(b.broken_bonds), b.dissipated_energy, b.fracture_work, double(b.n_pieces)};
      }

      void
      summarize(const io::Table &, const State &last, io::JsonObject &summary) const override
      {
        const auto &b = last.body;
        summary.set("broken_bonds", static_cast<unsigned long>(b.broken_bonds));
        summary.set("precut_bonds", static_cast<unsigned long>(b.model.n_precut));
        summary.set("dissipated_energy", b.dissipated_energy);
        summary.set("fracture_work", b.fracture_work);
        summary.set("critical_stretch", b.model.critical_stretch);
        summary.set("pieces", b.n_pieces);
      }

    private:
      const Context context;
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::FractureEnergy, "fracture energy",
              "bonds broken in loading, their energy at breaking and at s0, the pieces")
