// The full load at once (doc/theory.md §5.3).
#include <pdfe/solvers/load_protocol.h>

namespace pdfe::solvers
{
  namespace
  {
    class Once : public LoadProtocol
    {
    public:
      explicit Once(const Loading &loading_)
        : loading(loading_)
      {}

      std::vector<LoadStage>
      stages() const override
      {
        LoadStage s;
        s.factor = loading.final_factor;
        return {s};
      }

    private:
      const Loading loading;
    };
  } // namespace
} // namespace pdfe::solvers

PDFE_REGISTER(pdfe::solvers::LoadProtocolRegistry, pdfe::solvers::Once, "once",
              "the final load at once (ADR breaks bonds every iteration; implicit: break and re-solve at that load)")

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::solvers::LoadProtocol, const pdfe::solvers::Loading &>)
