// The paper's protocol (doc/theory.md §5.3): the load factor grows by a fixed
// rate every ADR iteration, and bonds break every iteration.
#include <pdfe/solvers/load_protocol.h>

namespace pdfe::solvers
{
  namespace
  {
    class Ramp : public LoadProtocol
    {
    public:
      explicit Ramp(const Loading &loading_)
        : loading(loading_)
      {}

      std::vector<LoadStage>
      stages() const override
      {
        LoadStage s;
        s.factor    = loading.final_factor;
        s.ramp_rate = loading.ramp_rate;
        return {s};
      }

    private:
      const Loading loading;
    };
  } // namespace
} // namespace pdfe::solvers

PDFE_REGISTER(pdfe::solvers::LoadProtocolRegistry, pdfe::solvers::Ramp, "ramp",
              "the paper's protocol (ADR only): the load factor grows by Ramp rate every iteration, bonds "
              "break every iteration")
