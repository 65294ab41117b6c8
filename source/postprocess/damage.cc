// The largest damage (16) of every state (doc/theory.md §3).
#include <pdfe/pd/bonds.h>
#include <pdfe/postprocess/interface.h>

#include <algorithm>

namespace pdfe::postprocess
{
  namespace
  {
    class Damage : public Interface
    {
    public:
      explicit Damage(const Context &)
      {}

      std::vector<std::string>
      columns() const override
      {
        return {"max_damage"};
      }

      std::vector<double>
      execute(const State &state) override
      {
        const auto d = pd::damage(state.body.model.particles, state.body.model.family, state.body.model.bonds);
        return {d.empty() ? 0. : *std::max_element(d.begin(), d.end())};
      }

      void
      summarize(const io::Table &history, const State &, io::JsonObject &summary) const override
      {
        summary.set("max_damage", column(history, "max_damage").back());
      }
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::Damage, "damage", "the largest damage (16)")
