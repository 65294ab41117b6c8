// Load steps (doc/theory.md §5.3): k / N of the final load factor, k = 1 .. N.
#include <pdfe/solvers/load_protocol.h>

namespace pdfe::solvers
{
  namespace
  {
    class Steps : public LoadProtocol
    {
    public:
      explicit Steps(const Loading &loading_)
        : loading(loading_)
      {}

      std::vector<LoadStage>
      stages() const override
      {
        std::vector<LoadStage> s(loading.steps);
        for (unsigned int k = 0; k < loading.steps; ++k)
          {
            s[k].index  = k;
            s[k].count  = loading.steps;
            s[k].factor = loading.final_factor * (k + 1) / loading.steps;
          }
        return s;
      }

    private:
      const Loading loading;
    };
  } // namespace
} // namespace pdfe::solvers

PDFE_REGISTER(pdfe::solvers::LoadProtocolRegistry, pdfe::solvers::Steps, "steps",
              "load steps: equilibrium, break every bond above s0 (implicit: see Bonds per solve), "
              "re-equilibrate until none breaks, raise the load")
