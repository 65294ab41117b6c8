// No stiffness correction: the paper's model.
#include <pdfe/pd/stiffness_correction.h>

namespace pdfe::pd
{
  namespace
  {
    class None : public StiffnessCorrection
    {
    public:
      std::vector<double>
      bond_factors(const Particles &, const Family &, double, const Bonds &, CorrectionReport &,
                   const Halo *) const override
      {
        return {};
      }
    };
  } // namespace

  PDFE_REGISTER(StiffnessCorrectionRegistry, None, "none", "the paper's model")
} // namespace pdfe::pd
