// The micromodulus of Huang et al. (paper (8)): a bell that vanishes at the horizon.
#include <pdfe/pd/micromodulus.h>

#include <cmath>

namespace pdfe::pd
{
  namespace
  {
    class Huang : public MicromodulusKernel
    {
    public:
      double
      shape(const double r) const override
      {
        return r < 1 ? (1 - r * r) * (1 - r * r) : 0.;
      }

      double
      c0_coefficient() const override
      {
        return 315. / (8 * M_PI);
      }

      /// 105 / (64 pi); the paper rounds it to 8 / (5 pi) (a 1.3 % larger s0).
      double
      g0_coefficient(const bool paper_rounding) const override
      {
        return paper_rounding ? 8. / (5 * M_PI) : 105. / (64 * M_PI);
      }
    };
  } // namespace

  PDFE_REGISTER(MicromodulusRegistry, Huang, "huang",
                "c0 (1 - (xi/delta)^2)^2, c0 = 315 E / (8 pi t delta^3) (paper (8))")
} // namespace pdfe::pd
