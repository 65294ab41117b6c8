// The constant micromodulus (Madenci & Oterkus, Ha & Bobaru).
#include <pdfe/pd/micromodulus.h>

#include <cmath>

namespace pdfe::pd
{
  namespace
  {
    class Constant : public MicromodulusKernel
    {
    public:
      /// not cut at delta: the partial volume (14) cuts it at delta + R_j
      double
      shape(const double) const override
      {
        return 1;
      }

      double
      c0_coefficient() const override
      {
        return 9. / M_PI;
      }

      double
      g0_coefficient(const bool) const override
      {
        return 9. / (4 * M_PI);
      }
    };
  } // namespace

  PDFE_REGISTER(MicromodulusRegistry, Constant, "constant", "c = 9 E / (pi t delta^3) (Madenci & Oterkus, Ha & Bobaru)")
} // namespace pdfe::pd
