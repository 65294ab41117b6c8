// The built-in shapes of the PD region (doc/theory.md §17.6): disc, ring and box.
#include <pdfe/base/exceptions.h>
#include <pdfe/coupling/region.h>

#include <cmath>

namespace pdfe::coupling
{
  namespace
  {
    class Disc : public RegionShape
    {
    public:
      explicit Disc(const std::vector<double> &v)
        : values(v)
      {
        if (v.size() != 3 || !(v[2] > 0))
          throw InputError("a disc is 'disc CX, CY, R' with R > 0");
      }

      bool
      contains(const dealii::Point<2> &x) const override
      {
        return std::hypot(x[0] - values[0], x[1] - values[1]) <= values[2];
      }

    private:
      const std::vector<double> values;
    };

    class Ring : public RegionShape
    {
    public:
      explicit Ring(const std::vector<double> &v)
        : values(v)
      {
        if (v.size() != 4 || !(v[2] >= 0 && v[3] > v[2]))
          throw InputError("a ring is 'ring CX, CY, R_INNER, R_OUTER' with 0 <= R_INNER < R_OUTER");
      }

      bool
      contains(const dealii::Point<2> &x) const override
      {
        const double r = std::hypot(x[0] - values[0], x[1] - values[1]);
        return r >= values[2] && r <= values[3];
      }

    private:
      const std::vector<double> values;
    };

    class Box : public RegionShape
    {
    public:
      explicit Box(const std::vector<double> &v)
        : values(v)
      {
        if (v.size() != 4 || !(v[0] < v[2] && v[1] < v[3]))
          throw InputError("a box is 'box XMIN, YMIN, XMAX, YMAX' with XMIN < XMAX, YMIN < YMAX");
      }

      bool
      contains(const dealii::Point<2> &x) const override
      {
        return x[0] >= values[0] && x[1] >= values[1] && x[0] <= values[2] && x[1] <= values[3];
      }

    private:
      const std::vector<double> values;
    };
  } // namespace

  PDFE_REGISTER(RegionShapeRegistry, Disc, "disc", "disc CX, CY, R (R > 0)")
  PDFE_REGISTER(RegionShapeRegistry, Ring, "ring", "ring CX, CY, R_INNER, R_OUTER (0 <= R_INNER < R_OUTER)")
  PDFE_REGISTER(RegionShapeRegistry, Box, "box", "box XMIN, YMIN, XMAX, YMAX (XMIN < XMAX, YMIN < YMAX)")
} // namespace pdfe::coupling

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::coupling::RegionShape, const std::vector<double> &>)
